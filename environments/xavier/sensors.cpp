// The 46-value percept: sonar ring, front laser, camera coarse code.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "xavier.hpp"

namespace ebnn::xavier {

Vector XavierWorld::percept() {
    const auto& p = params_;
    const Vec2 at{pose_.x, pose_.y};
    const Circle marker{marker_, p.marker_radius};
    // Distance from the body's surface along absolute angle a (the marker
    // reflects too).
    auto range = [&](double a, double max_range) {
        const double dx = std::cos(a), dy = std::sin(a);
        const double t = std::min(room_.raycast(at, dx, dy, max_range + p.robot_radius), ray_to_circle(at, dx, dy, marker));
        return t - p.robot_radius;
    };
    Vector o(kPerceptSize);
    const double log_span = std::log(p.sonar_max / p.sonar_min);
    for (int i = 0; i < kSonars; ++i) {
        double d = range(pose_.heading + i * (2.0 * std::numbers::pi / kSonars), p.sonar_max);
        d *= 1.0 + p.sonar_noise * noise_.normal();
        if (noise_.uniform() < p.sonar_corruption) d = noise_.uniform(p.sonar_min, p.sonar_max);
        d = std::clamp(d, p.sonar_min, p.sonar_max);
        o[i] = std::log(d / p.sonar_min) / log_span;
    }
    for (int k = 0; k < kLaserValues; ++k) {
        double sum = 0.0;
        for (int r = 0; r < p.laser_rays; ++r) {
            const double a = -p.laser_field / 2 + p.laser_field * (k + (r + 0.5) / p.laser_rays) / kLaserValues;
            const double d = range(pose_.heading + a, p.laser_max) + p.laser_noise * noise_.normal();
            sum += std::clamp(d, 0.0, p.laser_max);
        }
        o[kSonars + k] = sum / p.laser_rays / p.laser_max;
    }
    auto camera = o.segment(kSonars + kLaserValues, kCameraUnits);
    camera.setZero();
    const double bearing = marker_bearing() + p.camera_noise * noise_.normal();  // drawn always: streams stay aligned
    if (marker_visible()) {
        const double spacing = p.camera_field / kCameraUnits, sigma = p.camera_width * spacing;
        for (int j = 0; j < kCameraUnits; ++j) {
            const double z = (bearing - (-p.camera_field / 2 + spacing * (j + 0.5))) / sigma;
            camera[j] = std::exp(-0.5 * z * z);
        }
    }
    return o;
}

}  // namespace ebnn::xavier

#pragma once
// A reference policy for xavier, from the percept alone: decode the marker's
// bearing from the camera code and pick the action whose expected turn
// (rate x mean duration) matches it best.
#include <cmath>
#include <vector>

#include "ebnn/types.hpp"
#include "xavier.hpp"

namespace ebnn::xavier {

/// Bearing (radians) decoded as the tuning-curve-weighted mean of the unit
/// centres; NaN when all camera values are zero.
inline double decode_bearing(const Vector& percept, double camera_field) {
    double sum = 0.0, weighted = 0.0;
    const double spacing = camera_field / kCameraUnits;
    for (int j = 0; j < kCameraUnits; ++j) {
        const double v = percept[kSonars + kLaserValues + j];
        sum += v;
        weighted += v * (-camera_field / 2 + spacing * (j + 0.5));
    }
    return sum > 0 ? weighted / sum : std::nan("");
}

inline int servo_policy(const Vector& percept, const Params& p) {
    const double bearing = decode_bearing(percept, p.camera_field);
    const double duration = p.action_duration + 0.5 * (p.delay[0] + p.delay[1]);
    int best = 0;
    double best_err = 1e300;
    for (int a = 0; a < static_cast<int>(p.turn_rates.size()); ++a) {
        const double err = std::abs(bearing - p.turn_rates[static_cast<std::size_t>(a)] * duration);
        if (err < best_err) best_err = err, best = a;
    }
    return best;
}

}  // namespace ebnn::xavier

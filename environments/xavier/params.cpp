// Params::from_json for xavier: read the validated block, convert degrees to
// radians, and check the relations a JSON Schema cannot express.
#include <numbers>
#include <string>

#include "ebnn/error.hpp"
#include "xavier.hpp"

namespace ebnn::xavier {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
    throw ConfigError("xavier parameters: at " + pointer + ": " + what);
}

Vec2 vec2(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

Range range(const nlohmann::json& j, const std::string& pointer) {
    const Range r{j.at(0).get<double>(), j.at(1).get<double>()};
    if (!(r[0] <= r[1])) fail(pointer, "expected [min, max] with min <= max");
    return r;
}

std::vector<double> numbers(const nlohmann::json& j, double factor) {
    std::vector<double> v;
    for (const auto& x : j) v.push_back(x.get<double>() * factor);
    return v;
}

}  // namespace

Params Params::from_json(const nlohmann::json& j) {
    Params p;
    try {
        p.width = j.at("room").at("width");
        p.height = j.at("room").at("height");
        p.robot_radius = j.at("robot_radius");
        for (const auto& c : j.at("obstacles").at("circles"))
            p.circles.push_back({vec2(c.at("center")), c.at("radius").get<double>()});
        const auto& boxes = j.at("obstacles").at("boxes");
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            const Box b{vec2(boxes[i].at("min")), vec2(boxes[i].at("max"))};
            if (!(b.min.x < b.max.x && b.min.y < b.max.y))
                fail("/obstacles/boxes/" + std::to_string(i), "expected min < max in both coordinates");
            p.boxes.push_back(b);
        }
        const auto& m = j.at("marker");
        p.marker = vec2(m.at("position"));
        p.marker_radius = m.at("radius");
        p.randomize_marker = m.at("randomize");
        p.marker_x = range(m.at("region").at("x"), "/marker/region/x");
        p.marker_y = range(m.at("region").at("y"), "/marker/region/y");
        const auto& s = j.at("start_region");
        p.start_x = range(s.at("x"), "/start_region/x");
        p.start_y = range(s.at("y"), "/start_region/y");
        p.min_marker_distance = s.at("min_marker_distance");
        p.heading_spread = s.at("heading_spread_deg").get<double>() * kDeg;
        p.turn_rates = numbers(j.at("actions").at("turn_rate_deg_s"), kDeg);
        p.speeds = numbers(j.at("actions").at("speed_m_s"), 1.0);
        p.action_duration = j.at("action_duration_s");
        p.delay = range(j.at("delay_s"), "/delay_s");
        p.time_step = j.at("time_step_s");
        const auto& so = j.at("sonar");
        p.sonar_min = so.at("min_range");
        p.sonar_max = so.at("max_range");
        p.sonar_noise = so.at("noise");
        p.sonar_corruption = so.at("corruption_probability");
        const auto& la = j.at("laser");
        p.laser_field = la.at("field_deg").get<double>() * kDeg;
        p.laser_max = la.at("max_range");
        p.laser_rays = la.at("rays_per_value");
        p.laser_noise = la.at("noise");
        const auto& ca = j.at("camera");
        p.camera_field = ca.at("field_deg").get<double>() * kDeg;
        p.camera_max = ca.at("max_range");
        p.camera_width = ca.at("tuning_width");
        p.camera_noise = ca.at("angle_noise_deg").get<double>() * kDeg;
        const auto& av = j.at("avoidance");
        p.avoid_lookahead = av.at("lookahead_m");
        p.avoid_margin = av.at("margin_m");
        p.avoid_slow = av.at("slow_factor");
        p.avoid_turn_rate = av.at("turn_rate_deg_s").get<double>() * kDeg;
        p.goal_distance = j.at("goal").at("distance_m");
        p.goal_angle = j.at("goal").at("angle_deg").get<double>() * kDeg;
        p.max_steps = j.at("max_steps");
    } catch (const nlohmann::json::exception& e) {
        throw ConfigError(std::string("xavier parameters: malformed (validate against the schema first): ") + e.what());
    }
    if (p.turn_rates.size() != p.speeds.size())
        fail("/actions", "turn_rate_deg_s and speed_m_s must have one entry per action each (" +
                             std::to_string(p.turn_rates.size()) + " vs " + std::to_string(p.speeds.size()) + ")");
    if (!(p.sonar_min < p.sonar_max)) fail("/sonar", "min_range must be below max_range");
    if (2 * p.robot_radius >= std::min(p.width, p.height)) fail("/robot_radius", "the robot does not fit into the room");
    auto in_room = [&](Range r, double size) { return r[0] >= 0 && r[1] <= size; };
    if (!in_room(p.start_x, p.width)) fail("/start_region/x", "must lie within [0, room.width]");
    if (!in_room(p.start_y, p.height)) fail("/start_region/y", "must lie within [0, room.height]");
    const double mr = p.marker_radius;
    if (p.marker.x < mr || p.marker.x > p.width - mr || p.marker.y < mr || p.marker.y > p.height - mr)
        fail("/marker/position", "the marker must lie inside the room");
    if (!in_room(p.marker_x, p.width)) fail("/marker/region/x", "must lie within [0, room.width]");
    if (!in_room(p.marker_y, p.height)) fail("/marker/region/y", "must lie within [0, room.height]");
    if (p.goal_distance <= p.marker_radius + p.robot_radius)
        fail("/goal/distance_m", "must exceed marker.radius + robot_radius, or the robot can never halt in front");
    return p;
}

}  // namespace ebnn::xavier

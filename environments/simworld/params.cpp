// Params::from_json: reading the validated block and the checks a JSON Schema
// cannot state (relations between values).
#include <cmath>
#include <numbers>
#include <string>

#include "ebnn/error.hpp"
#include "simworld.hpp"

namespace ebnn::simworld {
namespace {

[[noreturn]] void fail(const std::string& pointer, const std::string& what) {
    throw ConfigError("simworld parameters: at " + pointer + ": " + what);
}

Vec2 vec2(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

std::array<double, 2> interval(const nlohmann::json& j, const std::string& pointer) {
    const std::array<double, 2> r{j.at(0).get<double>(), j.at(1).get<double>()};
    if (!(r[0] <= r[1])) fail(pointer, "expected [min, max] with min <= max");
    return r;
}

}  // namespace

Params Params::from_json(const nlohmann::json& j) {
    constexpr double deg = std::numbers::pi / 180.0;
    Params p;
    try {
        p.arena_size = j.at("arena_size").get<double>();
        p.goal_center = vec2(j.at("goal").at("center"));
        p.goal_radius = j.at("goal").at("radius").get<double>();
        p.obstacle_center = vec2(j.at("obstacle").at("center"));
        p.obstacle_radius = j.at("obstacle").at("radius").get<double>();
        p.robot_radius = j.at("robot_radius").get<double>();
        p.step_length = j.at("step_length").get<double>();
        p.turn_angles.clear();
        for (const auto& a : j.at("turn_angles_deg")) p.turn_angles.push_back(a.get<double>() * deg);
        p.max_steps = j.at("max_steps").get<int>();
        const auto& s = j.at("start_region");
        p.start_x = interval(s.at("x"), "/start_region/x");
        p.start_y = interval(s.at("y"), "/start_region/y");
        const auto h = interval(s.at("heading_deg"), "/start_region/heading_deg");
        p.start_heading = {h[0] * deg, h[1] * deg};
        const auto& scale = j.at("distance_scale");
        p.distance_scale = scale.is_string() ? p.arena_size * std::numbers::sqrt2 : scale.get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw ConfigError(std::string("simworld parameters: malformed (validate against the schema first): ") +
                          e.what());
    }
    const double L = p.arena_size;
    if (p.turn_angles.empty()) fail("/turn_angles_deg", "at least one action is needed");
    auto inside = [&](Vec2 c, double r) { return c.x - r >= 0 && c.x + r <= L && c.y - r >= 0 && c.y + r <= L; };
    if (!inside(p.goal_center, p.goal_radius)) fail("/goal", "the goal circle must lie inside the arena");
    if (!inside(p.obstacle_center, p.obstacle_radius))
        fail("/obstacle", "the obstacle circle must lie inside the arena");
    if (2.0 * p.robot_radius >= L) fail("/robot_radius", "the robot does not fit into the arena");
    if (p.start_x[0] < 0 || p.start_x[1] > L) fail("/start_region/x", "must lie within [0, arena_size]");
    if (p.start_y[0] < 0 || p.start_y[1] > L) fail("/start_region/y", "must lie within [0, arena_size]");
    return p;
}

}  // namespace ebnn::simworld

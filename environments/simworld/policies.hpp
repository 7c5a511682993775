#pragma once
// Two reference policies for simworld, used to calibrate its defaults and in
// tests: a uniformly random one, and a hand-written "steer to the goal, skirt
// the obstacle along its tangent" one that sees only the observation.
#include <cmath>
#include <numbers>
#include <vector>

#include "ebnn/random.hpp"
#include "ebnn/types.hpp"
#include "geometry.hpp"

namespace ebnn::simworld {

inline int random_policy(Rng& rng, int action_count) {
    return static_cast<int>(rng.below(static_cast<std::uint64_t>(action_count)));
}

/// turns: the action turn angles (radians); scale: the observation's distance
/// scale; clearance: obstacle radius + robot radius + a safety margin.
inline int heading_policy(const Vector& obs, const std::vector<double>& turns, double scale,
                          double clearance) {
    constexpr double pi = std::numbers::pi;
    const double goal_bearing = obs[1] * pi;
    const double obstacle_dist = obs[2] * scale, obstacle_bearing = obs[3] * pi;
    double desired = goal_bearing;
    if (obstacle_dist < obs[0] * scale) {  // obstacle nearer than the goal: may be in the way
        const double half_cone = obstacle_dist > clearance ? std::asin(clearance / obstacle_dist) : pi / 2;
        const double off = wrap_angle(goal_bearing - obstacle_bearing);
        if (std::abs(off) < half_cone) desired = obstacle_bearing + (off >= 0 ? half_cone : -half_cone);
    }
    int best = 0;
    double best_err = 1e300;
    for (int a = 0; a < static_cast<int>(turns.size()); ++a) {
        const double err = std::abs(wrap_angle(desired - turns[static_cast<std::size_t>(a)]));
        if (err < best_err) best_err = err, best = a;
    }
    return best;
}

}  // namespace ebnn::simworld

#include "simworld.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/random.hpp"

namespace ebnn::simworld {
namespace {

constexpr int kStartAttempts = 10000;  // rejection sampling budget per reset

bool draw_start(const Params& p, Rng& rng, const SimWorld& world, Pose& out) {
    for (int i = 0; i < kStartAttempts; ++i) {
        const double x = rng.uniform(p.start_x[0], p.start_x[1]);
        const double y = rng.uniform(p.start_y[0], p.start_y[1]);
        const double h = rng.uniform(p.start_heading[0], p.start_heading[1]);
        const double gx = x - p.goal_center.x, gy = y - p.goal_center.y;
        if (world.collides(x, y) || gx * gx + gy * gy <= p.goal_radius * p.goal_radius) continue;
        out = {x, y, wrap_angle(h)};
        return true;
    }
    return false;
}

}  // namespace

SimWorld::SimWorld(Params params) : params_(std::move(params)) {
    // Refuse a start region without free poses now, not at the first reset.
    Rng rng(0);
    Pose probe;
    if (!draw_start(params_, rng, *this, probe))
        throw ConfigError("simworld parameters: at /start_region: no start pose found that is free of "
                          "collisions and outside the goal (tried " + std::to_string(kStartAttempts) + ")");
}

bool SimWorld::collides(double x, double y) const {
    const auto& p = params_;
    const double r = p.robot_radius, L = p.arena_size;
    if (x < r || x > L - r || y < r || y > L - r) return true;
    const double dx = x - p.obstacle_center.x, dy = y - p.obstacle_center.y;
    const double reach = p.obstacle_radius + r;
    return dx * dx + dy * dy <= reach * reach;
}

Vector SimWorld::observe(const Pose& pose) const {
    const auto& p = params_;
    auto sense = [&](Vec2 c, double& dist, double& bearing) {
        const double dx = c.x - pose.x, dy = c.y - pose.y;
        dist = std::hypot(dx, dy) / p.distance_scale;
        bearing = (dist == 0.0 ? 0.0 : wrap_angle(std::atan2(dy, dx) - pose.heading)) / std::numbers::pi;
    };
    Vector obs(4);
    sense(p.goal_center, obs[0], obs[1]);
    sense(p.obstacle_center, obs[2], obs[3]);
    return obs;
}

Info SimWorld::pose_info() const {
    return Info{{"pose", {pose_.x, pose_.y, pose_.heading}}, {"step", steps_}};
}

Vector SimWorld::reset(std::uint64_t seed) {
    Rng rng(seed);
    if (!draw_start(params_, rng, *this, pose_))
        throw Error("simworld: no free start pose found for seed " + std::to_string(seed));
    steps_ = 0;
    done_ = false;
    return observe(pose_);
}

Info SimWorld::reset_info() const {
    const auto& p = params_;
    Info info = pose_info();
    const auto circle = [](Vec2 c, double r, const char* kind) {
        return Info{{"center", {c.x, c.y}}, {"radius", r}, {"kind", kind}};
    };
    info["map"] = {{"bounds", {0.0, 0.0, p.arena_size, p.arena_size}},
                   {"robot_radius", p.robot_radius},
                   {"circles", {circle(p.goal_center, p.goal_radius, "goal"),
                                circle(p.obstacle_center, p.obstacle_radius, "obstacle")}},
                   {"boxes", Info::array()}};
    return info;
}

SimWorld::Move SimWorld::move(const Pose& from_pose, int action) const {
    const auto& p = params_;
    Move m;
    m.pose.heading = wrap_angle(from_pose.heading + p.turn_angles[static_cast<std::size_t>(action)]);
    const Vec2 from{from_pose.x, from_pose.y};
    const Vec2 d{p.step_length * std::cos(m.pose.heading), p.step_length * std::sin(m.pose.heading)};

    const double r = p.robot_radius, L = p.arena_size;
    const double t_goal = first_disc_hit(from, d, p.goal_center, p.goal_radius);
    const double t_crash = std::min({first_disc_hit(from, d, p.obstacle_center, p.obstacle_radius + r),
                                     first_exit_1d(from.x, d.x, r, L - r),
                                     first_exit_1d(from.y, d.y, r, L - r)});
    double t = 1.0;
    if (t_goal < t_crash) {  // a tie counts as a collision
        t = t_goal;
        m.reward = 100.0;
        m.event = "goal";
    } else if (t_crash != kNoHit) {
        t = t_crash;
        m.reward = -100.0;
        m.event = "collision";
    }
    m.pose.x = from.x + t * d.x;
    m.pose.y = from.y + t * d.y;
    return m;
}

StepResult SimWorld::step(int action) {
    if (done_) throw Error("simworld: step() called on a finished episode; call reset() first");
    check_action(action);
    const Move m = move(pose_, action);
    pose_ = m.pose;
    StepResult result;
    result.reward = m.reward;
    result.terminated = m.event != nullptr;
    const char* event = m.event;
    ++steps_;
    if (!result.terminated && steps_ >= params_.max_steps) {
        result.truncated = true;
        event = "timeout";
    }
    done_ = result.terminated || result.truncated;
    result.observation = observe(pose_);
    result.info = pose_info();
    if (event) result.info["event"] = event;
    return result;
}

void SimWorld::check_action(int action) const {
    if (action < 0 || action >= action_count())
        throw DimensionError("simworld: action " + std::to_string(action) + " is out of range [0, " +
                             std::to_string(action_count()) + ")");
}

}  // namespace ebnn::simworld

// XavierWorld: episodes, motion with the avoidance routine, termination.
#include "xavier.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn::xavier {
namespace {

constexpr int kAttempts = 10000;  // rejection-sampling budget per draw
constexpr double kPi = std::numbers::pi;

double wrap(double a) {
    a = std::remainder(a, 2.0 * kPi);
    return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

XavierWorld::XavierWorld(Params params)
    : params_(std::move(params)), room_(params_.width, params_.height, params_.circles, params_.boxes) {
    try {  // refuse an impossible start configuration now, not at the first reset
        reset(0);
    } catch (const Error& e) {
        throw ConfigError(std::string("xavier parameters: at /start_region: ") + e.what());
    }
    done_ = true;
}

double XavierWorld::marker_bearing() const {
    return wrap(std::atan2(marker_.y - pose_.y, marker_.x - pose_.x) - pose_.heading);
}

bool XavierWorld::marker_visible() const {
    const double d = std::hypot(marker_.x - pose_.x, marker_.y - pose_.y);
    return d <= params_.camera_max && std::abs(marker_bearing()) <= params_.camera_field / 2;
}

bool XavierWorld::in_front_of_marker() const {
    return std::hypot(marker_.x - pose_.x, marker_.y - pose_.y) <= params_.goal_distance &&
           std::abs(marker_bearing()) <= params_.goal_angle;
}

Vector XavierWorld::reset(std::uint64_t seed) {
    const auto& p = params_;
    Rng rng(seed);
    noise_ = Rng(derive_seed(seed, "xavier/noise"));
    marker_ = p.marker;
    if (p.randomize_marker) {
        int i = 0;
        for (; i < kAttempts; ++i) {
            marker_ = {rng.uniform(p.marker_x[0], p.marker_x[1]), rng.uniform(p.marker_y[0], p.marker_y[1])};
            if (!room_.overlaps(marker_, p.marker_radius)) break;
        }
        if (i == kAttempts) throw Error("xavier: no free marker position in /marker/region");
    }
    const Circle marker{marker_, p.marker_radius};
    int i = 0;
    for (; i < kAttempts; ++i) {
        const Vec2 at{rng.uniform(p.start_x[0], p.start_x[1]), rng.uniform(p.start_y[0], p.start_y[1])};
        const double dist = std::hypot(marker_.x - at.x, marker_.y - at.y);
        const double offset = rng.uniform(-p.heading_spread, p.heading_spread);
        if (room_.overlaps(at, p.robot_radius) || dist < marker.radius + p.robot_radius ||
            dist < p.min_marker_distance)
            continue;
        pose_ = {at.x, at.y, wrap(std::atan2(marker_.y - at.y, marker_.x - at.x) + offset)};
        if (marker_visible() && !in_front_of_marker()) break;
    }
    if (i == kAttempts)
        throw Error("xavier: no start pose found that is free, far enough from the marker and sees it");
    steps_ = 0;
    done_ = false;
    last_duration_ = 0.0;
    last_avoided_ = false;
    return percept();
}

Info XavierWorld::info() const {
    return Info{{"pose", {pose_.x, pose_.y, pose_.heading}},
                {"marker", {marker_.x, marker_.y}},
                {"step", steps_},
                {"duration", last_duration_},
                {"avoided", last_avoided_}};
}

Info XavierWorld::reset_info() const {
    const auto& p = params_;
    Info out = info();
    Info circles = Info::array(), boxes = Info::array();
    for (const auto& c : p.circles)
        circles.push_back({{"center", {c.center.x, c.center.y}}, {"radius", c.radius}, {"kind", "obstacle"}});
    for (const auto& b : p.boxes)
        boxes.push_back({{"min", {b.min.x, b.min.y}}, {"max", {b.max.x, b.max.y}}, {"kind", "obstacle"}});
    // The goal: within goal_distance of the marker (and facing it).
    circles.push_back({{"center", {marker_.x, marker_.y}}, {"radius", p.goal_distance}, {"kind", "goal"}});
    circles.push_back({{"center", {marker_.x, marker_.y}}, {"radius", p.marker_radius}, {"kind", "marker"}});
    out["map"] = {{"bounds", {0.0, 0.0, p.width, p.height}},
                  {"robot_radius", p.robot_radius},
                  {"circles", circles},
                  {"boxes", boxes}};
    return out;
}

bool XavierWorld::path_blocked(double heading) const {
    const double c = std::cos(heading), s = std::sin(heading);
    const double reach = params_.robot_radius + params_.avoid_margin;
    for (double f : {0.25, 0.5, 0.75, 1.0}) {
        const double ahead = f * params_.avoid_lookahead;
        if (room_.overlaps({pose_.x + ahead * c, pose_.y + ahead * s}, reach)) return true;
    }
    return false;
}

StepResult XavierWorld::step(int action) {
    if (done_) throw Error("xavier: step() called on a finished episode; call reset() first");
    if (action < 0 || action >= action_count())
        throw DimensionError("xavier: action " + std::to_string(action) + " is out of range [0, " +
                             std::to_string(action_count()) + ")");
    const auto& p = params_;
    const auto a = static_cast<std::size_t>(action);
    const double duration = p.action_duration + noise_.uniform(p.delay[0], p.delay[1]);
    const int n = std::max(1, static_cast<int>(std::ceil(duration / p.time_step - 1e-9)));
    const double dt = duration / n;
    const Circle marker{marker_, p.marker_radius};
    bool goal = false;
    last_avoided_ = false;
    for (int s = 0; s < n && !goal; ++s) {
        double turn = p.turn_rates[a], speed = p.speeds[a];
        if (speed > 0 && path_blocked(pose_.heading)) {
            // Override: slow down, turn towards the freer side (ties: left).
            const double h = pose_.heading, q = kPi / 4;
            const double left = room_.raycast({pose_.x, pose_.y}, std::cos(h + q), std::sin(h + q), p.sonar_max);
            const double right = room_.raycast({pose_.x, pose_.y}, std::cos(h - q), std::sin(h - q), p.sonar_max);
            speed *= p.avoid_slow;
            turn = left >= right ? p.avoid_turn_rate : -p.avoid_turn_rate;
            last_avoided_ = true;
        }
        pose_.heading = wrap(pose_.heading + turn * dt);
        const Vec2 next{pose_.x + speed * dt * std::cos(pose_.heading), pose_.y + speed * dt * std::sin(pose_.heading)};
        const double to_marker = std::hypot(next.x - marker_.x, next.y - marker_.y);
        if (!room_.overlaps(next, p.robot_radius) && to_marker >= marker.radius + p.robot_radius) {
            pose_.x = next.x;
            pose_.y = next.y;
        }  // else: blocked, the robot stops for this time step
        goal = in_front_of_marker();
    }
    last_duration_ = duration;
    ++steps_;

    StepResult r;
    r.observation = percept();
    const char* event = nullptr;
    if (goal) {
        r.reward = 100.0, r.terminated = true, event = "goal";
    } else if (!marker_visible()) {
        r.reward = -100.0, r.terminated = true, event = "lost_marker";
    } else if (steps_ >= p.max_steps) {
        r.truncated = true, event = "timeout";
    }
    done_ = r.terminated || r.truncated;
    r.info = info();
    if (event) r.info["event"] = event;
    return r;
}

}  // namespace ebnn::xavier

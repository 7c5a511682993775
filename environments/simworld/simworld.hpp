#pragma once
// The simulated robot world of Thrun 1995, Fig. 12 (see simworld.schema.json
// for every constant and its default).
//
// Observation (4 values): distance to the goal centre, bearing to the goal,
// distance to the obstacle centre, bearing to the obstacle. Distances are
// divided by `distance_scale` (the arena diagonal by default, so in [0, 1]);
// bearings are relative to the heading, positive = counter-clockwise, wrapped
// to (-pi, pi] and divided by pi (so in (-1, 1]).
//
// Action a: turn by turn_angles_deg[a], then move step_length straight. The
// move is swept: the first contact along the segment decides the outcome and
// the robot stops there. Reward +100 on entering the goal (terminated), -100
// on touching the obstacle or leaving the arena with any part of the body
// (terminated), 0 otherwise; the max_steps-th step is truncated.
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/environment.hpp"
#include "ebnn/transition_derivatives.hpp"
#include "geometry.hpp"

namespace ebnn::simworld {

struct Params {
    double arena_size = 10.0;
    Vec2 goal_center{8.0, 8.0};
    double goal_radius = 1.0;
    Vec2 obstacle_center{5.0, 5.0};
    double obstacle_radius = 1.25;
    double robot_radius = 0.25;
    double step_length = 0.5;
    std::vector<double> turn_angles;  ///< radians
    int max_steps = 100;
    std::array<double, 2> start_x{1.0, 4.0}, start_y{1.0, 4.0};
    std::array<double, 2> start_heading{-3.14159265358979323846, 3.14159265358979323846};  ///< radians
    double distance_scale = 0.0;  ///< resolved (never "diagonal")

    /// From a schema-validated, defaults-filled params block. Throws
    /// ConfigError naming the JSON path for what the schema cannot express.
    static Params from_json(const nlohmann::json& params);
};

struct Pose {
    double x = 0.0, y = 0.0, heading = 0.0;  ///< heading in radians, (-pi, pi]
};

/// SimWorld also offers its true transition derivatives
/// (ebnn/transition_derivatives.hpp; derivatives.cpp says how).
class SimWorld final : public Environment, public DifferentiableEnvironment {
public:
    explicit SimWorld(Params params);

    Index observation_dim() const override { return 4; }
    int action_count() const override { return static_cast<int>(params_.turn_angles.size()); }
    Vector reset(std::uint64_t seed) override;
    Info reset_info() const override;
    StepResult step(int action) override;
    TransitionDerivatives transition_derivatives(int action) const override;

    const Params& params() const { return params_; }
    const Pose& pose() const { return pose_; }
    /// The observation of an arbitrary pose (pure function of the pose).
    Vector observe(const Pose& pose) const;
    /// Whether the body at (x, y) touches the obstacle or a wall.
    bool collides(double x, double y) const;

    /// Where step(action) from `from` ends (a pure function of the pose):
    /// the pose, the reward, and "goal" / "collision" when it terminates.
    struct Move {
        Pose pose;
        double reward = 0.0;
        const char* event = nullptr;
    };
    Move move(const Pose& from, int action) const;

private:
    Info pose_info() const;
    void check_action(int action) const;

    Params params_;
    Pose pose_;
    int steps_ = 0;
    bool done_ = true;
};

}  // namespace ebnn::simworld

#pragma once
// A simulated stand-in for Xavier's marker-servoing task (Thrun 1995,
// Sec. 4.2); every constant is in xavier.schema.json.
//
// Percept (46 values, all in [0, 1]):
//   [0, 24)  sonar i at heading + 15 i deg: log-scaled distance from the body,
//            with relative Gaussian noise and occasional random corruption;
//   [24, 34) laser: 10 sectors across the front field (right to left), each
//            the mean of several noisy rays, divided by the laser range;
//   [34, 46) camera: unit j has a Gaussian tuning curve centred at bearing
//            c_j spanning the field (right to left); the marker's (noisy)
//            bearing drives it; all zero when the marker is out of view.
// Step: the command (turn rate, speed) runs for action_duration_s plus a
// random delay, integrated in time_step_s steps; the avoidance routine
// overrides it when the path ahead is blocked, and the body never
// penetrates anything. Ends: +100 when the robot halts in front of the
// marker (checked every integration step), -100 when the marker leaves the
// camera's view, truncated at max_steps.
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/environment.hpp"
#include "ebnn/random.hpp"
#include "room.hpp"

namespace ebnn::xavier {

inline constexpr int kSonars = 24, kLaserValues = 10, kCameraUnits = 12;
inline constexpr int kPerceptSize = kSonars + kLaserValues + kCameraUnits;  // 46

using Range = std::array<double, 2>;

struct Params {
    double width = 8.0, height = 6.0, robot_radius = 0.25;
    std::vector<Circle> circles;
    std::vector<Box> boxes;
    Vec2 marker{7.0, 3.0};
    double marker_radius = 0.1;
    bool randomize_marker = false;
    Range marker_x{5.5, 7.5}, marker_y{1.0, 5.0};
    Range start_x{0.5, 3.5}, start_y{0.5, 5.5};
    double min_marker_distance = 2.5, heading_spread = 0.0;  ///< radians
    std::vector<double> turn_rates, speeds;                    ///< rad/s, m/s
    double action_duration = 3.0, time_step = 0.1;
    Range delay{0.1, 3.0};
    double sonar_min = 0.1, sonar_max = 5.0, sonar_noise = 0.05, sonar_corruption = 0.05;
    double laser_field = 0.0, laser_max = 4.0, laser_noise = 0.01;  ///< field in radians
    int laser_rays = 3;
    double camera_field = 0.0, camera_max = 12.0, camera_width = 1.0, camera_noise = 0.0;  ///< radians
    double avoid_lookahead = 0.5, avoid_margin = 0.05, avoid_slow = 0.3, avoid_turn_rate = 0.0;  ///< rad/s
    double goal_distance = 0.8, goal_angle = 0.0;  ///< radians
    int max_steps = 30;

    /// From a schema-validated, defaults-filled block; ConfigError (naming
    /// the JSON path) for what the schema cannot check.
    static Params from_json(const nlohmann::json& params);
};

struct Pose {
    double x = 0.0, y = 0.0, heading = 0.0;
};

class XavierWorld final : public Environment {
public:
    explicit XavierWorld(Params params);

    Index observation_dim() const override { return kPerceptSize; }
    int action_count() const override { return static_cast<int>(params_.turn_rates.size()); }
    Vector reset(std::uint64_t seed) override;
    Info reset_info() const override;
    StepResult step(int action) override;

    const Params& params() const { return params_; }
    const Pose& pose() const { return pose_; }
    Vec2 marker() const { return marker_; }
    /// Bearing of the marker relative to the heading, (-pi, pi].
    double marker_bearing() const;
    bool marker_visible() const;
    bool in_front_of_marker() const;

private:
    Vector percept();  ///< draws noise
    bool path_blocked(double heading) const;
    Info info() const;

    Params params_;
    Room room_;
    Pose pose_;
    Vec2 marker_;
    Rng noise_{0};
    int steps_ = 0;
    bool done_ = true;
    double last_duration_ = 0.0;
    bool last_avoided_ = false;
};

}  // namespace ebnn::xavier

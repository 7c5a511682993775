#pragma once
// Environments, Gymnasium-style: reset(seed) -> observation; step(action) ->
// observation, reward, terminated, truncated, info.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "ebnn/export.hpp"
#include "ebnn/types.hpp"

namespace ebnn {

/// Free-form diagnostics for a step, e.g. {"pose": [x, y, heading]}.
using Info = nlohmann::json;

struct StepResult {
    Vector observation;
    double reward = 0.0;
    bool terminated = false;  ///< the episode reached a terminal state (goal, crash)
    bool truncated = false;   ///< the episode was cut (step cap); bootstrap, don't treat as terminal
    Info info;
};

class EBNN_API Environment {
public:
    virtual ~Environment();  // defined in the core: see export.hpp
    virtual Index observation_dim() const = 0;
    virtual int action_count() const = 0;
    /// Start an episode. The same seed gives the same start.
    virtual Vector reset(std::uint64_t seed) = 0;
    /// Info about the state reset() produced (e.g. the start pose). Tools
    /// (`ebnn trajectory`) read two optional keys by convention:
    ///   "pose": [x, y, heading_rad], here and in every step's info: where the robot is;
    ///   "map": {"bounds": [x_min, y_min, x_max, y_max], "robot_radius": r,
    ///           "circles": [{"center": [x, y], "radius": r, "kind": k}],
    ///           "boxes": [{"min": [x, y], "max": [x, y], "kind": k}]},
    ///     k one of "obstacle", "goal", "marker": the world to draw the path in.
    /// A step's info may say how the episode ended ("event": "goal", "collision", ...).
    virtual Info reset_info() const { return Info::object(); }
    virtual StepResult step(int action) = 0;
};

}  // namespace ebnn

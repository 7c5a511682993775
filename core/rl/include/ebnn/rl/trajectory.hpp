#pragma once
// A greedy rollout that keeps what the environment says at every step: the
// path behind `ebnn trajectory`. It takes the same steps as greedy_rollout
// (learner.hpp) and so ends the same way.
#include <cstdint>
#include <vector>

#include "ebnn/environment.hpp"
#include "ebnn/rl/learner.hpp"
#include "ebnn/rl/q_function.hpp"

namespace ebnn::rl {

struct TrajectoryStep {
    int action = 0;
    double reward = 0.0;
    bool terminated = false;
    bool truncated = false;
    Info info;  ///< the environment's info of this step
};

struct Trajectory {
    Info start_info;  ///< reset_info() of the start
    std::vector<TrajectoryStep> steps;
    EpisodeOutcome outcome;
    /// Why it ended: "goal" (terminated with a success), "terminated"
    /// (another terminal state), "truncated" (the environment cut it) or
    /// "max_steps" (the learner's step cap).
    const char* end = "max_steps";
};

/// Greedy rollout from reset(seed), at most max_steps steps.
Trajectory greedy_trajectory(Environment& env, const QFunction& q, std::uint64_t seed, int max_steps,
                             double success_reward);

}  // namespace ebnn::rl

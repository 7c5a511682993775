#include "ebnn/rl/trajectory.hpp"

#include <string>

#include "ebnn/error.hpp"

namespace ebnn::rl {

Trajectory greedy_trajectory(Environment& env, const QFunction& q, std::uint64_t seed, int max_steps,
                             double success_reward) {
    Trajectory out;
    Matrix s = env.reset(seed);
    if (s.rows() != q.observation_dim())
        throw DimensionError("the environment returned an observation of size " + std::to_string(s.rows()) +
                             ", the Q function takes " + std::to_string(q.observation_dim()));
    out.start_info = env.reset_info();
    Matrix values(q.action_count(), 1);
    for (int step = 0; step < max_steps; ++step) {
        q.values(s, values);
        const int action = greedy_action(values, 0);
        StepResult r = env.step(action);
        ++out.outcome.steps;
        out.outcome.total_reward += r.reward;
        out.steps.push_back({action, r.reward, r.terminated, r.truncated, std::move(r.info)});
        if (r.terminated) {
            out.outcome.success = r.reward > success_reward;
            out.end = out.outcome.success ? "goal" : "terminated";
            break;
        }
        if (r.truncated) {
            out.end = "truncated";
            break;
        }
        s.col(0) = r.observation;
    }
    return out;
}

}  // namespace ebnn::rl

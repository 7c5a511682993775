#include "ebnn/rl/td_targets.hpp"

#include <algorithm>
#include <vector>

#include "ebnn/error.hpp"

namespace ebnn::rl {

Matrix episode_q_values(const Episode& episode, const QFunction& q) {
    Matrix values(q.action_count(), episode.states.cols());
    q.values(episode.states, values);
    return values;
}

Vector td_targets(const Episode& episode, const Matrix& q_values, const TdSettings& s) {
    const Index T = episode.length();
    Vector y(T);
    for (Index t = T - 1; t >= 0; --t) {
        const double r = episode.rewards[t];
        const double max_next = q_values.col(t + 1).maxCoeff();
        if (t == T - 1)
            y[t] = episode.terminated ? r : r + s.gamma * max_next;
        else
            y[t] = r + s.gamma * ((1.0 - s.lambda) * max_next + s.lambda * y[t + 1]);
    }
    return y;
}

Matrix td_slopes(const Episode& episode, const Matrix& q_values, const QFunction& q,
                 const ActionModels& models, const TdSettings& s) {
    const Index T = episode.length(), n = episode.observation_dim();
    if (models.observation_dim() != n || q.observation_dim() != n)
        throw DimensionError("td_slopes: episode, Q and action models disagree on the observation size");
    Matrix g(n, T);
    if (T == 0) return g;
    // What is batched: the gradients of Q at the observed s_{t+1}. They depend
    // only on the episode and on Q, so they are grouped by greedy action a^
    // and taken in one QFunction::gradients call per action (one vjp_batch
    // of that action's Q approximator, where its batch is exact).
    // What is not: the VJPs through the action models. With lambda > 0,
    // cot_t needs g_{t+1}, the result of the previous step's VJP (the
    // lambda-recursion of Eq. 7), so they run back to front one at a time.
    // (With lambda = 0 they would be independent, but the paper's action
    // models are mlp nets, whose batched VJP rounds differently from the
    // per-example one, and the slopes of a run must not depend on batching.)
    const Index steps = episode.terminated ? T - 1 : T;  // steps whose slope involves dQ/ds at s_{t+1}
    thread_local Matrix states, grads;                      // scratch: grows, never shrinks
    thread_local std::vector<Index> column;                 // step t's column in states / grads
    if (states.rows() != n || states.cols() < steps) {
        states.resize(n, std::max<Index>(steps, 1));
        grads.resize(n, std::max<Index>(steps, 1));
    }
    column.resize(static_cast<std::size_t>(T));
    Index filled = 0;
    for (int a = 0; a < q.action_count(); ++a) {
        const Index begin = filled;
        for (Index t = 0; t < steps; ++t)
            if (greedy_action(q_values, t + 1) == a) {
                states.col(filled) = episode.states.col(t + 1);
                column[static_cast<std::size_t>(t)] = filled++;
            }
        if (filled > begin)
            q.gradients(a, states.middleCols(begin, filled - begin), grads.middleCols(begin, filled - begin));
    }
    Vector cot(n);
    // The pay-off in reward units is payoff_scale * f_a^pay-off: its slope is
    // the pay-off part pulled back with the cotangent payoff_scale.
    const Eigen::Matrix<double, 1, 1> reward_units(models.payoff_scale());
    for (Index t = T - 1; t >= 0; --t) {
        const int a = episode.actions[static_cast<std::size_t>(t)];
        const auto s_t = episode.states.col(t);
        if (t == T - 1 && episode.terminated) {
            models.payoff(a).vjp(s_t, reward_units, g.col(t));  // y_{T-1} = r_{T-1}, explained
            continue;
        }
        // cot = d y_t / d s_{t+1}: the slope of Q at the observed s_{t+1},
        // mixed with the lookahead's g_{t+1} as y_t mixes their values (Eq. 4).
        const auto grad_q = grads.col(column[static_cast<std::size_t>(t)]);
        if (t == T - 1)
            cot = s.gamma * grad_q;  // g_T := dQ(s_T, a^)/ds
        else
            cot = s.gamma * ((1.0 - s.lambda) * grad_q + s.lambda * g.col(t + 1));
        // The chain Q(f_a^sens(s)): g_t = cot^T d f_a^sens / ds at s_t, one VJP.
        models.sensation(a).vjp(s_t, cot, g.col(t));
    }
    return g;
}

Vector explanation_errors(const Episode& episode, DeltaMode mode, const TdSettings& s) {
    const Index T = episode.length();
    if (episode.step_errors.size() != T) throw Error("episode has no recorded domain-theory errors");
    if (mode == DeltaMode::step) return episode.step_errors;
    Vector d(T);
    for (Index t = T - 1; t >= 0; --t) {
        const bool chained = !(t == T - 1 && episode.terminated) && t + 1 < T;
        d[t] = episode.step_errors[t] + (chained ? s.gamma * s.lambda * d[t + 1] : 0.0);
    }
    return d;
}

void record_step_errors(Episode& episode, const ActionModels& models) {
    const Index T = episode.length();
    episode.step_errors.resize(T);
    Vector observed(models.observation_dim() + 1), predicted(models.observation_dim() + 1);
    for (Index t = 0; t < T; ++t)
        episode.step_errors[t] = models.explain_into(episode.actions[static_cast<std::size_t>(t)], episode.states.col(t),
                                                     episode.states.col(t + 1), episode.rewards[t], observed, predicted);
}

}  // namespace ebnn::rl

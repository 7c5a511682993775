#include "ebnn/rl/td_targets.hpp"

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
    Vector grad_q(n), cot(n);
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
        q.gradient(greedy_action(q_values, t + 1), episode.states.col(t + 1), grad_q);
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

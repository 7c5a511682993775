#include "ebnn/rl/true_slopes.hpp"

#include "ebnn/error.hpp"

namespace ebnn::rl {

Matrix true_td_slopes(const Episode& episode, const Matrix& q_values, const QFunction& q, const TdSettings& s) {
    const Index T = episode.length(), n = episode.observation_dim();
    if (static_cast<Index>(episode.true_derivatives.size()) != T)
        throw Error("episode has no recorded true transition derivatives");
    Matrix g(n, T);
    Vector grad_q(n), cot(n);
    for (Index t = T - 1; t >= 0; --t) {
        const TransitionDerivatives& truth = episode.true_derivatives[static_cast<std::size_t>(t)];
        if (t == T - 1 && episode.terminated) {
            g.col(t) = truth.reward;
            continue;
        }
        q.gradient(greedy_action(q_values, t + 1), episode.states.col(t + 1), grad_q);
        if (t == T - 1)
            cot = s.gamma * grad_q;
        else
            cot = s.gamma * ((1.0 - s.lambda) * grad_q + s.lambda * g.col(t + 1));
        g.col(t) = truth.next_observation.transpose() * cot;
    }
    return g;
}

double slope_error(const TransitionDerivatives& truth, ConstVectorRef extracted, ConstVectorRef true_slope) {
    // P is symmetric: (g^T P)^T = P g.
    return (truth.tangent * extracted - true_slope).norm();
}

}  // namespace ebnn::rl

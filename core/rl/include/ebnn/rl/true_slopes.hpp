#pragma once
// The slope oracle (issue 14): the target slopes of Eq. 7 as they would be
// with the environment's true derivatives (ebnn/transition_derivatives.hpp,
// recorded per step in Episode::true_derivatives) in place of the action
// models' — the same explanation chain, the same Q and dQ/ds at the observed
// s_{t+1}, only the domain theory replaced by the truth:
//   last step, terminated:  g*_{T-1} = d r / d s (s_{T-1})
//   otherwise:              g*_t = c*_t^T J*_t,
//       c*_t = gamma [(1-lambda) dQ(s, a^)/ds|_{s_{t+1}} + lambda g*_{t+1}]
//       (c*_{T-1} = gamma dQ(s, a^)/ds|_{s_T} for a truncated last step).
// The gap |P_t g_t - g*_t| (slope_error) is the error of the extracted slope:
// P_t, the projector onto the directions s_t can move in, drops the part of
// g_t across the observation manifold, which no true slope has.
#include "ebnn/rl/episode.hpp"
#include "ebnn/rl/q_function.hpp"
#include "ebnn/rl/td_targets.hpp"
#include "ebnn/transition_derivatives.hpp"

namespace ebnn::rl {

/// g* (obs_dim x T; column t = g*_t) given q_values = episode_q_values(...).
/// Throws Error if the episode has no true derivatives recorded.
Matrix true_td_slopes(const Episode& episode, const Matrix& q_values, const QFunction& q, const TdSettings& settings);

/// |P g - g*| with P = truth.tangent (reward units per observation unit).
double slope_error(const TransitionDerivatives& truth, ConstVectorRef extracted, ConstVectorRef true_slope);

}  // namespace ebnn::rl

#pragma once
// Training examples for Q from one episode (paper Sec. 3).
//
// Targets, Eq. (4), computed backwards through the episode:
//   last step, terminated:  y_{T-1} = r_{T-1}                (the actual pay-off, +-100)
//   last step, truncated:   y_{T-1} = r_{T-1} + gamma * max_a Q(s_T, a)
//   otherwise:              y_t = r_t + gamma * [(1-lambda) max_a Q(s_{t+1}, a) + lambda y_{t+1}]
// (r_t = 0 on non-final steps of the paper's tasks, so this is Eq. 4 there.)
//
// Slopes, Eq. (7): the explanation of y_t is the chain Q(f_{a_t}^sens(s_t)),
// mixed over the TD(lambda) lookahead, and its slope is a cotangent pulled
// back through the action model's sensation part (ActionModels::sensation, a
// chain stage): one vector-Jacobian product per step, never a full Jacobian:
//   last step, terminated:  g_{T-1} = d f_{a_{T-1}}^pay-off / ds (s_{T-1})   (reward units)
//   otherwise:              g_t = c_t^T J_{f_{a_t}^sens}(s_t),
//       c_t = gamma [(1-lambda) dQ(s, a^)/ds|_{s_{t+1}} + lambda g_{t+1}],
//       a^ = argmax_a Q(s_{t+1}, a), and for a truncated last step
//       g_T := dQ(s, a^)/ds|_{s_T}, so c_{T-1} = gamma dQ(s, a^)/ds|_{s_T}.
// dQ/ds is taken at the observed s_{t+1}, as in Eq. 7, so the chain needs no
// forward pass of f_a (which ebnn::sequence would make).
// The intermediate pay-off r_t is not explained: the sensation part leaves the
// pay-off output out (its cotangent is zero).
//
// delta of a step's explanation ("step" mode) is that of the action model's
// explanation of the step's transition (ActionModels::explain); "chain" mode
// accumulates the errors of the later transitions the slope also depends on:
// d_t = e_t + gamma*lambda*d_{t+1}.
#include "ebnn/rl/action_models.hpp"
#include "ebnn/rl/episode.hpp"
#include "ebnn/rl/q_function.hpp"

namespace ebnn::rl {

struct TdSettings {
    double gamma = 0.9;
    double lambda = 0.7;
};

enum class DeltaMode { step, chain };

/// Q(s_t, a) for every state of the episode: action_count x (T+1).
Matrix episode_q_values(const Episode& episode, const QFunction& q);

/// Eq. (4): y (size T) given q_values = episode_q_values(...).
Vector td_targets(const Episode& episode, const Matrix& q_values, const TdSettings& settings);

/// Eq. (7): slopes (obs_dim x T; column t = g_t) given q_values.
Matrix td_slopes(const Episode& episode, const Matrix& q_values, const QFunction& q,
                 const ActionModels& models, const TdSettings& settings);

/// delta of every step's explanation from episode.step_errors.
Vector explanation_errors(const Episode& episode, DeltaMode mode, const TdSettings& settings);

/// Fill episode.step_errors: the delta of each transition's explanation.
void record_step_errors(Episode& episode, const ActionModels& models);

}  // namespace ebnn::rl

#pragma once
// One recorded episode: the observations s_0..s_T, the actions a_0..a_{T-1}
// and the pay-offs r_0..r_{T-1} that followed them, and how it ended.
#include <vector>

#include "ebnn/transition_derivatives.hpp"
#include "ebnn/types.hpp"

namespace ebnn::rl {

struct Episode {
    Matrix states;              ///< obs_dim x (T+1); column t is s_t
    std::vector<int> actions;   ///< a_t, size T
    Vector rewards;             ///< r_t received on the step from s_t, size T
    /// The last step reached a terminal state (goal, collision): its target is
    /// the actual pay-off. Otherwise the episode was cut (truncated), and its
    /// last target bootstraps from Q(s_T, .).
    bool terminated = false;
    /// delta of the domain theory's explanation of each step's transition
    /// (ActionModels::explain), size T; empty without a domain theory.
    Vector step_errors;
    /// The environment's true derivatives of each step (rl/true_slopes.hpp),
    /// size T; empty unless the learner records them (slope oracle).
    std::vector<TransitionDerivatives> true_derivatives;

    Index length() const { return static_cast<Index>(actions.size()); }
    Index observation_dim() const { return states.rows(); }
};

}  // namespace ebnn::rl

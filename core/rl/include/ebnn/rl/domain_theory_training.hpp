#pragma once
// Learning the domain theory: one action model per action trained on random
// transitions (paper Sec. 4.3: "randomly generated training examples").
//
// Transitions come from random walks: reset(seed) with a seed from the given
// stream, then uniformly random actions for up to walk_length steps (or until
// the episode ends), recording every (s, a, s', r) into the bucket of a until
// each action has its quota.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "ebnn/approximator.hpp"
#include "ebnn/environment.hpp"
#include "ebnn/rl/action_models.hpp"

namespace ebnn::rl {

struct TransitionSet {
    std::vector<Matrix> inputs;   ///< per action: obs_dim x n, s
    std::vector<Matrix> targets;  ///< per action: (obs_dim+1) x n, [s'; r/payoff_scale]
};

/// `per_action` transitions of every action. Throws Error if the environment
/// never lets an action be tried.
TransitionSet sample_transitions(Environment& env, int per_action, int walk_length, double payoff_scale,
                                 std::uint64_t seed);

/// RMS error over every output and example of `data` (the quantity of paper
/// Fig. 14), per action and overall.
struct ModelError {
    double rms = 0.0;
    std::vector<double> rms_per_action;
};
ModelError action_model_error(const ActionModels& models, const TransitionSet& data);

/// Creates an untrained approximator for action a (input obs, output obs+1).
using ActionModelFactory = std::function<std::shared_ptr<Approximator>(int action)>;

/// Fit one model per action on its transitions.
std::vector<std::shared_ptr<Approximator>> train_action_models(const TransitionSet& data,
                                                               const ActionModelFactory& make);

}  // namespace ebnn::rl

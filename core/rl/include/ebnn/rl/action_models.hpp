#pragma once
// The domain theory of the reinforcement-learning task (paper Sec. 3): one
// action model f_a per action, mapping a sensation s_t to the predicted next
// sensation s_{t+1} (f_a^sens, the first obs_dim outputs) and the pay-off
// (f_a^pay-off, the last output).
//
// The pay-off output is learned in units of r / payoff_scale, so that it is
// commensurate with the sensations when errors are averaged into delta;
// values() and payoff_gradient() speak reward units again.
#include <memory>
#include <vector>

#include "ebnn/model.hpp"

namespace ebnn::rl {

class ActionModels {
public:
    /// Every model must have input obs_dim and output obs_dim + 1; throws
    /// DimensionError otherwise. payoff_scale > 0.
    ActionModels(std::vector<std::shared_ptr<const DifferentiableModel>> models, Index obs_dim,
                 double payoff_scale);

    int action_count() const { return static_cast<int>(models_.size()); }
    Index observation_dim() const { return obs_dim_; }
    double payoff_scale() const { return payoff_scale_; }
    const DifferentiableModel& model(int action) const { return *models_[static_cast<std::size_t>(action)]; }
    const std::shared_ptr<const DifferentiableModel>& model_ptr(int action) const {
        return models_[static_cast<std::size_t>(action)];
    }

    /// Model-unit target of a transition: [s_next; r / payoff_scale].
    void transition_target(ConstVectorRef s_next, double reward, VectorRef out) const;

    /// delta of one transition: RMS over the obs_dim + 1 outputs of
    /// f_a(s) - [s_next; r / payoff_scale] (model units; paper Sec. 2.4).
    double transition_error(int action, ConstVectorRef s, ConstVectorRef s_next, double reward) const;

    /// out = [cot_sens; 0]^T J_{f_a^sens}(s): one VJP, the pay-off output gets
    /// a zero cotangent. `scratch` has size obs_dim + 1 (caller-owned, so the
    /// hot path does not allocate).
    void sensation_vjp(int action, ConstVectorRef s, ConstVectorRef cot_sens, VectorRef scratch,
                       VectorRef out) const;

    /// out = d f_a^pay-off / d s at s, in reward units (one VJP with e_payoff).
    void payoff_gradient(int action, ConstVectorRef s, VectorRef scratch, VectorRef out) const;

private:
    std::vector<std::shared_ptr<const DifferentiableModel>> models_;
    Index obs_dim_;
    double payoff_scale_;
};

}  // namespace ebnn::rl

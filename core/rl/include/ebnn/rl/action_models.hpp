#pragma once
// The domain theory of the reinforcement-learning task (paper Sec. 3): one
// action model f_a per action, mapping a sensation s_t to the predicted next
// sensation s_{t+1} (f_a^sens, the first obs_dim outputs) and the pay-off
// (f_a^pay-off, the last output).
//
// In the vocabulary of ebl (explanation.hpp, chain.hpp): f_a is a domain
// theory that explains a transition s_t -> (s_{t+1}, r_t), with delta its
// error; its two parts are chain stages, select_outputs of f_a, so that the
// slope of Eq. 7 is the chain Q(f_a^sens(s)) pulled back by one VJP each.
//
// The pay-off output is learned in units of r / payoff_scale, so that it is
// commensurate with the sensations when errors are averaged into delta; the
// slope of the pay-off in reward units is payoff(a) pulled back with the
// cotangent payoff_scale.
#include <memory>
#include <vector>

#include "ebnn/chain.hpp"
#include "ebnn/explanation.hpp"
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
    const DifferentiableModel& model(int action) const { return *models_[index(action)]; }
    const std::shared_ptr<const DifferentiableModel>& model_ptr(int action) const { return models_[index(action)]; }

    /// f_a as an ebl domain theory: it explains s by the model-unit target
    /// [s_next; r / payoff_scale] (transition_target).
    const DomainTheory& theory(int action) const { return theories_[index(action)]; }
    /// f_a^sens: obs_dim -> obs_dim, the predicted next sensation (a chain stage).
    const OutputSelection& sensation(int action) const { return *sensation_[index(action)]; }
    /// f_a^pay-off: obs_dim -> 1, the predicted pay-off in model units (a chain stage).
    const OutputSelection& payoff(int action) const { return *payoff_[index(action)]; }

    /// Model-unit target of a transition: [s_next; r / payoff_scale].
    void transition_target(ConstVectorRef s_next, double reward, VectorRef out) const;

    /// The explanation of the transition s -a-> (s_next, reward) by f_a: the
    /// predicted [s_next; r / payoff_scale] and delta, its RMS error over the
    /// obs_dim + 1 outputs (model units; paper Sec. 2.4).
    Explanation explain(int action, ConstVectorRef s, ConstVectorRef s_next, double reward) const;

    /// explain() into caller-owned storage (observed and value of size
    /// obs_dim + 1): returns delta and leaves the prediction in value.
    double explain_into(int action, ConstVectorRef s, ConstVectorRef s_next, double reward, VectorRef observed,
                        VectorRef value) const;

    /// delta of one transition: explain(...).delta.
    double transition_error(int action, ConstVectorRef s, ConstVectorRef s_next, double reward) const;

private:
    static std::size_t index(int action) { return static_cast<std::size_t>(action); }
    std::vector<std::shared_ptr<const DifferentiableModel>> models_;
    std::vector<ModelDomainTheory> theories_;
    // The concrete stage type, so that td_slopes' VJPs through it are inline.
    std::vector<std::shared_ptr<const OutputSelection>> sensation_, payoff_;
    Index obs_dim_;
    double payoff_scale_;
};

}  // namespace ebnn::rl

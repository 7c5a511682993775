#include "ebnn/rl/action_models.hpp"

#include <numeric>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn::rl {

ActionModels::ActionModels(std::vector<std::shared_ptr<const DifferentiableModel>> models, Index obs_dim,
                           double payoff_scale)
    : models_(std::move(models)), obs_dim_(obs_dim), payoff_scale_(payoff_scale) {
    if (models_.empty()) throw DimensionError("a domain theory needs at least one action model");
    if (!(payoff_scale > 0.0)) throw ConfigError("payoff_scale must be positive");
    std::vector<Index> sensations(static_cast<std::size_t>(obs_dim));
    std::iota(sensations.begin(), sensations.end(), Index{0});
    for (std::size_t a = 0; a < models_.size(); ++a) {
        if (!models_[a]) throw Error("action model " + std::to_string(a) + " is missing");
        if (models_[a]->input_dim() != obs_dim || models_[a]->output_dim() != obs_dim + 1)
            throw DimensionError("action model " + std::to_string(a) + " maps " +
                                 std::to_string(models_[a]->input_dim()) + " -> " +
                                 std::to_string(models_[a]->output_dim()) + " values, expected " +
                                 std::to_string(obs_dim) + " -> " + std::to_string(obs_dim + 1) +
                                 " (next observation and pay-off)");
        theories_.emplace_back(models_[a]);
        sensation_.push_back(select_outputs(models_[a], sensations));
        payoff_.push_back(select_outputs(models_[a], {obs_dim}));
    }
}

void ActionModels::transition_target(ConstVectorRef s_next, double reward, VectorRef out) const {
    out.head(obs_dim_) = s_next;
    out[obs_dim_] = reward / payoff_scale_;
}

namespace {

/// The model-unit target of the calling thread's current explanation
/// (grow-only: explaining allocates nothing but what it returns).
VectorRef target_scratch(Index size) {
    thread_local Vector observed;
    if (observed.size() < size) observed.resize(size);
    return observed.head(size);
}

}  // namespace

Explanation ActionModels::explain(int action, ConstVectorRef s, ConstVectorRef s_next, double reward) const {
    Explanation e{Vector(obs_dim_ + 1), 0.0};  // the result is the only allocation
    e.delta = explain_into(action, s, s_next, reward, target_scratch(obs_dim_ + 1), e.value);
    return e;
}

double ActionModels::explain_into(int action, ConstVectorRef s, ConstVectorRef s_next, double reward,
                                  VectorRef observed, VectorRef value) const {
    transition_target(s_next, reward, observed);
    return theories_[index(action)].explain_into(s, observed, value);  // ModelDomainTheory is final: a direct call
}

double ActionModels::transition_error(int action, ConstVectorRef s, ConstVectorRef s_next, double reward) const {
    thread_local Vector predicted;  // grow-only, like the target
    if (predicted.size() < obs_dim_ + 1) predicted.resize(obs_dim_ + 1);
    return explain_into(action, s, s_next, reward, target_scratch(obs_dim_ + 1), predicted.head(obs_dim_ + 1));
}

}  // namespace ebnn::rl

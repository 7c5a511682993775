#include "ebnn/rl/action_models.hpp"

#include <cmath>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn::rl {

ActionModels::ActionModels(std::vector<std::shared_ptr<const DifferentiableModel>> models, Index obs_dim,
                           double payoff_scale)
    : models_(std::move(models)), obs_dim_(obs_dim), payoff_scale_(payoff_scale) {
    if (models_.empty()) throw DimensionError("a domain theory needs at least one action model");
    if (!(payoff_scale > 0.0)) throw ConfigError("payoff_scale must be positive");
    for (std::size_t a = 0; a < models_.size(); ++a) {
        if (!models_[a]) throw Error("action model " + std::to_string(a) + " is missing");
        if (models_[a]->input_dim() != obs_dim || models_[a]->output_dim() != obs_dim + 1)
            throw DimensionError("action model " + std::to_string(a) + " maps " +
                                 std::to_string(models_[a]->input_dim()) + " -> " +
                                 std::to_string(models_[a]->output_dim()) + " values, expected " +
                                 std::to_string(obs_dim) + " -> " + std::to_string(obs_dim + 1) +
                                 " (next observation and pay-off)");
    }
}

void ActionModels::transition_target(ConstVectorRef s_next, double reward, VectorRef out) const {
    out.head(obs_dim_) = s_next;
    out[obs_dim_] = reward / payoff_scale_;
}

double ActionModels::transition_error(int action, ConstVectorRef s, ConstVectorRef s_next,
                                      double reward) const {
    Vector predicted(obs_dim_ + 1), observed(obs_dim_ + 1);
    model(action).predict_one(s, predicted);
    transition_target(s_next, reward, observed);
    return std::sqrt((predicted - observed).squaredNorm() / static_cast<double>(obs_dim_ + 1));
}

void ActionModels::sensation_vjp(int action, ConstVectorRef s, ConstVectorRef cot_sens, VectorRef scratch,
                                 VectorRef out) const {
    scratch.head(obs_dim_) = cot_sens;
    scratch[obs_dim_] = 0.0;
    model(action).vjp(s, scratch, out);
}

void ActionModels::payoff_gradient(int action, ConstVectorRef s, VectorRef scratch, VectorRef out) const {
    scratch.setZero();
    scratch[obs_dim_] = payoff_scale_;
    model(action).vjp(s, scratch, out);
}

}  // namespace ebnn::rl

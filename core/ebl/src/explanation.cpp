#include "ebnn/explanation.hpp"

#include <cmath>

#include "ebnn/error.hpp"

namespace ebnn {

ModelDomainTheory::ModelDomainTheory(std::shared_ptr<const DifferentiableModel> model)
    : model_(std::move(model)) {
    if (!model_) throw Error("ModelDomainTheory needs a model");
}

Explanation ModelDomainTheory::explain(ConstVectorRef x, ConstVectorRef observed) const {
    if (observed.size() != model_->output_dim())
        throw DimensionError("observed target has size " + std::to_string(observed.size()) +
                             ", the domain theory predicts " +
                             std::to_string(model_->output_dim()));
    Explanation e;
    e.value = model_->predict(x);
    e.slope = model_->jacobian_at(x);
    e.delta = std::sqrt((e.value - observed).squaredNorm() / static_cast<double>(observed.size()));
    return e;
}

}  // namespace ebnn

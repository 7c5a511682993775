#include "ebnn/explanation.hpp"

#include <cmath>

#include "ebnn/error.hpp"

namespace ebnn {

double explanation_error(ConstVectorRef predicted, ConstVectorRef observed) {
    return std::sqrt((predicted - observed).squaredNorm() / static_cast<double>(observed.size()));
}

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
    e.delta = explanation_error(e.value, observed);
    return e;
}

}  // namespace ebnn

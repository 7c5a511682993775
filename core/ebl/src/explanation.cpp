#include "ebnn/explanation.hpp"

#include "ebnn/error.hpp"

namespace ebnn {

ModelDomainTheory::ModelDomainTheory(std::shared_ptr<const DifferentiableModel> model)
    : model_(model ? std::move(model) : throw Error("ModelDomainTheory needs a model")),
      input_dim_(model_->input_dim()),
      output_dim_(model_->output_dim()) {}

Explanation DomainTheory::explain(ConstVectorRef x, ConstVectorRef observed) const {
    Explanation e{Vector(output_dim()), 0.0};
    e.delta = explain_into(x, observed, e.value);
    return e;
}

double ModelDomainTheory::explain_into(ConstVectorRef x, ConstVectorRef observed, VectorRef value) const {
    if (x.size() != input_dim_ || observed.size() != output_dim_ || value.size() != output_dim_)
        throw DimensionError("the domain theory explains an example of size " + std::to_string(input_dim_) +
                             " by a target of size " + std::to_string(output_dim_) + ", got sizes " +
                             std::to_string(x.size()) + ", " + std::to_string(observed.size()) + " and " +
                             std::to_string(value.size()));
    model_->predict_one(x, value);
    return explanation_error(value, observed);
}

}  // namespace ebnn

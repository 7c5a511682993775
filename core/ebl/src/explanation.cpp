#include "ebnn/explanation.hpp"

#include "ebnn/error.hpp"

namespace ebnn {

ModelDomainTheory::ModelDomainTheory(std::shared_ptr<const DifferentiableModel> model)
    : model_(model ? std::move(model) : throw Error("ModelDomainTheory needs a model")),
      input_dim_(model_->input_dim()),
      output_dim_(model_->output_dim()) {}

Explanation ModelDomainTheory::explain(ConstVectorRef x, ConstVectorRef observed) const {
    if (x.size() != input_dim_)
        throw DimensionError("example has size " + std::to_string(x.size()) + ", the domain theory expects " +
                             std::to_string(input_dim_));
    if (observed.size() != output_dim_)
        throw DimensionError("observed target has size " + std::to_string(observed.size()) +
                             ", the domain theory predicts " + std::to_string(output_dim_));
    Explanation e{Vector(output_dim_), 0.0};
    model_->predict_one(x, e.value);
    e.delta = explanation_error(e.value, observed);
    return e;
}

}  // namespace ebnn

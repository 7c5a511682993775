#pragma once
// A domain theory explains an example: it predicts the target, and the
// derivative of that prediction (the slope) says which input features matter.
#include <memory>

#include "ebnn/model.hpp"

namespace ebnn {

struct Explanation {
    Vector value;  ///< the domain theory's prediction of the target
    Matrix slope;  ///< output_dim x input_dim derivative of that prediction
    double delta;  ///< the domain theory's error on this example (RMS over outputs)
};

class DomainTheory {
public:
    virtual ~DomainTheory() = default;
    virtual Index input_dim() const = 0;
    virtual Index output_dim() const = 0;
    /// Explain example x whose observed target is `observed`.
    virtual Explanation explain(ConstVectorRef x, ConstVectorRef observed) const = 0;
};

/// A domain theory that is one differentiable model (often an explanation
/// chain): value = model(x), slope = its Jacobian, delta = RMS(value - observed).
class ModelDomainTheory final : public DomainTheory {
public:
    explicit ModelDomainTheory(std::shared_ptr<const DifferentiableModel> model);
    Index input_dim() const override { return model_->input_dim(); }
    Index output_dim() const override { return model_->output_dim(); }
    Explanation explain(ConstVectorRef x, ConstVectorRef observed) const override;

private:
    std::shared_ptr<const DifferentiableModel> model_;
};

}  // namespace ebnn

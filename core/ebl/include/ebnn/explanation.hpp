#pragma once
// A domain theory explains an example (paper Sec. 2.3-2.4, Fig. 5):
//
//   explain  predict the example's target, and delta, how far that prediction
//            is from what was observed (the error arbitration weighs, Eq. 1);
//   analyze  the derivative of the prediction w.r.t. the input: the slope
//            that says which input features matter.
//
// The analysis comes in two forms. slope(x) is the full output_dim x input_dim
// Jacobian, for theories with few outputs (the cup example's one). pull_back(x,
// c) is the slope of the scalar target c^T value, c^T J(x): one
// vector-Jacobian product, the Jacobian is never formed. That is how a theory
// with many outputs is analysed when only a combination of its outputs is the
// target, e.g. an action model's predicted next sensation chained into Q (Eq. 7).
#include <cmath>
#include <memory>

#include "ebnn/model.hpp"

namespace ebnn {

struct Explanation {
    Vector value;  ///< the domain theory's prediction of the target
    double delta;  ///< its error on this example: explanation_error(value, observed)
};

/// delta: the RMS over outputs of predicted - observed.
inline double explanation_error(ConstVectorRef predicted, ConstVectorRef observed) {
    return std::sqrt((predicted - observed).squaredNorm() / static_cast<double>(observed.size()));
}

class DomainTheory {
public:
    virtual ~DomainTheory() = default;
    virtual Index input_dim() const = 0;
    virtual Index output_dim() const = 0;
    /// Explain example x whose observed target is `observed`.
    Explanation explain(ConstVectorRef x, ConstVectorRef observed) const;
    /// The same into caller-owned storage, for explaining every step of many
    /// episodes without allocating: value (output_dim) = the prediction;
    /// returns delta. Throws DimensionError when x or observed do not fit.
    virtual double explain_into(ConstVectorRef x, ConstVectorRef observed, VectorRef value) const = 0;
    /// Analyze, one VJP: out (input_dim) = cotangent^T d value / dx at x.
    virtual void pull_back(ConstVectorRef x, ConstVectorRef cotangent, VectorRef out) const = 0;
    /// Analyze, the whole Jacobian: output_dim x input_dim d value / dx at x.
    virtual Matrix slope(ConstVectorRef x) const = 0;
};

/// A domain theory that is one differentiable model (often an explanation
/// chain): value = model(x), delta = RMS(value - observed), slope = its
/// Jacobian, pull_back = its VJP.
class ModelDomainTheory final : public DomainTheory {
public:
    explicit ModelDomainTheory(std::shared_ptr<const DifferentiableModel> model);
    const DifferentiableModel& model() const { return *model_; }
    Index input_dim() const override { return input_dim_; }
    Index output_dim() const override { return output_dim_; }
    double explain_into(ConstVectorRef x, ConstVectorRef observed, VectorRef value) const override;
    void pull_back(ConstVectorRef x, ConstVectorRef cotangent, VectorRef out) const override {
        model_->vjp(x, cotangent, out);
    }
    Matrix slope(ConstVectorRef x) const override { return model_->jacobian_at(x); }

private:
    std::shared_ptr<const DifferentiableModel> model_;
    // The model's sizes, asked once: explaining every step of every episode
    // (rl::record_step_errors) should cost no more than the model's forward pass.
    Index input_dim_, output_dim_;
};

}  // namespace ebnn

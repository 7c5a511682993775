#pragma once
// Explanation chains: compositions of differentiable models whose values and
// derivatives follow by the chain rule (paper Eqs. 6-7). Derivatives are
// computed as vector-Jacobian products stage by stage, never by forming the
// Jacobian of an inner stage.
//
//   cup example:  is_cup(x) = f3(f1(x), f2(x))
//       = sequence({parallel({f1, f2}), f3})
//   Q-learning:   the sensation part of action model f_a, whose VJP chains
//       dQ/ds at s_{t+1} back to s_t (Eq. 7)
//       f_a^sens = select_outputs(f_a, {0, ..., obs_dim - 1})
#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include "ebnn/model.hpp"

namespace ebnn {

using ModelPtr = std::shared_ptr<const DifferentiableModel>;

/// stages[k+1](stages[k](...stages[0](x))). Throws DimensionError on a misfit.
ModelPtr sequence(std::vector<ModelPtr> stages);

/// Every branch sees the same input; their outputs are concatenated in order.
ModelPtr parallel(std::vector<ModelPtr> branches);

/// Picks input components x[indices[0]], x[indices[1]], ... (a linear map).
ModelPtr select_inputs(Index input_dim, std::vector<Index> indices);

/// Part of a model's outputs: model(x)[indices[0]], model(x)[indices[1]], ...
/// (distinct indices). Its VJP pads the cotangent with zeros for the outputs
/// left out and is one VJP of `model`, with no forward pass, which
/// sequence({model, select_inputs(...)}) would add. Throws DimensionError.
class OutputSelection;
std::shared_ptr<const OutputSelection> select_outputs(ModelPtr model, std::vector<Index> indices);

/// What select_outputs makes. Its VJP is inline and final: a caller that
/// holds the concrete type (rl::ActionModels::sensation, on every step of
/// Eq. 7) pays for the padding and the model's VJP, no extra call.
class OutputSelection final : public DifferentiableModel {
public:
    OutputSelection(ModelPtr model, std::vector<Index> indices);
    Index input_dim() const override { return model_->input_dim(); }
    Index output_dim() const override { return static_cast<Index>(indices_.size()); }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override;
    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const override;
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        if (outputs_ <= kStackOutputs) {
            std::array<double, kStackOutputs> stack;  // no allocation on the hot path (model.hpp)
            pad(v, stack.data());
            model_->vjp(x, Eigen::Map<const Vector>(stack.data(), outputs_), out);
        } else {
            vjp_wide(x, v, out);
        }
    }
    /// One vjp_batch of the model, the cotangents padded once for the batch.
    void vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const override;
    bool vjp_batch_exact() const override { return model_->vjp_batch_exact(); }

private:
    // Cotangents of models with up to this many outputs are padded on the
    // stack; the paper's largest action model has 47 outputs.
    static constexpr Index kStackOutputs = 64;

    /// vjp of a model with more outputs, padded in per-thread scratch.
    void vjp_wide(ConstVectorRef x, ConstVectorRef v, VectorRef out) const;

    /// padded (outputs_) = v at the selected outputs, 0 at the others. Plain
    /// loops: for an action model's few outputs, Eigen's dynamic-size block
    /// expressions cost more than the copy itself.
    void pad(ConstVectorRef v, double* padded) const {
        std::fill(padded, padded + outputs_, 0.0);
        for (std::size_t r = 0; r < indices_.size(); ++r) padded[indices_[r]] = v[static_cast<Index>(r)];
    }

    ModelPtr model_;
    std::vector<Index> indices_;
    Index outputs_ = 0;  ///< model_->output_dim(), not asked again on every VJP
};

}  // namespace ebnn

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
ModelPtr select_outputs(ModelPtr model, std::vector<Index> indices);

}  // namespace ebnn

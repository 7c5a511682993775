#pragma once
// Affine standardisation of inputs and outputs, x~ = (x - mean) / scale, and
// the exact re-expression of a network's weights under a change of scaling
// (used to fold the scaling into the network for prediction, and to keep a
// warm-started network's function when a new fit re-estimates the scaling).
#include "network.hpp"

namespace ebnn::mlp {

struct Scaler {
    Vector x_mean, x_scale;  ///< input_dim
    Vector y_mean, y_scale;  ///< output_dim

    static Scaler identity(Index input_dim, Index output_dim);
    /// Means and population standard deviations of the columns of X and Y;
    /// a feature with (near) zero spread keeps scale 1. Disabled parts stay identity.
    static Scaler fit(ConstMatrixRef X, ConstMatrixRef Y, bool inputs, bool outputs);

    bool is_identity() const;
};

/// A network g' on `to`-scaled data computing the same function of the raw
/// data as `net` does on `from`-scaled data. Output rescaling needs a linear
/// output layer (a non-linear one must have identity output scaling).
Network rescale(const Network& net, const Scaler& from, const Scaler& to);

}  // namespace ebnn::mlp

#pragma once
// What an approximator fits: values, and optionally slopes weighted per example.
#include <string_view>

#include "ebnn/types.hpp"

namespace ebnn {

struct TrainingSet {
    Matrix inputs;   ///< input_dim x n
    Matrix targets;  ///< output_dim x n
    /// (output_dim * input_dim) x n; column i is the column-major
    /// output_dim x input_dim target Jacobian S_i. Empty: no slopes.
    Matrix slopes;
    /// n weights alpha_i of the slope term. Empty: all zero.
    Vector slope_weights;

    Index size() const { return inputs.cols(); }
    Index input_dim() const { return inputs.rows(); }
    Index output_dim() const { return targets.rows(); }
    bool has_slopes() const { return slopes.size() > 0; }

    /// S_i as an output_dim x input_dim view.
    Eigen::Map<const Matrix> slope(Index i) const;
    Eigen::Map<Matrix> slope(Index i);

    /// Allocate slopes (zeros) and slope weights (zeros) for the current size.
    void allocate_slopes();

    /// Throws DimensionError on inconsistent shapes and NumericalError on any
    /// NaN/inf, naming `context` and the offending example.
    void validate(Index input_dim, Index output_dim, std::string_view context = "training set") const;
};

}  // namespace ebnn

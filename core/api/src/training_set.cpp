#include "ebnn/training_set.hpp"

#include <cmath>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn {

Eigen::Map<const Matrix> TrainingSet::slope(Index i) const {
    return {slopes.col(i).data(), output_dim(), input_dim()};
}

Eigen::Map<Matrix> TrainingSet::slope(Index i) {
    return {slopes.col(i).data(), output_dim(), input_dim()};
}

void TrainingSet::allocate_slopes() {
    slopes = Matrix::Zero(output_dim() * input_dim(), size());
    slope_weights = Vector::Zero(size());
}

namespace {

void require_finite(const Matrix& m, std::string_view context, const char* what) {
    for (Index j = 0; j < m.cols(); ++j)
        if (!m.col(j).allFinite())
            throw NumericalError(std::string(context) + ": " + what + " of example " +
                                 std::to_string(j) + " contain NaN or infinity");
}

}  // namespace

void TrainingSet::validate(Index in, Index out, std::string_view context) const {
    const std::string where(context);
    auto fail = [&](const std::string& what) { throw DimensionError(where + ": " + what); };
    if (inputs.rows() != in)
        fail("inputs have " + std::to_string(inputs.rows()) + " rows, the model expects " +
             std::to_string(in));
    if (targets.rows() != out)
        fail("targets have " + std::to_string(targets.rows()) + " rows, the model expects " +
             std::to_string(out));
    if (targets.cols() != inputs.cols())
        fail(std::to_string(inputs.cols()) + " inputs but " + std::to_string(targets.cols()) +
             " targets");
    if (has_slopes()) {
        if (slopes.rows() != in * out || slopes.cols() != size())
            fail("slopes must be " + std::to_string(in * out) + " x " + std::to_string(size()));
        if (slope_weights.size() != size())
            fail("slope_weights must have one entry per example");
        require_finite(slopes, context, "slopes");
        for (Index i = 0; i < size(); ++i)
            if (!std::isfinite(slope_weights[i]) || slope_weights[i] < 0)
                throw NumericalError(where + ": slope weight of example " + std::to_string(i) +
                                     " is not a finite non-negative number");
    }
    require_finite(inputs, context, "inputs");
    require_finite(targets, context, "targets");
}

}  // namespace ebnn

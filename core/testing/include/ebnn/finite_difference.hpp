#pragma once
// Central finite differences: the reference every analytic derivative in the
// project is checked against (tests, `ebnn check-plugin`).
#include <functional>

#include "ebnn/model.hpp"

namespace ebnn {

/// output_dim x input_dim Jacobian of `model` at x by central differences.
Matrix numerical_jacobian(const DifferentiableModel& model, ConstVectorRef x, double h = 1e-5);

/// Gradient of a scalar function by central differences.
Vector numerical_gradient(const std::function<double(ConstVectorRef)>& f, ConstVectorRef x,
                          double h = 1e-5);

/// max |a - b| / max(1, |b|) elementwise: a scale-aware error measure.
double relative_error(const Matrix& a, const Matrix& b);

}  // namespace ebnn

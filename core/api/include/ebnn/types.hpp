#pragma once
// Linear-algebra vocabulary shared by every interface.
// A batch is a matrix with one example per COLUMN (column-major Eigen keeps
// each example contiguous).
#include <Eigen/Core>

namespace ebnn {

using Index = Eigen::Index;
using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

using ConstVectorRef = Eigen::Ref<const Vector>;
using ConstMatrixRef = Eigen::Ref<const Matrix>;
using VectorRef = Eigen::Ref<Vector>;
using MatrixRef = Eigen::Ref<Matrix>;

}  // namespace ebnn

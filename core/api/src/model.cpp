#include "ebnn/model.hpp"

#include <string>

#include "ebnn/error.hpp"

namespace ebnn {

DifferentiableModel::~DifferentiableModel() = default;

void DifferentiableModel::check_input(ConstVectorRef x) const {
    if (x.size() != input_dim())
        throw DimensionError("model expects an input of size " + std::to_string(input_dim()) +
                             ", got " + std::to_string(x.size()));
}

void DifferentiableModel::predict_one(ConstVectorRef x, VectorRef y) const {
    predict_batch(x, y);  // a Vector is an n = 1 matrix
}

void DifferentiableModel::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                                          VectorRef out) const {
    predict_one(x, y);
    vjp(x, v, out);
}

void DifferentiableModel::vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const {
    for (Index i = 0; i < X.cols(); ++i) vjp(X.col(i), V.col(i), Out.col(i));
}

void DifferentiableModel::jacobian(ConstVectorRef x, MatrixRef J) const {
    Vector unit = Vector::Zero(output_dim());
    Vector row(input_dim());
    for (Index k = 0; k < output_dim(); ++k) {
        unit[k] = 1.0;
        vjp(x, unit, row);
        J.row(k) = row.transpose();
        unit[k] = 0.0;
    }
}

void DifferentiableModel::jacobian_batch(ConstMatrixRef X, MatrixRef Out) const {
    const Index out = output_dim(), in = input_dim();
    // Each column is mapped as a matrix, which no size check of Eigen's covers.
    if (X.rows() != in || Out.rows() != out * in || Out.cols() != X.cols())
        throw DimensionError("jacobian_batch expects " + std::to_string(in) + " x n inputs and " +
                             std::to_string(out * in) + " x n outputs, got " + std::to_string(X.rows()) + " x " +
                             std::to_string(X.cols()) + " and " + std::to_string(Out.rows()) + " x " +
                             std::to_string(Out.cols()));
    for (Index i = 0; i < X.cols(); ++i) {
        // Out.col(i) as the out x in matrix it flattens (Out's columns are contiguous).
        Eigen::Map<Matrix> J(Out.col(i).data(), out, in);
        jacobian(X.col(i), J);
    }
}

Vector DifferentiableModel::predict(ConstVectorRef x) const {
    check_input(x);
    Vector y(output_dim());
    predict_one(x, y);
    return y;
}

Matrix DifferentiableModel::predict_many(ConstMatrixRef X) const {
    if (X.rows() != input_dim())
        throw DimensionError("model expects inputs with " + std::to_string(input_dim()) +
                             " rows, got " + std::to_string(X.rows()));
    Matrix Y(output_dim(), X.cols());
    predict_batch(X, Y);
    return Y;
}

Vector DifferentiableModel::vjp_at(ConstVectorRef x, ConstVectorRef v) const {
    check_input(x);
    if (v.size() != output_dim())
        throw DimensionError("vjp expects a cotangent of size " + std::to_string(output_dim()) +
                             ", got " + std::to_string(v.size()));
    Vector out(input_dim());
    vjp(x, v, out);
    return out;
}

Matrix DifferentiableModel::vjp_many(ConstMatrixRef X, ConstMatrixRef V) const {
    if (X.rows() != input_dim() || V.rows() != output_dim() || V.cols() != X.cols())
        throw DimensionError("vjp_many expects " + std::to_string(input_dim()) + " x n inputs and " +
                             std::to_string(output_dim()) + " x n cotangents, got " +
                             std::to_string(X.rows()) + " x " + std::to_string(X.cols()) + " and " +
                             std::to_string(V.rows()) + " x " + std::to_string(V.cols()));
    Matrix Out(input_dim(), X.cols());
    vjp_batch(X, V, Out);
    return Out;
}

Matrix DifferentiableModel::jacobian_at(ConstVectorRef x) const {
    check_input(x);
    Matrix J(output_dim(), input_dim());
    jacobian(x, J);
    return J;
}

Matrix DifferentiableModel::jacobian_many(ConstMatrixRef X) const {
    if (X.rows() != input_dim())
        throw DimensionError("jacobian_many expects inputs with " + std::to_string(input_dim()) + " rows, got " +
                             std::to_string(X.rows()));
    Matrix Out(output_dim() * input_dim(), X.cols());
    jacobian_batch(X, Out);
    return Out;
}

}  // namespace ebnn

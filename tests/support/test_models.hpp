#pragma once
// Small analytic models with hand-written derivatives, for testing chains and
// explanation code independently of any plugin.
#include <cmath>

#include "ebnn/model.hpp"

namespace ebnn::test {

/// y_k = sin(sum_j A_kj x_j) + c_k : smooth, non-linear, easy to differentiate.
class SineLayer final : public DifferentiableModel {
public:
    SineLayer(Matrix A, Vector c) : A_(std::move(A)), c_(std::move(c)) {}
    Index input_dim() const override { return A_.cols(); }
    Index output_dim() const override { return A_.rows(); }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Y = ((A_ * X).array().sin()).matrix().colwise() + c_;
    }
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        const Vector z = A_ * x;
        out = A_.transpose() * (v.array() * z.array().cos()).matrix();
    }

private:
    Matrix A_;
    Vector c_;
};

/// y = x0 * x1 (a product: the chain rule's classic test).
class Product final : public DifferentiableModel {
public:
    Index input_dim() const override { return 2; }
    Index output_dim() const override { return 1; }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Y = (X.row(0).array() * X.row(1).array()).matrix();
    }
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        out[0] = v[0] * x[1];
        out[1] = v[0] * x[0];
    }
};

}  // namespace ebnn::test

// Values, VJPs and full Jacobians of fitted nets (so input and output scaling
// are active) against central finite differences, over architectures and
// activations.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <memory>

#include "ebnn/error.hpp"
#include "ebnn/finite_difference.hpp"
#include "mlp_helpers.hpp"

using namespace mlp_test;

namespace {

struct Arch {
    Index in, out;
    std::vector<Index> hidden;
};

/// An mlp of `arch`, fitted briefly (so input and output scaling are active).
std::shared_ptr<ebnn::Approximator> fitted(const Arch& arch, const char* hidden, const char* output) {
    auto model = make(arch.in, arch.out,
                      {{"hidden", arch.hidden},
                       {"hidden_activation", hidden},
                       {"output_activation", output},
                       {"init_scale", 2.0},
                       {"epochs", 3},
                       {"validation_fraction", 0.0}});
    model->fit(offset_data(arch.in, arch.out, 12, 3));
    return model;
}

}  // namespace

TEST_CASE("mlp: predictions, VJPs and Jacobians match finite differences") {
    const std::vector<Arch> archs = {{4, 1, {5}}, {3, 2, {6, 4}}, {3, 2, {}}, {2, 4, {}}, {9, 11, {7}}, {2, 5, {3}}};
    for (const auto& arch : archs)
        for (const char* hidden : {"sigmoid", "tanh"})
            for (const char* output : {"linear", "sigmoid"}) {
                CAPTURE(arch.in, arch.out, arch.hidden.size(), hidden, output);
                const auto model = fitted(arch, hidden, output);
                ebnn::Rng rng(11);
                Matrix X(arch.in, 4);
                for (Index j = 0; j < X.cols(); ++j) X.col(j) = random_vector(rng, arch.in, 0.0, 6.0);
                const Matrix Y = model->predict_many(X);
                for (Index j = 0; j < X.cols(); ++j) {
                    const Vector x = X.col(j);
                    const Vector y = model->predict(x);
                    CHECK(ebnn::relative_error(y, Y.col(j)) < 1e-14);

                    const Matrix J_fd = ebnn::numerical_jacobian(*model, x, 1e-6);
                    const Matrix J = model->jacobian_at(x);
                    CHECK(ebnn::relative_error(J, J_fd) < 1e-6);
                    CHECK(J_fd.norm() > 1e-3);  // the check is not vacuous

                    const Vector v = random_vector(rng, arch.out, -1.0, 1.0);
                    const Vector g = model->vjp_at(x, v);
                    CHECK(ebnn::relative_error(g, J_fd.transpose() * v) < 1e-6);

                    Vector y2(arch.out), g2(arch.in);
                    model->predict_and_vjp(x, v, y2, g2);
                    CHECK(ebnn::relative_error(y2, y) < 1e-14);
                    CHECK(ebnn::relative_error(g2, g) < 1e-14);
                }
            }
}

TEST_CASE("mlp: wrong sizes are refused with DimensionError") {
    auto model = make(3, 2, nlohmann::json::object());
    CHECK_THROWS_AS(model->predict(Vector::Zero(4)), ebnn::DimensionError);
    CHECK_THROWS_AS(model->vjp_at(Vector::Zero(3), Vector::Zero(3)), ebnn::DimensionError);
    Matrix J(2, 2);
    CHECK_THROWS_AS(model->jacobian(Vector::Zero(3), J), ebnn::DimensionError);
    ebnn::TrainingSet d = offset_data(2, 2, 5, 1);
    CHECK_THROWS_AS(model->fit(d), ebnn::DimensionError);
}

TEST_CASE("mlp: large batches (predicted in chunks) equal one-by-one predictions") {
    auto model = make(3, 2, {{"hidden", {4}}, {"epochs", 2}});
    model->fit(offset_data(3, 2, 12, 5));
    ebnn::Rng rng(9);
    Matrix X(3, 600);
    for (Index j = 0; j < X.cols(); ++j) X.col(j) = random_vector(rng, 3, 0.0, 6.0);
    const Matrix Y = model->predict_many(X);
    double worst = 0;
    for (Index j = 0; j < X.cols(); ++j)
        worst = std::max(worst, ebnn::relative_error(model->predict(X.col(j)), Y.col(j)));
    CHECK(worst < 1e-14);
}

TEST_CASE("mlp: vjp_batch matches finite differences and, up to rounding, the per-example vjp") {
    const std::vector<Arch> archs = {{4, 1, {8}}, {3, 2, {6, 4}}, {3, 2, {}}, {9, 11, {7}}, {46, 47, {15}}};
    // Batch sizes around the plugin's chunk of 256 columns, and an empty batch.
    for (const Index n : {Index{0}, Index{1}, Index{7}, Index{256}, Index{300}})
        for (const auto& arch : archs)
            for (const char* hidden : {"sigmoid", "tanh"})
                for (const char* output : {"linear", "sigmoid"}) {
                    CAPTURE(n, arch.in, arch.out, arch.hidden.size(), hidden, output);
                    const auto model = fitted(arch, hidden, output);
                    CHECK_FALSE(model->vjp_batch_exact());
                    ebnn::Rng rng(13);
                    Matrix X(arch.in, n), V(arch.out, n);
                    for (Index j = 0; j < n; ++j) {
                        X.col(j) = random_vector(rng, arch.in, 0.0, 6.0);
                        V.col(j) = random_vector(rng, arch.out, -1.0, 1.0);
                    }
                    const Matrix G = model->vjp_many(X, V);
                    REQUIRE(G.rows() == arch.in);
                    REQUIRE(G.cols() == n);
                    double worst = 0.0;  // max |batched - single| / max(|single|, tiny), in ulps of 1
                    for (Index j = 0; j < n; ++j) {
                        const Vector g = model->vjp_at(X.col(j), V.col(j));
                        const double scale = std::max(g.cwiseAbs().maxCoeff(), 1e-300);
                        worst = std::max(worst, (G.col(j) - g).cwiseAbs().maxCoeff() / scale);
                        if (j < 3) {  // finite differences are slow: a few columns
                            const Matrix J_fd = ebnn::numerical_jacobian(*model, X.col(j), 1e-6);
                            CHECK(ebnn::relative_error(G.col(j), J_fd.transpose() * V.col(j)) < 1e-6);
                        }
                    }
                    // Matrix products sum in another order than the matrix-vector
                    // products of vjp, with fused multiply-adds where the CPU has
                    // them: some ulps of the largest component.
                    const double ulps = worst / std::numeric_limits<double>::epsilon();
                    CAPTURE(ulps, ebnn::mlp::batch::target());
                    CHECK(ulps <= batched_bound_ulps());
                }
}

TEST_CASE("mlp: vjp_batch checks its shapes, vjp_many names them") {
    auto model = make(3, 2, {{"hidden", {4}}});
    Matrix X(3, 5), V(2, 5), Out(3, 5);
    X.setZero();
    V.setZero();
    CHECK_THROWS_AS(model->vjp_batch(X, V.leftCols(4), Out), ebnn::DimensionError);
    CHECK_THROWS_AS(model->vjp_batch(X, V, Out.leftCols(4)), ebnn::DimensionError);
    CHECK_THROWS_AS(model->vjp_many(X.topRows(2), V), ebnn::DimensionError);
    CHECK_THROWS_AS(model->vjp_many(X, V.topRows(1)), ebnn::DimensionError);
    CHECK(model->vjp_many(X, V).isZero());
}

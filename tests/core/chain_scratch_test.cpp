// Chains evaluate without heap allocation once a thread has warmed up (their
// intermediate values live in per-thread scratch, taken in stack order so that
// nested chains do not overwrite each other), and select_outputs' vjp_batch
// is one vjp_batch of the model with padded cotangents.
#include <catch2/catch.hpp>

#include <memory>
#include <vector>

#include "ebnn/chain.hpp"
#include "ebnn/heap_counter.hpp"
#include "ebnn/random.hpp"

using namespace ebnn;

namespace {

/// y = A x + c, allocation-free (a model that keeps the hot-path rule).
class Affine final : public DifferentiableModel {
public:
    Affine(Matrix A, Vector c) : A_(std::move(A)), c_(std::move(c)) {}
    Index input_dim() const override { return A_.cols(); }
    Index output_dim() const override { return A_.rows(); }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Y.noalias() = A_ * X;
        Y.colwise() += c_;
    }
    void vjp(ConstVectorRef, ConstVectorRef v, VectorRef out) const override { out.noalias() = A_.transpose() * v; }

private:
    Matrix A_;
    Vector c_;
};

std::shared_ptr<Affine> affine(ebnn::Rng& rng, Index out, Index in) {
    Matrix A(out, in);
    Vector c(out);
    for (Index i = 0; i < A.size(); ++i) A.data()[i] = rng.uniform(-1.0, 1.0);
    for (Index i = 0; i < c.size(); ++i) c[i] = rng.uniform(-1.0, 1.0);
    return std::make_shared<Affine>(std::move(A), std::move(c));
}

long allocations() {
    const auto counter = ebnn::heap_allocation_counter();
    REQUIRE(counter != nullptr);
    return static_cast<long>(counter().calls);
}

}  // namespace

TEST_CASE("chains: nested sequences, parallels and selections do not allocate once warm") {
    ebnn::Rng rng(5);
    const auto f1 = affine(rng, 3, 4), f2 = affine(rng, 2, 4), f3 = affine(rng, 70, 5), f4 = affine(rng, 2, 6);
    std::vector<Index> first_six{0, 1, 2, 3, 4, 5};
    // 70 outputs: select_outputs pads past its stack buffer (the wide path).
    const auto wide = ebnn::select_outputs(f3, first_six);
    const auto inner = ebnn::sequence({ebnn::parallel({f1, f2}), wide});
    const auto chain = ebnn::sequence({inner, f4});  // a chain inside a chain
    const Matrix X = Matrix::Random(4, 9), V = Matrix::Random(2, 9);
    const Matrix X_wide = Matrix::Random(5, 9);  // inputs of `wide` (5 rows; X has 4)
    Matrix Y(2, 9), G(4, 9), G_wide(5, 9);
    Vector y(2), g(4);
    auto hot_path = [&] {
        chain->predict_batch(X, Y);
        chain->predict_and_vjp(X.col(0), V.col(0), y, g);
        chain->vjp(X.col(1), V.col(1), g);
        chain->vjp_batch(X, V, G);
        wide->vjp_batch(X_wide, Matrix::Zero(6, 9).eval(), G_wide);
    };
    hot_path();
    // The warm arena gives the same numbers: the composition, written out.
    Matrix hidden(5, 9);
    hidden.topRows(3) = f1->predict_many(X);
    hidden.bottomRows(2) = f2->predict_many(X);
    const Matrix expected = f4->predict_many(f3->predict_many(hidden).topRows(6));
    hot_path();
    CHECK(Y.isApprox(expected, 1e-12));
    CHECK(chain->predict(X.col(0)).isApprox(expected.col(0), 1e-12));

    const Matrix V_fixed = Matrix::Random(6, 9);
    Matrix G_fixed(5, 9);
    const long start = allocations();
    for (int repeat = 0; repeat < 10; ++repeat) {
        chain->predict_batch(X, Y);
        chain->predict_and_vjp(X.col(0), V.col(0), y, g);
        chain->vjp(X.col(1), V.col(1), g);
        chain->vjp_batch(X, V, G);
        wide->vjp_batch(X_wide, V_fixed, G_fixed);
        wide->vjp(X_wide.col(2), V_fixed.col(2), G_fixed.col(2));
    }
    CHECK(allocations() - start == 0);
}

TEST_CASE("chains: select_outputs' vjp_batch is, column by column, its vjp") {
    ebnn::Rng rng(9);
    const auto f = affine(rng, 7, 3);
    const auto part = ebnn::select_outputs(f, {6, 0, 3});
    CHECK(part->vjp_batch_exact());  // the model's default loop is exact, and so is the selection
    const Matrix X = Matrix::Random(3, 11), V = Matrix::Random(3, 11);
    const Matrix G = part->vjp_many(X, V);
    for (Index i = 0; i < X.cols(); ++i) CHECK(G.col(i) == part->vjp_at(X.col(i), V.col(i)));
}

// QFunction::gradients: the batched dQ/ds of td_slopes is, column by column
// and bit for bit, QFunction::gradient, whether the approximator's batched VJP
// is exact (one vjp_batch call) or not (one vjp per state), with the bounds
// rule (zero where the value is clamped) and before the first fit.
#include <catch2/catch.hpp>

#include <memory>

#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/q_function.hpp"
#include "test_models.hpp"

using namespace ebnn;

namespace {

/// Column i of `q.gradients(a, S, ·)` against `q.gradient(a, S.col(i), ·)`.
void check_columns(const rl::QFunction& q, int action, const Matrix& S) {
    Matrix G(S.rows(), S.cols());
    G.setConstant(7.0);  // every column is written
    q.gradients(action, S, G);
    Vector g(S.rows());
    for (Index i = 0; i < S.cols(); ++i) {
        q.gradient(action, S.col(i), g);
        CHECK(G.col(i) == g);
    }
}

Matrix random_states(Rng& rng, Index rows, Index cols, double lo, double hi) {
    Matrix S(rows, cols);
    for (Index i = 0; i < S.size(); ++i) S.data()[i] = rng.uniform(lo, hi);
    return S;
}

}  // namespace

TEST_CASE("QFunction::gradients is gradient per state, clamped states included, for an exact batch") {
    Matrix A(1, 2);
    A << 1.0, 0.5;
    auto q = rl::QFunction::fixed({std::make_shared<test::SineLayer>(A, Vector::Zero(1))}, 100.0);
    q.set_bounds(-50.0, 50.0);
    Rng rng(3);
    const Matrix S = random_states(rng, 2, 40, -1.5, 1.5);
    Matrix values(1, S.cols());
    q.values(S, values);
    CHECK((values.array().abs() == 50.0).any());  // some states are clamped...
    CHECK((values.array().abs() < 50.0).any());   // ...and some are not
    check_columns(q, 0, S);
    check_columns(q, 0, S.leftCols(0));  // an empty batch
    Matrix wrong(3, 40);
    CHECK_THROWS_AS(q.gradients(0, S, wrong), DimensionError);
}

TEST_CASE("QFunction::gradients is gradient per state for mlp nets (inexact batches) and before a fit") {
    PluginRegistry registry;
    std::vector<std::shared_ptr<Approximator>> nets;
    for (std::uint64_t seed : {1, 2}) {
        ApproximatorSpec spec;
        spec.input_dim = 4;
        spec.output_dim = 1;
        spec.params = {{"hidden", {8}}, {"epochs", 20}, {"init_scale", 3.0}};
        spec.seed = seed;
        nets.push_back(registry.create_approximator("mlp", spec));
    }
    REQUIRE_FALSE(nets[0]->vjp_batch_exact());
    rl::QFunction q(nets, 100.0, "plugin 'mlp'");
    q.set_bounds(-100.0, 100.0);
    Rng rng(8);
    const Matrix S = random_states(rng, 4, 300, -3.0, 3.0);
    check_columns(q, 1, S);  // not fitted yet: zeros
    TrainingSet data;
    data.inputs = S;
    data.targets = (150.0 * S.row(0).array().sin()).matrix();  // beyond the bounds in places
    q.fit(0, data);
    Matrix values(2, S.cols());
    q.values(S, values);
    CHECK((values.row(0).array().abs() == 100.0).any());
    check_columns(q, 0, S);
    check_columns(q, 1, S);
}

#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include "ebnn/chain.hpp"
#include "ebnn/error.hpp"
#include "ebnn/explanation.hpp"
#include "ebnn/finite_difference.hpp"
#include "ebnn/random.hpp"
#include "test_models.hpp"

namespace {

using ebnn::Matrix;
using ebnn::Vector;

Matrix random_matrix(ebnn::Rng& rng, ebnn::Index rows, ebnn::Index cols) {
    Matrix m(rows, cols);
    for (ebnn::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-1.0, 1.0);
    return m;
}

std::shared_ptr<ebnn::test::SineLayer> sine(ebnn::Rng& rng, ebnn::Index out, ebnn::Index in) {
    return std::make_shared<ebnn::test::SineLayer>(random_matrix(rng, out, in), random_matrix(rng, out, 1).col(0));
}

void check_against_finite_differences(const ebnn::DifferentiableModel& model, ebnn::Rng& rng) {
    for (int trial = 0; trial < 5; ++trial) {
        const Vector x = random_matrix(rng, model.input_dim(), 1).col(0);
        const Matrix numeric = ebnn::numerical_jacobian(model, x);
        const Matrix J = model.jacobian_at(x);
        CHECK(ebnn::relative_error(J, numeric) < 1e-7);
        const Vector v = random_matrix(rng, model.output_dim(), 1).col(0);
        CHECK(ebnn::relative_error(model.vjp_at(x, v), numeric.transpose() * v) < 1e-7);
        Vector y(model.output_dim()), g(model.input_dim());
        model.predict_and_vjp(x, v, y, g);
        CHECK(ebnn::relative_error(y, model.predict(x)) < 1e-14);
        CHECK(ebnn::relative_error(g, numeric.transpose() * v) < 1e-7);
    }
}

}  // namespace

TEST_CASE("the cup-shaped chain f3(f1(x), f2(x)) obeys the chain rule") {
    ebnn::Rng rng(7);
    auto f1 = sine(rng, 1, 5), f2 = sine(rng, 1, 5);
    auto f3 = std::make_shared<ebnn::test::Product>();
    auto chain = ebnn::sequence({ebnn::parallel({f1, f2}), f3});
    REQUIRE(chain->input_dim() == 5);
    REQUIRE(chain->output_dim() == 1);

    const Vector x = random_matrix(rng, 5, 1).col(0);
    // Value: the composition by hand.
    CHECK(chain->predict(x)[0] == Approx(f1->predict(x)[0] * f2->predict(x)[0]).epsilon(1e-14));
    // Derivative: d(f1 f2) = f2 df1 + f1 df2.
    const Matrix expected = f2->predict(x)[0] * f1->jacobian_at(x) + f1->predict(x)[0] * f2->jacobian_at(x);
    CHECK(ebnn::relative_error(chain->jacobian_at(x), expected) < 1e-12);
    check_against_finite_differences(*chain, rng);
}

TEST_CASE("deep sequences, selections and batches agree with finite differences") {
    ebnn::Rng rng(11);
    auto picked = ebnn::select_inputs(6, {4, 0, 2});
    auto chain = ebnn::sequence({picked, sine(rng, 4, 3), sine(rng, 3, 4), sine(rng, 2, 3)});
    check_against_finite_differences(*chain, rng);
    check_against_finite_differences(*ebnn::parallel({chain, sine(rng, 3, 6), picked}), rng);

    const Matrix X = random_matrix(rng, 6, 9);
    const Matrix Y = chain->predict_many(X);
    for (ebnn::Index j = 0; j < X.cols(); ++j) CHECK(ebnn::relative_error(Y.col(j), chain->predict(Vector(X.col(j)))) < 1e-14);
}

TEST_CASE("chains refuse pieces that do not fit") {
    ebnn::Rng rng(3);
    CHECK_THROWS_AS(ebnn::sequence({sine(rng, 2, 3), sine(rng, 1, 3)}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::parallel({sine(rng, 1, 3), sine(rng, 1, 4)}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::select_inputs(3, {3}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::sequence({}), ebnn::DimensionError);
    auto model = sine(rng, 2, 3);
    CHECK_THROWS_AS(model->predict(Vector::Zero(4)), ebnn::DimensionError);
}

TEST_CASE("a model domain theory explains with value, slope and error") {
    ebnn::Rng rng(5);
    auto f = sine(rng, 1, 3);
    ebnn::ModelDomainTheory theory(f);
    const Vector x = random_matrix(rng, 3, 1).col(0);
    const double truth = f->predict(x)[0] + 0.3;
    const auto e = theory.explain(x, Vector::Constant(1, truth));
    CHECK(e.value[0] == Approx(truth - 0.3));
    CHECK(e.delta == Approx(0.3));
    CHECK(ebnn::relative_error(theory.slope(x), f->jacobian_at(x)) < 1e-15);
    CHECK_THROWS_AS(theory.explain(x, Vector::Zero(2)), ebnn::DimensionError);
}

TEST_CASE("a domain theory's analysis by pull-back is the cotangent times its slope, one VJP") {
    ebnn::Rng rng(8);
    auto f = sine(rng, 4, 3);
    const ebnn::ModelDomainTheory theory(f);
    const Vector x = random_matrix(rng, 3, 1).col(0), c = random_matrix(rng, 4, 1).col(0);
    Vector pulled(3);
    theory.pull_back(x, c, pulled);
    CHECK(pulled == f->vjp_at(x, c));  // bit for bit: it is the model's VJP
    CHECK(ebnn::relative_error(pulled, theory.slope(x).transpose() * c) < 1e-14);
    Vector observed(4);
    observed << 1.0, -2.0, 0.5, 0.0;
    const Vector value = f->predict(x);
    CHECK(theory.explain(x, observed).delta == Approx(std::sqrt((value - observed).squaredNorm() / 4.0)));
    CHECK(ebnn::explanation_error(value, observed) == theory.explain(x, observed).delta);
    Vector into(4);
    CHECK(theory.explain_into(x, observed, into) == theory.explain(x, observed).delta);
    CHECK(into == value);
    Vector too_short(3);
    CHECK_THROWS_AS(theory.explain_into(x, observed, too_short), ebnn::DimensionError);
    CHECK_THROWS_AS(theory.explain(Vector::Zero(2), observed), ebnn::DimensionError);
}

TEST_CASE("select_outputs is a chain stage: the chosen outputs, and the VJP of the zero-padded cotangent") {
    ebnn::Rng rng(9);
    // Contiguous (an action model's sensation part), scattered, and more
    // outputs than fit the stack buffer.
    for (const auto& [outputs, indices] : std::vector<std::pair<ebnn::Index, std::vector<ebnn::Index>>>{
             {5, {0, 1, 2, 3}}, {5, {4}}, {6, {5, 0, 3}}, {80, {1, 79, 40}}, {80, {10, 11, 12, 13, 14}}}) {
        auto f = sine(rng, outputs, 3);
        const auto part = ebnn::select_outputs(f, indices);
        REQUIRE(part->input_dim() == 3);
        REQUIRE(part->output_dim() == static_cast<ebnn::Index>(indices.size()));
        check_against_finite_differences(*part, rng);
        const Vector x = random_matrix(rng, 3, 1).col(0), v = random_matrix(rng, part->output_dim(), 1).col(0);
        Vector padded = Vector::Zero(outputs);
        for (std::size_t r = 0; r < indices.size(); ++r) padded[indices[r]] = v[static_cast<ebnn::Index>(r)];
        CHECK(part->vjp_at(x, v) == f->vjp_at(x, padded));  // bit for bit
        const Vector all = f->predict(x), y = part->predict(x);
        for (std::size_t r = 0; r < indices.size(); ++r) CHECK(y[static_cast<ebnn::Index>(r)] == all[indices[r]]);
    }
    auto f = sine(rng, 3, 2);
    CHECK_THROWS_AS(ebnn::select_outputs(f, {3}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::select_outputs(f, {-1}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::select_outputs(f, {1, 1}), ebnn::DimensionError);
    CHECK_THROWS_AS(ebnn::select_outputs(nullptr, {0}), ebnn::DimensionError);
}

TEST_CASE("the default jacobian_batch is jacobian column by column, bit for bit") {
    ebnn::Rng rng(17);
    auto chain = ebnn::sequence({sine(rng, 4, 3), sine(rng, 2, 4)});
    REQUIRE(chain->jacobian_batch_exact());
    const Matrix X = random_matrix(rng, 3, 6);
    const Matrix Out = chain->jacobian_many(X);
    REQUIRE(Out.rows() == 2 * 3);
    REQUIRE(Out.cols() == 6);
    for (ebnn::Index j = 0; j < X.cols(); ++j) {
        const Matrix J = chain->jacobian_at(Vector(X.col(j)));
        CHECK(Out.col(j) == Eigen::Map<const Vector>(J.data(), J.size()));
    }
    CHECK_THROWS_AS(chain->jacobian_many(X.topRows(2)), ebnn::DimensionError);
    Matrix too_short(5, 6), too_narrow(6, 5);
    CHECK_THROWS_AS(chain->jacobian_batch(X, too_short), ebnn::DimensionError);
    CHECK_THROWS_AS(chain->jacobian_batch(X, too_narrow), ebnn::DimensionError);
}

// Learning: slopes help from few examples; bad numbers are refused; the
// held-out split and warm starts behave as documented; seeds determine all.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "ebnn/error.hpp"
#include "ebnn/finite_difference.hpp"
#include "mlp_helpers.hpp"

using namespace mlp_test;
using Catch::Matchers::Contains;

namespace {

/// RMS error of a 1-D model against f on a dense grid of [lo, hi].
template <class F>
double rms_error(const ebnn::Approximator& model, F f, double lo, double hi) {
    const Index n = 201;
    Matrix X(1, n);
    for (Index j = 0; j < n; ++j) X(0, j) = lo + (hi - lo) * static_cast<double>(j) / (n - 1);
    const Matrix Y = model.predict_many(X);
    double sum = 0;
    for (Index j = 0; j < n; ++j) sum += std::pow(Y(0, j) - f(X(0, j)), 2);
    return std::sqrt(sum / n);
}

ebnn::TrainingSet sine_examples(bool with_slopes) {
    const std::vector<double> xs = {-2.0, -1.1, -0.2, 0.7, 1.4, 2.0};
    ebnn::TrainingSet d;
    d.inputs.resize(1, static_cast<Index>(xs.size()));
    d.targets.resize(1, static_cast<Index>(xs.size()));
    for (std::size_t j = 0; j < xs.size(); ++j) {
        d.inputs(0, static_cast<Index>(j)) = xs[j];
        d.targets(0, static_cast<Index>(j)) = std::sin(2.0 * xs[j]);
    }
    if (with_slopes) {
        d.allocate_slopes();
        for (std::size_t j = 0; j < xs.size(); ++j) {
            d.slopes(0, static_cast<Index>(j)) = 2.0 * std::cos(2.0 * xs[j]);
            d.slope_weights[static_cast<Index>(j)] = 1.0;
        }
    }
    return d;
}

const nlohmann::json kSineParams = {{"hidden", {12}},       {"hidden_activation", "tanh"},
                                    {"learning_rate", 0.02}, {"epochs", 3000},
                                    {"batch_size", 8},      {"init_scale", 2.0}};

}  // namespace

TEST_CASE("mlp: fitting known slopes from six points beats fitting values alone") {
    const auto f = [](double x) { return std::sin(2.0 * x); };
    double ebnn_error = 0, backprop_error = 0;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        auto backprop = make(1, 1, kSineParams, seed);
        auto ebnn = make(1, 1, kSineParams, seed);
        const auto r_bp = backprop->fit(sine_examples(false));
        const auto r_ebnn = ebnn->fit(sine_examples(true));
        CHECK(r_bp.slope_loss == 0.0);
        CHECK(r_ebnn.slope_loss < 0.05);
        CHECK(r_ebnn.value_loss < 0.01);
        CHECK(std::isnan(r_ebnn.validation_loss));  // too few examples for a split
        CHECK(r_ebnn.epochs == 3000);
        backprop_error += rms_error(*backprop, f, -2.0, 2.0) / 3;
        ebnn_error += rms_error(*ebnn, f, -2.0, 2.0) / 3;
    }
    INFO("held-out RMS: EBNN " << ebnn_error << ", backprop " << backprop_error);
    CHECK(ebnn_error < 0.5 * backprop_error);
    CHECK(ebnn_error < 0.1);
}

TEST_CASE("mlp: zero slope weights cost nothing and change nothing") {
    // Slopes present but all alpha = 0 train exactly like no slopes.
    ebnn::TrainingSet with = sine_examples(true);
    with.slope_weights.setZero();
    auto a = make(1, 1, kSineParams, 4);
    auto b = make(1, 1, kSineParams, 4);
    a->fit(with);
    b->fit(sine_examples(false));
    const Matrix X = Eigen::RowVectorXd::LinSpaced(17, -2.0, 2.0);
    CHECK((a->predict_many(X).array() == b->predict_many(X).array()).all());
}

TEST_CASE("mlp: NaN or infinity in the data is a NumericalError") {
    auto model = make(1, 1, kSineParams);
    ebnn::TrainingSet d = sine_examples(true);
    d.inputs(0, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(model->fit(d), ebnn::NumericalError);
    d = sine_examples(true);
    d.targets(0, 1) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(model->fit(d), ebnn::NumericalError);
    d = sine_examples(true);
    d.slopes(0, 3) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(model->fit(d), ebnn::NumericalError);
}

TEST_CASE("mlp: an exploding learning rate is a NumericalError naming the epoch") {
    auto model = make(1, 1, {{"optimizer", "sgd"}, {"learning_rate", 1e6}, {"epochs", 200}});
    const Vector x = Vector::Constant(1, 0.3);
    const Vector before = model->predict(x);
    CHECK_THROWS_AS(model->fit(sine_examples(true)), ebnn::NumericalError);
    CHECK_THROWS_WITH(model->fit(sine_examples(true)), Contains("in epoch"));
    // The failed fit left the model as it was.
    CHECK(model->predict(x)[0] == before[0]);
}

TEST_CASE("mlp: the held-out split stops early and restores the best weights") {
    auto model = make(2, 1, {{"hidden", {16}}, {"epochs", 2000}, {"patience", 20},
                             {"learning_rate", 0.05}, {"validation_fraction", 0.25}});
    // Noisy targets: the training loss keeps falling, the held-out one turns.
    ebnn::TrainingSet d = offset_data(2, 1, 40, 21);
    ebnn::Rng noise(8);
    for (Index j = 0; j < d.size(); ++j) d.targets(0, j) += noise.uniform(-0.3, 0.3);
    const auto r = model->fit(d);
    CHECK(r.early_stopped);
    CHECK(r.epochs < 2000);
    CHECK(std::isfinite(r.validation_loss));
    CHECK(r.validation_loss > 0);
}

TEST_CASE("mlp: a warm start keeps the function when the scaling changes") {
    // A second fit on differently scaled data with a negligible step size:
    // the network is re-expressed for the new scaling, not reinterpreted.
    auto model = make(3, 2, {{"epochs", 50}, {"validation_fraction", 0.0}});
    model->fit(offset_data(3, 2, 30, 1));
    ebnn::Rng rng(2);
    const Vector x = random_vector(rng, 3, 0.0, 5.0);
    const Vector before = model->predict(x);
    auto tiny = make(3, 2, {{"epochs", 1}, {"learning_rate", 1e-12}, {"validation_fraction", 0.0}});
    std::stringstream bytes;
    model->save(bytes);
    tiny->load(bytes);
    ebnn::TrainingSet other = offset_data(3, 2, 30, 99);
    other.inputs = other.inputs * 4.0 - Matrix::Constant(3, 30, 7.0);
    other.targets.array() *= 3.0;
    tiny->fit(other);
    CHECK(ebnn::relative_error(tiny->predict(x), before) < 1e-9);
}

TEST_CASE("mlp: the same seed gives identical weights, another seed others") {
    const nlohmann::json params = {{"hidden", {6, 5}}, {"epochs", 40}, {"batch_size", 7}};
    const ebnn::TrainingSet d = offset_data(3, 2, 40, 5);
    auto a = make(3, 2, params, 42), b = make(3, 2, params, 42), c = make(3, 2, params, 43);
    const auto ra = a->fit(d), rb = b->fit(d);
    c->fit(d);
    CHECK(ra.epochs == rb.epochs);
    CHECK(ra.value_loss == rb.value_loss);
    std::stringstream sa, sb;
    a->save(sa);
    b->save(sb);
    CHECK(sa.str() == sb.str());  // identical weights, bit for bit
    const Matrix X = d.inputs.leftCols(10);
    CHECK((a->predict_many(X).array() == b->predict_many(X).array()).all());
    CHECK((a->predict_many(X).array() != c->predict_many(X).array()).any());
}

TEST_CASE("mlp: reported losses are means in the caller's units") {
    auto model = make(2, 2, {{"epochs", 30}, {"validation_fraction", 0.0}});
    ebnn::TrainingSet d = offset_data(2, 2, 16, 3);
    d.targets *= 50.0;  // far from standardised
    d.allocate_slopes();
    for (Index j = 0; j < d.size(); ++j) {
        d.slopes.col(j) << 1.0, -2.0, 0.5, 3.0;
        d.slope_weights[j] = j % 2 ? 0.25 : 0.0;
    }
    const auto r = model->fit(d);
    double value = 0, slope = 0;
    for (Index j = 0; j < d.size(); ++j) {
        value += (model->predict(d.inputs.col(j)) - d.targets.col(j)).squaredNorm();
        slope += d.slope_weights[j] * (model->jacobian_at(d.inputs.col(j)) - d.slope(j)).squaredNorm();
    }
    CHECK(r.value_loss == Approx(value / d.size()).epsilon(1e-9));
    CHECK(r.slope_loss == Approx(slope / d.size()).epsilon(1e-9));
    CHECK(r.slope_loss > 0);
}

TEST_CASE("mlp: in 2-D too, slopes from eight points beat values alone") {
    // f(x) = sin(x0) cos(x1) on [-1.5, 1.5]^2; eight seeded points.
    auto f = [](double a, double b) { return std::sin(a) * std::cos(b); };
    ebnn::Rng rng(12);
    ebnn::TrainingSet values, both;
    values.inputs.resize(2, 8);
    values.targets.resize(1, 8);
    for (Index j = 0; j < 8; ++j) {
        values.inputs.col(j) = random_vector(rng, 2, -1.5, 1.5);
        values.targets(0, j) = f(values.inputs(0, j), values.inputs(1, j));
    }
    both = values;
    both.allocate_slopes();
    for (Index j = 0; j < 8; ++j) {
        const double a = both.inputs(0, j), b = both.inputs(1, j);
        both.slope(j) << std::cos(a) * std::cos(b), -std::sin(a) * std::sin(b);
        both.slope_weights[j] = 1.0;
    }
    Matrix grid(2, 21 * 21);
    for (Index i = 0; i < 21; ++i)
        for (Index k = 0; k < 21; ++k) grid.col(i * 21 + k) << -1.5 + 0.15 * i, -1.5 + 0.15 * k;
    auto rms = [&](const ebnn::Approximator& model) {
        const Matrix Y = model.predict_many(grid);
        double sum = 0;
        for (Index j = 0; j < grid.cols(); ++j) sum += std::pow(Y(0, j) - f(grid(0, j), grid(1, j)), 2);
        return std::sqrt(sum / static_cast<double>(grid.cols()));
    };
    double e_ebnn = 0, e_bp = 0;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        auto bp = make(2, 1, kSineParams, seed), eb = make(2, 1, kSineParams, seed);
        bp->fit(values);
        eb->fit(both);
        e_bp += rms(*bp) / 3;
        e_ebnn += rms(*eb) / 3;
    }
    INFO("held-out RMS: EBNN " << e_ebnn << ", backprop " << e_bp);
    CHECK(e_ebnn < 0.5 * e_bp);
}

TEST_CASE("mlp: with scaling the first fit does not depend on the units of x and y") {
    // Inputs in millimetres instead of metres, outputs x 1000: the standardised
    // problems are the same, so are the fitted functions (up to rounding).
    const nlohmann::json params = {{"hidden", {6}}, {"epochs", 100}, {"validation_fraction", 0.0}};
    ebnn::TrainingSet metres = offset_data(2, 1, 20, 8), millimetres = metres;
    millimetres.inputs *= 1000.0;
    millimetres.targets *= 1000.0;
    auto a = make(2, 1, params, 5), b = make(2, 1, params, 5);
    a->fit(metres);
    b->fit(millimetres);
    const Vector x = (Vector(2) << 2.5, 4.0).finished();
    CHECK(b->predict(1000.0 * x)[0] == Approx(1000.0 * a->predict(x)[0]).epsilon(1e-6));
    CHECK(ebnn::relative_error(b->jacobian_at(1000.0 * x), a->jacobian_at(x)) < 1e-6);
}

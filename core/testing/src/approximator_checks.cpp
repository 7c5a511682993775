// The approximator checks of building and fitting, of the derivatives and
// of bad training data (the others: approximator_const_checks.cpp,
// approximator_file_checks.cpp).
#include "approximator_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/finite_difference.hpp"

namespace ebnn::conformance {

namespace {

double slope_loss(const Approximator& model, const TrainingSet& data) {
    Matrix J(model.output_dim(), model.input_dim());
    double total = 0.0;
    for (Index i = 0; i < data.size(); ++i) {
        model.jacobian(data.inputs.col(i), J);
        total += (J - data.slope(i)).squaredNorm();
    }
    return total / static_cast<double>(data.size());
}

double variance_loss(const TrainingSet& data) {
    const Vector mean = data.targets.rowwise().mean();
    return (data.targets.colwise() - mean).colwise().squaredNorm().mean();
}

std::string sci(double x) { return fmt::format("{:.2e}", x); }

}  // namespace

std::string check_construction(const ModelFactory& factory, const Problem& problem) {
    build_untrained(factory, problem);
    return fmt::format("{}->{}, untrained model predicts finite values", problem.in, problem.out);
}

std::string check_value_fit(const ReferenceFit& fit, const Problem& problem, const ConformanceOptions& options) {
    require(fit.model != nullptr, "skipped: no model");
    if (fit.fit_error) std::rethrow_exception(fit.fit_error);
    const double baseline = variance_loss(problem.train);
    const double after = value_loss(*fit.model, problem.train);
    const std::string measured = fmt::format("value loss {} -> {} (constant predictor {})", sci(fit.untrained_loss),
                                             sci(after), sci(baseline));
    // A poor fit still leaves a model whose derivatives can be checked.
    require(after < options.fit_fraction * baseline && after < fit.untrained_loss,
            measured + fmt::format(", needs < {} x constant predictor and < untrained", options.fit_fraction));
    require(std::isfinite(fit.report.value_loss), "FitReport.value_loss is not finite");
    return measured;
}

std::string check_fit_determinism(const Approximator& reference, const ModelFactory& factory, const Problem& problem) {
    auto twin = factory.make(factory.spec().seed);
    twin->fit(problem.train);
    require(identical(predictions(reference, problem.batch), predictions(*twin, problem.batch)),
            "two models with the same seed fitted on the same data predict differently");
    return "same seed + same data -> bitwise identical predictions";
}

std::string check_slope_fit(const Approximator& reference, const ModelFactory& factory, const Problem& problem,
                            const ConformanceOptions& options) {
    const std::uint64_t seed = factory.spec().seed;
    Rng rng(derive_seed(seed, "conformance/slopes"));
    const TrainingSet with_slopes = problem.target.sample(rng, options.slope_examples, true);
    TrainingSet values_only = with_slopes;
    values_only.slopes.resize(0, 0);
    values_only.slope_weights.resize(0);
    auto a = factory.make(seed + 1);
    auto b = factory.make(seed + 1);
    a->fit(values_only);
    b->fit(with_slopes);
    if (!reference.supports_slopes()) {
        require(identical(predictions(*a, problem.batch), predictions(*b, problem.batch)),
                "supports_slopes() is false but slope targets change the fit");
        return "supports_slopes() = false; slope targets are ignored";
    }
    const double without = slope_loss(*a, with_slopes), with = slope_loss(*b, with_slopes);
    const std::string measured = fmt::format("slope loss {} (values only) -> {} (values + slopes), {} examples",
                                             sci(without), sci(with), options.slope_examples);
    require(with < options.slope_fit_fraction * without,
            measured + fmt::format(", needs < {} x", options.slope_fit_fraction));
    return measured;
}

std::string check_jacobian_vs_finite_differences(const Approximator& model, const Problem& problem,
                                                 const ConformanceOptions& options) {
    double worst = 0.0;
    Matrix J(problem.out, problem.in);
    for (Index p = 0; p < problem.probes.cols(); ++p) {
        model.jacobian(problem.probes.col(p), J);
        require(J.allFinite(), "jacobian is not finite");
        worst = std::max(worst, relative_error(J, numerical_jacobian(model, problem.probes.col(p), options.fd_step)));
    }
    require(worst <= options.fd_tolerance,
            fmt::format("max error {} > tolerance {}", sci(worst), sci(options.fd_tolerance)));
    return fmt::format("max error {} (tol {}, {} points)", sci(worst), sci(options.fd_tolerance),
                       problem.probes.cols());
}

std::string check_vjp_vs_jacobian(const Approximator& model, const Problem& problem,
                                  const ConformanceOptions& options) {
    double worst = 0.0;
    Matrix J(problem.out, problem.in);
    Vector g(problem.in);
    for (Index p = 0; p < problem.probes.cols(); ++p) {
        model.jacobian(problem.probes.col(p), J);
        model.vjp(problem.probes.col(p), problem.cotangents.col(p), g);
        worst = std::max(worst, relative_error(g, J.transpose() * problem.cotangents.col(p)));
    }
    require(worst <= options.consistency_tolerance, fmt::format("vjp(x, v) != J(x)^T v: max error {}", sci(worst)));
    return fmt::format("max error {} (tol {})", sci(worst), sci(options.consistency_tolerance));
}

std::string check_predict_and_vjp_vs_parts(const Approximator& model, const Problem& problem,
                                           const ConformanceOptions& options) {
    double worst = 0.0;
    Vector y(problem.out), y1(problem.out), g(problem.in), g1(problem.in);
    for (Index p = 0; p < problem.probes.cols(); ++p) {
        const auto x = problem.probes.col(p);
        const auto v = problem.cotangents.col(p);
        model.predict_and_vjp(x, v, y, g);
        model.predict_one(x, y1);
        model.vjp(x, v, g1);
        worst = std::max({worst, relative_error(y, y1), relative_error(g, g1)});
    }
    require(worst <= options.consistency_tolerance, fmt::format("max error {}", sci(worst)));
    return fmt::format("max error {} (tol {})", sci(worst), sci(options.consistency_tolerance));
}

std::string check_predict_batch_vs_predict_one(const Approximator& model, const Problem& problem,
                                               const ConformanceOptions& options) {
    const Index out = problem.out;
    const Matrix& batch = problem.batch;
    // Write into the middle of a larger matrix: outputs are Eigen::Ref
    // views with an outer stride, and nothing outside may be touched.
    constexpr double kSentinel = -12345.678;
    Matrix big = Matrix::Constant(out + 2, batch.cols() + 2, kSentinel);
    model.predict_batch(batch, big.block(1, 1, out, batch.cols()));
    Matrix border = big;
    border.block(1, 1, out, batch.cols()).setConstant(kSentinel);
    require((border.array() == kSentinel).all(), "predict_batch wrote outside its output block");
    double worst = 0.0;
    Vector y(out);
    for (Index c = 0; c < batch.cols(); ++c) {
        y.setConstant(std::numeric_limits<double>::quiet_NaN());
        model.predict_one(batch.col(c), y);
        worst = std::max(worst, relative_error(big.block(1, 1 + c, out, 1), y));
        require(!y.hasNaN(), "predict_one left an output unwritten");
    }
    require(worst <= options.consistency_tolerance, fmt::format("max error {}", sci(worst)));
    return fmt::format("{} columns, max error {} (tol {})", batch.cols(), sci(worst),
                       sci(options.consistency_tolerance));
}

std::string check_batched_derivatives(const Approximator& model, const Problem& problem,
                                      const ConformanceOptions& options) {
    const Index in = problem.in, out = problem.out, n = problem.probes.cols();
    Matrix G(in, n), Js(out * in, n), J(out, in);
    model.vjp_batch(problem.probes, problem.cotangents, G);
    model.jacobian_batch(problem.probes, Js);
    Vector g(in);
    double worst_vjp = 0.0, worst_jacobian = 0.0;
    for (Index p = 0; p < n; ++p) {
        model.vjp(problem.probes.col(p), problem.cotangents.col(p), g);
        model.jacobian(problem.probes.col(p), J);
        const Eigen::Map<const Vector> flat(J.data(), J.size());
        require(!model.vjp_batch_exact() || G.col(p) == g,
                fmt::format("vjp_batch_exact() is true but column {} differs from vjp", p));
        require(!model.jacobian_batch_exact() || Js.col(p) == flat,
                fmt::format("jacobian_batch_exact() is true but column {} differs from jacobian", p));
        worst_vjp = std::max(worst_vjp, relative_error(G.col(p), g));
        worst_jacobian = std::max(worst_jacobian, relative_error(Js.col(p), flat));
    }
    require(worst_vjp <= options.consistency_tolerance && worst_jacobian <= options.consistency_tolerance,
            fmt::format("vjp_batch vs vjp: max error {}, jacobian_batch vs jacobian: {}", sci(worst_vjp),
                        sci(worst_jacobian)));
    auto kind = [](bool exact) { return exact ? "bitwise" : "up to rounding"; };
    return fmt::format("vjp_batch {} (max error {}), jacobian_batch {} (max error {}), tol {}",
                       kind(model.vjp_batch_exact()), sci(worst_vjp), kind(model.jacobian_batch_exact()),
                       sci(worst_jacobian), sci(options.consistency_tolerance));
}

std::string check_nan_refused(const ModelFactory& factory, const Problem& problem) {
    auto fresh = factory.make(factory.spec().seed);
    TrainingSet bad = problem.train;
    bad.inputs(problem.in - 1, 7) = std::numeric_limits<double>::quiet_NaN();
    expect_throw<NumericalError>([&] { fresh->fit(bad); }, "NaN input", "NumericalError");
    bad = problem.train;
    bad.targets(0, 3) = std::numeric_limits<double>::infinity();
    expect_throw<NumericalError>([&] { fresh->fit(bad); }, "infinite target", "NumericalError");
    if (fresh->supports_slopes()) {
        bad = problem.sloped;
        bad.slopes(0, 5) = std::numeric_limits<double>::quiet_NaN();
        expect_throw<NumericalError>([&] { fresh->fit(bad); }, "NaN slope", "NumericalError");
    }
    return std::string("NaN/inf in inputs, targets") + (fresh->supports_slopes() ? ", slopes" : "") +
           " -> NumericalError";
}

std::string check_wrong_size_refused(const ModelFactory& factory, const Problem& problem) {
    auto fresh = factory.make(factory.spec().seed);
    TrainingSet bad = problem.train;
    bad.inputs.conservativeResize(problem.in + 1, Eigen::NoChange);
    bad.inputs.row(problem.in).setZero();
    expect_throw<DimensionError>([&] { fresh->fit(bad); }, "inputs with one row too many", "DimensionError");
    return fmt::format("{}-row inputs for a {}-input model -> DimensionError", problem.in + 1, problem.in);
}

}  // namespace ebnn::conformance

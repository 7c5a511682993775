#include "approximator_fixtures.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "ebnn/registry.hpp"

namespace ebnn::conformance {

namespace fs = std::filesystem;

Matrix uniform_matrix(Rng& rng, Index rows, Index cols, double lo, double hi) {
    Matrix m(rows, cols);
    for (Index j = 0; j < cols; ++j)
        for (Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(lo, hi);
    return m;
}

Target::Target(Rng& rng, Index in, Index out) : A(out, in), b(out) {
    for (Index k = 0; k < out; ++k) {
        for (Index j = 0; j < in; ++j) A(k, j) = 0.9 * rng.normal();
        b[k] = rng.uniform(-1.0, 1.0);
    }
}

TrainingSet Target::sample(Rng& rng, Index n, bool slopes) const {
    TrainingSet data;
    data.inputs = uniform_matrix(rng, A.cols(), n);
    const Matrix z = (A * data.inputs).colwise() + b;
    data.targets = z.array().sin().matrix();
    if (slopes) {
        data.allocate_slopes();
        for (Index i = 0; i < n; ++i) {
            data.slope(i) = z.col(i).array().cos().matrix().asDiagonal() * A;
            data.slope_weights[i] = 1.0;
        }
    }
    return data;
}

Problem make_problem(const ConformanceOptions& options) {
    const Index in = options.input_dim, out = options.output_dim;
    Rng data_rng(derive_seed(options.seed, "conformance/data"));
    Target target(data_rng, in, out);
    TrainingSet train = target.sample(data_rng, 40, false);
    Rng after_train = data_rng;
    TrainingSet sloped = target.sample(after_train, 12, true);
    Rng probe_rng(derive_seed(options.seed, "conformance/probes"));
    Matrix probes = uniform_matrix(probe_rng, in, 6);
    Matrix cotangents = uniform_matrix(probe_rng, out, probes.cols());
    Matrix batch = uniform_matrix(probe_rng, in, 13);
    return Problem{in,     out, std::move(target), std::move(train), std::move(sloped), std::move(probes),
                   std::move(cotangents), std::move(batch)};
}

ModelFactory::ModelFactory(PluginUnderTest plugin, Index in, Index out, const nlohmann::json& resolved_params,
                           std::uint64_t seed)
    : plugin_(std::move(plugin)), spec_{in, out, resolved_params, seed} {}

std::shared_ptr<Approximator> ModelFactory::make(std::uint64_t seed) const {
    require(!spec_.params.is_null(), "skipped: parameters did not resolve");
    ApproximatorSpec s = spec_;
    s.seed = seed;
    return plugin_.registry.create_approximator(plugin_.ref, s, "check-plugin");
}

double value_loss(const Approximator& model, const TrainingSet& data) {
    Matrix Y(model.output_dim(), data.size());
    model.predict_batch(data.inputs, Y);
    return (Y - data.targets).colwise().squaredNorm().mean();
}

Matrix predictions(const Approximator& model, const Matrix& X) {
    Matrix Y(model.output_dim(), X.cols());
    model.predict_batch(X, Y);
    return Y;
}


Untrained build_untrained(const ModelFactory& factory, const Problem& problem) {
    const Index in = problem.in, out = problem.out;
    auto model = factory.make(factory.spec().seed);
    require(model->input_dim() == in && model->output_dim() == out,
            fmt::format("built for {}->{}, reports {}->{}", in, out, model->input_dim(), model->output_dim()));
    const double loss = value_loss(*model, problem.train);
    require(std::isfinite(loss), "the untrained model predicts NaN or infinity");
    return {std::move(model), loss};
}

ReferenceFit fit_reference(const ModelFactory& factory, const Problem& problem) {
    ReferenceFit fit;
    std::shared_ptr<Approximator> model;
    try {
        Untrained untrained = build_untrained(factory, problem);
        model = std::move(untrained.model);
        fit.untrained_loss = untrained.loss;
    } catch (const std::exception&) {
        return fit;  // no model: "construction" says why
    }
    try {
        fit.report = model->fit(problem.train);
    } catch (...) {
        fit.fit_error = std::current_exception();
    }
    fit.model = std::move(model);
    return fit;
}

ScratchDir::ScratchDir(const fs::path& given, std::uint64_t seed) {
    if (!given.empty()) {
        path = given;
        fs::create_directories(path);
        return;
    }
    // Unique per process and call; not part of any result.
    const auto now = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    Rng rng(derive_seed(seed ^ now, std::to_string(::getpid())));
    path = fs::temp_directory_path() / fmt::format("ebnn-check-{:016x}", rng.next());
    fs::create_directories(path);
    owned = true;
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    if (owned) fs::remove_all(path, ec);
}

ApproximatorFixtures::ApproximatorFixtures(PluginUnderTest plugin, std::string plugin_name,
                                           const nlohmann::json& resolved_params, const ConformanceOptions& options)
    : plugin_(plugin),
      plugin_name_(std::move(plugin_name)),
      options_(options),
      problem_(make_problem(options)),
      factory_(plugin, options.input_dim, options.output_dim, resolved_params, options.seed) {}

void ApproximatorFixtures::create_with(const nlohmann::json& params) const {
    plugin_.registry.create_approximator(
        plugin_.ref, ApproximatorSpec{options_.input_dim, options_.output_dim, params, options_.seed},
        "check-plugin");
}

const ReferenceFit& ApproximatorFixtures::reference_fit() {
    if (!reference_) reference_ = fit_reference(factory_, problem_);
    return *reference_;
}

const Approximator& ApproximatorFixtures::reference() {
    const ReferenceFit& fit = reference_fit();
    require(fit.model != nullptr && !fit.fit_error, "skipped: no fitted model (see construction / value fit)");
    return *fit.model;
}

ModelFiles ApproximatorFixtures::files() {
    if (!scratch_) scratch_.emplace(options_.scratch_dir, options_.seed);
    return ModelFiles{plugin_.registry, plugin_name_, ModelFileExpectation{problem_.in, problem_.out, plugin_.ref},
                      scratch_->path};
}

}  // namespace ebnn::conformance

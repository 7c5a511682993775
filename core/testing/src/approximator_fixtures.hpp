#pragma once
// The fixtures of the approximator checks: the test problem, fresh models of
// the plugin under test, the fitted reference model and a folder for model
// files. Each is made from the options alone, never from what a check did,
// so a check sees the same fixtures whichever checks ran before it.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "conformance_support.hpp"
#include "ebnn/approximator.hpp"
#include "ebnn/conformance.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/random.hpp"
#include "ebnn/training_set.hpp"

namespace ebnn::conformance {

Matrix uniform_matrix(Rng& rng, Index rows, Index cols, double lo = -1.0, double hi = 1.0);

/// The smooth target the fits are measured on: f_k(x) = sin(a_k . x + b_k).
struct Target {
    Matrix A;  // output_dim x input_dim
    Vector b;

    Target(Rng& rng, Index in, Index out);
    TrainingSet sample(Rng& rng, Index n, bool slopes) const;
};

/// The data the checks read: a target, examples of it, probe points with a
/// cotangent each, and a batch of inputs.
struct Problem {
    Index in, out;
    Target target;
    TrainingSet train;   ///< 40 examples, values only
    TrainingSet sloped;  ///< 12 examples with slopes, drawn after `train`
    Matrix probes;       ///< 6 points
    Matrix cotangents;   ///< one per probe
    Matrix batch;        ///< 13 points
};

Problem make_problem(const ConformanceOptions& options);

/// Fresh models of the plugin under test, built from the resolved params.
class ModelFactory {
public:
    /// `resolved_params` null: the params did not resolve, and make() says so.
    ModelFactory(PluginUnderTest plugin, Index in, Index out, const nlohmann::json& resolved_params,
                 std::uint64_t seed);
    /// A new model with seed `seed` (CheckFailed "skipped: ..." if the
    /// params did not resolve).
    std::shared_ptr<Approximator> make(std::uint64_t seed) const;
    /// What the models are built from, with the checker's seed.
    const ApproximatorSpec& spec() const { return spec_; }

private:
    PluginUnderTest plugin_;
    ApproximatorSpec spec_;
};

/// Mean squared error of the model's predictions on `data`.
double value_loss(const Approximator& model, const TrainingSet& data);

/// The model's predictions for the columns of X.
Matrix predictions(const Approximator& model, const Matrix& X);

/// A model built with the checker's seed, with its value loss on
/// `problem.train` before any fit: CheckFailed (the "construction" FAIL
/// detail) if it reports the wrong dimensions or predicts NaN or infinity.
struct Untrained {
    std::shared_ptr<Approximator> model;
    double loss;
};
Untrained build_untrained(const ModelFactory& factory, const Problem& problem);

/// The model the checks of a fitted model share read-only: built as
/// build_untrained does and fitted once on `problem.train`.
struct ReferenceFit {
    std::shared_ptr<const Approximator> model;  ///< null: it could not be built
    double untrained_loss = std::numeric_limits<double>::quiet_NaN();
    FitReport report;
    std::exception_ptr fit_error;  ///< what fit() threw, if it did
};
ReferenceFit fit_reference(const ModelFactory& factory, const Problem& problem);

/// How the checks write and read model files: each check its own file names
/// in one scratch folder.
struct ModelFiles {
    PluginRegistry& registry;
    std::string plugin_name;  ///< what files name: the plugin's registered name
    /// Loading builds the model from the reference the user gave, which may
    /// be a path off the search path.
    ModelFileExpectation expectation;
    std::filesystem::path dir;
};

/// A scratch folder removed on destruction (unless it was given).
struct ScratchDir {
    std::filesystem::path path;
    bool owned = false;
    ScratchDir(const std::filesystem::path& given, std::uint64_t seed);
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    ~ScratchDir();
};

/// Every fixture of the approximator checks. The problem and the factory
/// are made at once; the reference fit and the scratch folder on first use
/// (the same whichever check asks first), then shared read-only.
class ApproximatorFixtures {
public:
    ApproximatorFixtures(PluginUnderTest plugin, std::string plugin_name, const nlohmann::json& resolved_params,
                         const ConformanceOptions& options);

    const ConformanceOptions& options() const { return options_; }
    const PluginUnderTest& plugin() const { return plugin_; }
    /// Creates a model with these params, unresolved (for "bad parameters refused").
    void create_with(const nlohmann::json& params) const;
    const Problem& problem() const { return problem_; }
    const ModelFactory& factory() const { return factory_; }
    const ReferenceFit& reference_fit();
    /// The fitted reference model; CheckFailed "skipped: ..." if it could
    /// not be built or fitted.
    const Approximator& reference();
    ModelFiles files();

private:
    PluginUnderTest plugin_;
    std::string plugin_name_;
    const ConformanceOptions& options_;
    Problem problem_;
    ModelFactory factory_;
    std::optional<ReferenceFit> reference_;
    std::optional<ScratchDir> scratch_;
};

}  // namespace ebnn::conformance

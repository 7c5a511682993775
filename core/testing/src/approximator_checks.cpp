#include "approximator_checks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/finite_difference.hpp"
#include "ebnn/heap_counter.hpp"
#include "ebnn/model_file.hpp"

namespace ebnn::conformance {

namespace fs = std::filesystem;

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

Matrix predictions(const Approximator& model, const Matrix& X) {
    Matrix Y(model.output_dim(), X.cols());
    model.predict_batch(X, Y);
    return Y;
}

std::string payload_of(const Approximator& model) {
    std::ostringstream out;
    model.save(out);
    return std::move(out).str();
}

ApproximatorSpec spec_with_seed(ApproximatorSpec spec, std::uint64_t seed) {
    spec.seed = seed;
    return spec;
}

std::string sci(double x) { return fmt::format("{:.2e}", x); }

/// A second fitted model, unlike the reference, for the plugin's own load()
/// to be tried on.
std::shared_ptr<Approximator> other_model(const ModelFactory& factory, const Problem& problem) {
    const std::uint64_t seed = factory.spec().seed;
    Rng rng(derive_seed(seed, "conformance/other"));
    auto other = factory.make(seed + 2);
    other->fit(problem.target.sample(rng, 25, false));
    return other;
}

/// The plugin's own load(): every defect is a ModelFileError, and the
/// object it was called on is left exactly as it was (strong guarantee).
void require_refused(Approximator& model, const Matrix& batch, const std::string& bytes, const std::string& what) {
    const Matrix before = predictions(model, batch);
    std::istringstream in(bytes);
    expect_throw<ModelFileError>([&] { model.load(in); }, what, "ModelFileError");
    require(identical(before, predictions(model, batch)), what + ": refused, but the model was changed");
}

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

std::string check_no_allocation(const Approximator& model, const Problem& problem) {
    const HeapAllocationCounter count = heap_allocation_counter();
    if (!count)
        return "not measured: this program counts no heap allocations "
               "(`ebnn check-plugin` does; see ebnn/heap_counter.hpp)";
    const Matrix &probes = problem.probes, &cotangents = problem.cotangents, &batch = problem.batch;
    // The methods of the learner's inner loops, with caller-sized outputs
    // as it passes them; the first calls may grow a per-thread scratch
    // buffer, the later ones may not allocate. (jacobian() is not one of
    // them: its default, rows by VJP, allocates its two vectors.)
    Matrix Y(problem.out, batch.cols());
    Vector y(problem.out), g(problem.in);
    const std::vector<std::pair<const char*, std::function<void(Index)>>> methods = {
        {"predict_batch", [&](Index) { model.predict_batch(batch, Y); }},
        {"predict_one", [&](Index p) { model.predict_one(probes.col(p), y); }},
        {"vjp", [&](Index p) { model.vjp(probes.col(p), cotangents.col(p), g); }},
        {"predict_and_vjp", [&](Index p) { model.predict_and_vjp(probes.col(p), cotangents.col(p), y, g); }},
    };
    std::string allocating;
    constexpr int kRepeats = 5;
    for (const auto& [name, call] : methods) {
        for (Index p = 0; p < probes.cols(); ++p) call(p);  // warm-up
        const std::uint64_t before = count().calls;
        for (int r = 0; r < kRepeats; ++r)
            for (Index p = 0; p < probes.cols(); ++p) call(p);
        const std::uint64_t made = count().calls - before;
        if (made > 0)
            allocating += fmt::format("{}{} ({} allocations in {} calls)", allocating.empty() ? "" : ", ", name,
                                      made, kRepeats * probes.cols());
    }
    require(allocating.empty(), "allocates on the heap after warm-up: " + allocating);
    return fmt::format("{} calls of each after warm-up: no heap allocation", kRepeats * probes.cols());
}

std::string check_thread_safety(const Approximator& model, const Problem& problem, const ConformanceOptions& options) {
    const Index in = problem.in, out = problem.out;
    const Matrix &probes = problem.probes, &cotangents = problem.cotangents, &batch = problem.batch;
    // Every const method on one shared object from many threads at once,
    // each call compared with the single-threaded result. A race in
    // shared scratch memory shows as a wrong result only when another
    // thread writes the scratch between one call's write and its read,
    // so the threads call with different arguments (each walks the
    // probes from its own offset), every method in turn (a thread
    // preempted inside one is overtaken by others calling it), more
    // threads than cores (preemption inside a method is what exposes a
    // race on a loaded machine), for a minimum time. The first wrong
    // result stops them.
    struct Outputs {
        Vector y, g, y2, g2;
        Matrix J, Y;
    };
    auto sized = [&] {
        return Outputs{Vector(out), Vector(in), Vector(out), Vector(in), Matrix(out, in), Matrix(out, batch.cols())};
    };
    // Method k on probe p into r; true if it matches `want`.
    constexpr int kMethods = 5;
    const char* const method_names[kMethods] = {"predict_one", "vjp", "predict_and_vjp", "jacobian", "predict_batch"};
    auto call = [&](int k, Index p, Outputs& r) {
        switch (k) {
            case 0: model.predict_one(probes.col(p), r.y); break;
            case 1: model.vjp(probes.col(p), cotangents.col(p), r.g); break;
            case 2: model.predict_and_vjp(probes.col(p), cotangents.col(p), r.y2, r.g2); break;
            case 3: model.jacobian(probes.col(p), r.J); break;
            default: model.predict_batch(batch, r.Y); break;
        }
    };
    auto matches = [&](int k, const Outputs& r, const Outputs& want) {
        switch (k) {
            case 0: return identical(r.y, want.y);
            case 1: return identical(r.g, want.g);
            case 2: return identical(r.y2, want.y2) && identical(r.g2, want.g2);
            case 3: return identical(r.J, want.J);
            default: return identical(r.Y, want.Y);
        }
    };
    std::vector<Outputs> reference;
    for (Index p = 0; p < probes.cols(); ++p) {
        reference.push_back(sized());
        for (int k = 0; k < kMethods; ++k) call(k, p, reference.back());
    }

    const int threads = std::max(2, options.threads);
    // What exposes a race is a call overtaken by another thread's call of
    // the same object (concurrently, or while it was preempted): run at
    // least race_seconds and until enough calls were overtaken, which on
    // a loaded machine takes longer (at most 20 x race_seconds).
    constexpr long kMinOvertaken = 20000;
    std::atomic<long> calls{0}, completed{0}, overtaken{0};
    const auto now = std::chrono::steady_clock::now();
    const auto until = now + std::chrono::duration<double>(options.race_seconds);
    const auto hard_until = now + std::chrono::duration<double>(20 * options.race_seconds);
    ThreadRace race;
    const std::string failure = race.run(threads, [&](int t) {
        Outputs r = sized();
        long made = 0;
        for (long round = 0; !race.stopped(); ++round) {
            const auto time = std::chrono::steady_clock::now();
            if (time >= hard_until || (time >= until && overtaken.load() >= kMinOvertaken)) break;
            long overtaken_here = 0;
            for (Index q = 0; q < probes.cols(); ++q) {
                const Index p = (q + t + round) % probes.cols();
                for (int k = 0; k < kMethods; ++k) {
                    const long before = completed.load(std::memory_order_relaxed);
                    call(k, p, r);
                    overtaken_here += completed.fetch_add(1, std::memory_order_relaxed) != before;
                    ++made;
                    if (!matches(k, r, reference[static_cast<std::size_t>(p)]))
                        race.fail(fmt::format("{} at probe {} on thread {} differs from the single-threaded result",
                                              method_names[k], p, t));
                }
            }
            overtaken += overtaken_here;
        }
        calls += made;
    });
    require(failure.empty(), fmt::format("{} ({} threads, {} calls, {} overtaken by another thread's)", failure,
                                         threads, calls.load(), overtaken.load()));
    return fmt::format("{} threads, {} calls of the const methods on one object, {} overtaken by another "
                       "thread's: identical",
                       threads, calls.load(), overtaken.load());
}

std::string check_save_load_round_trip(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files, const Problem& problem) {
    const fs::path path = files.dir / "model.ebnn";
    save_model_file(path, files.plugin_name, factory.spec(), reference);
    const LoadedModel loaded = load_model_file(path, files.registry, files.expectation);
    require(loaded.model->input_dim() == problem.in && loaded.model->output_dim() == problem.out,
            "dimensions changed");
    require(identical(predictions(reference, problem.batch), predictions(*loaded.model, problem.batch)),
            "loaded model predicts differently");
    Vector g(problem.in), g1(problem.in);
    for (Index p = 0; p < problem.probes.cols(); ++p) {
        reference.vjp(problem.probes.col(p), problem.cotangents.col(p), g);
        loaded.model->vjp(problem.probes.col(p), problem.cotangents.col(p), g1);
        require(identical(g, g1), "loaded model has a different vjp");
    }
    require(payload_of(*loaded.model) == payload_of(reference), "saving the loaded model gives different bytes");
    return fmt::format("{} payload bytes; predictions, vjp and re-saved bytes identical", payload_of(reference).size());
}

std::string check_refit_after_load(const ModelFactory& factory, const ModelFiles& files, const Problem& problem) {
    // A loaded model must carry everything a later fit uses (learned
    // weights, scaling, random streams, ...): fitted once, saved, loaded,
    // then both fitted again on the same data, it and the original must
    // stay indistinguishable.
    const std::uint64_t seed = factory.spec().seed;
    Rng rng(derive_seed(seed, "conformance/refit"));
    auto original = factory.make(seed + 3);
    original->fit(problem.train);
    const fs::path path = files.dir / "refit.ebnn";
    save_model_file(path, files.plugin_name, spec_with_seed(factory.spec(), seed + 3), *original);
    const LoadedModel loaded = load_model_file(path, files.registry, files.expectation);
    for (int round = 1; round <= 2; ++round) {
        const TrainingSet more = problem.target.sample(rng, 30, false);
        original->fit(more);
        loaded.model->fit(more);
        require(identical(predictions(*original, problem.batch), predictions(*loaded.model, problem.batch)),
                fmt::format("after fit {} on new data the loaded model predicts differently from the "
                            "original: its saved state misses something fit() uses",
                            round));
    }
    return "fitted, saved, loaded, then fitted twice more: predictions identical";
}

std::string check_corrupt_file_refused(const Approximator& reference, const ModelFactory& factory,
                                       const ModelFiles& files) {
    const fs::path good = files.dir / "intact.ebnn", bad = files.dir / "bad.ebnn";
    save_model_file(good, files.plugin_name, factory.spec(), reference);
    const std::string bytes = read_file(good);
    for (const std::size_t cut : {bytes.size() / 2, bytes.size() - 1}) {
        write_file_atomically(bad, std::string_view(bytes).substr(0, cut));
        expect_throw<ModelFileError>([&] { load_model_file(bad, files.registry, files.expectation); },
                                     fmt::format("file cut to {} of {} bytes", cut, bytes.size()), "ModelFileError");
    }
    std::string flipped = bytes;
    flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
    write_file_atomically(bad, flipped);
    expect_throw<ModelFileError>([&] { load_model_file(bad, files.registry, files.expectation); },
                                 "file with a flipped byte", "ModelFileError");
    return "truncated and corrupted files -> ModelFileError";
}

std::string check_truncated_payload_refused(const Approximator& reference, const ModelFactory& factory,
                                            const Problem& problem) {
    auto other = other_model(factory, problem);
    const std::string payload = payload_of(reference);
    require(!payload.empty(), "save() wrote nothing");
    const std::vector<std::size_t> cuts = {0, 1, payload.size() / 4, payload.size() / 2, 3 * payload.size() / 4,
                                           payload.size() - 1};
    int tried = 0;
    for (const std::size_t cut : cuts) {
        if (cut >= payload.size()) continue;
        require_refused(*other, problem.batch, payload.substr(0, cut),
                        fmt::format("payload cut to {} of {} bytes", cut, payload.size()));
        ++tried;
    }
    return fmt::format("{} cuts -> ModelFileError, model unchanged", tried);
}

std::string check_trailing_bytes_refused(const Approximator& reference, const ModelFactory& factory,
                                         const Problem& problem) {
    auto other = other_model(factory, problem);
    require_refused(*other, problem.batch, payload_of(reference) + std::string("\x01trailing", 9),
                    "payload with 9 extra bytes");
    return "extra bytes -> ModelFileError, model unchanged";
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

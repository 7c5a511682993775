#include "ebnn/conformance.hpp"

#include <unistd.h>

#include <algorithm>

#include <atomic>
#include <chrono>
#include <cmath>
#include <latch>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <typeinfo>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "conformance_support.hpp"
#include "ebnn/finite_difference.hpp"
#include "ebnn/heap_counter.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"

namespace ebnn {

namespace fs = std::filesystem;

bool ConformanceReport::passed() const { return !checks.empty() && failures() == 0; }

int ConformanceReport::failures() const {
    int n = 0;
    for (const auto& c : checks) n += c.passed ? 0 : 1;
    return n;
}

const CheckResult& ConformanceReport::at(const std::string& name) const {
    for (const auto& c : checks)
        if (c.name == name) return c;
    throw std::out_of_range("conformance check '" + name + "' was not run");
}

std::string ConformanceReport::format() const {
    std::string text = fmt::format("check-plugin: {} {} from {}\n",
                                   resolved_name.empty() ? plugin : resolved_name, version,
                                   file.empty() ? "(not loaded)" : file);
    for (const auto& c : checks)
        text += fmt::format("  {}  {:<34} {}\n", c.passed ? "PASS" : "FAIL", c.name, c.detail);
    const int failed = failures();
    text += fmt::format("{} checks: {} passed, {} failed -> {}\n", checks.size(),
                        static_cast<int>(checks.size()) - failed, failed,
                        passed() ? "CONFORMS" : "DOES NOT CONFORM");
    return text;
}

const std::vector<std::string>& conformance_check_names() {
    static const std::vector<std::string> names = conformance::after_plugin_checks({
        "construction",
        "value fit",
        "fit determinism",
        "jacobian vs finite differences",
        "vjp vs jacobian",
        "predict_and_vjp vs parts",
        "predict_batch vs predict_one",
        "no allocation in const methods",
        "slope fit",
        "save/load round trip",
        "refit after load",
        "corrupt model file refused",
        "truncated payload refused",
        "trailing bytes refused",
        "NaN in training data refused",
        "wrong-sized data refused",
        "thread safety",
    });
    return names;
}

namespace conformance {

std::string short_error(const std::exception& e) {
    std::string what;
    for (const char c : std::string(e.what())) {
        if (c == '\n') what += " |";
        else if (c != ' ' || what.empty() || what.back() != ' ') what += c;
    }
    if (what.size() > 400) what = what.substr(0, 397) + "...";
    return what;
}

std::string exception_kind(const std::exception& e) {
    if (dynamic_cast<const ConfigError*>(&e)) return "ConfigError";
    if (dynamic_cast<const PluginError*>(&e)) return "PluginError";
    if (dynamic_cast<const ModelFileError*>(&e)) return "ModelFileError";
    if (dynamic_cast<const NumericalError*>(&e)) return "NumericalError";
    if (dynamic_cast<const DimensionError*>(&e)) return "DimensionError";
    if (dynamic_cast<const Error*>(&e)) return "ebnn::Error";
    return typeid(e).name();
}

void run_check(ConformanceReport& report, const std::string& name, const std::function<std::string()>& body) {
    CheckResult result{name, false, ""};
    try {
        result.detail = body();
        result.passed = true;
    } catch (const CheckFailed& e) {
        result.detail = e.what();
    } catch (const std::exception& e) {
        result.detail = "threw " + exception_kind(e) + ": " + short_error(e);
    } catch (...) {
        result.detail = "threw a non-std exception";
    }
    report.checks.push_back(std::move(result));
}

std::vector<std::string> after_plugin_checks(const std::vector<std::string>& kind_checks) {
    std::vector<std::string> names = {"metadata", "parameter schema", "defaults validate", "bad parameters refused"};
    names.insert(names.end(), kind_checks.begin(), kind_checks.end());
    return names;
}

std::string ThreadRace::run(int threads, const std::function<void(int)>& body) {
    std::latch start(threads + 1);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            start.arrive_and_wait();
            try {
                body(t);
            } catch (const std::exception& e) {
                fail(fmt::format("thread {} threw {}: {}", t, exception_kind(e), short_error(e)));
            }
        });
    start.arrive_and_wait();
    for (auto& th : pool) th.join();
    return first_;
}

void ThreadRace::fail(const std::string& what) {
    std::lock_guard lock(mutex_);
    if (first_.empty()) first_ = what;
    stop_ = true;
}

bool identical(ConstMatrixRef a, ConstMatrixRef b) {
    if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
    for (Index j = 0; j < a.cols(); ++j)
        for (Index i = 0; i < a.rows(); ++i)
            if (!(a(i, j) == b(i, j) || (std::isnan(a(i, j)) && std::isnan(b(i, j))))) return false;
    return true;
}

std::string open_plugin(PluginRegistry& registry, const std::string& name_or_path, PluginKind kind,
                        ConformanceReport& report) {
    report.plugin = name_or_path;
    const PluginInfo& info = registry.info(name_or_path);  // PluginError: not found, not loadable
    report.resolved_name = info.name;
    report.file = info.file.string();
    report.version = info.version;
    if (info.kind != kind)
        throw PluginError(fmt::format("plugin '{}' ({}) is an {} plugin, not an {}", info.name,
                                      info.file.string(), to_string(info.kind), to_string(kind)));
    if (name_or_path != info.name) {
        try {
            std::error_code ec;
            if (fs::equivalent(registry.info(info.name).file, info.file, ec)) return info.name;
        } catch (const PluginError&) {
            // Not on the search path under its name: model files will name the path.
        }
    }
    return name_or_path;
}

nlohmann::json check_metadata_and_schema(PluginRegistry& registry, const std::string& ref,
                                         const nlohmann::json& params, ConformanceReport& report) {
    run_check(report, "metadata", [&] {
        const PluginInfo& info = registry.info(ref);
        require(info.api_version == kPluginApiVersion,
                fmt::format("API version {}, host speaks {}", info.api_version, kPluginApiVersion));
        require(!info.name.empty(), "empty name");
        require(info.file.filename() == PluginRegistry::file_name(info.name),
                "file " + info.file.filename().string() + " should be named " +
                    PluginRegistry::file_name(info.name));
        require(!info.version.empty(), "empty version string");
        require(!info.description.empty(), "empty description");
        return fmt::format("{} '{}' {}, API {}", to_string(info.kind), info.name, info.version, info.api_version);
    });

    run_check(report, "parameter schema", [&] {
        const auto& schema = registry.info(ref).parameter_schema;
        check_schema(schema, "parameter schema of '" + ref + "'");
        require(schema.value("type", "") == "object", "top level must be \"type\": \"object\"");
        require(schema.contains("additionalProperties") && schema["additionalProperties"] == false,
                "top level must say \"additionalProperties\": false");
        const auto props = schema.value("properties", nlohmann::json::object());
        for (const auto& [key, prop] : props.items()) {
            require(prop.contains("description"), "property '" + key + "' has no \"description\"");
            require(prop.contains("default"), "property '" + key + "' has no \"default\"");
        }
        return fmt::format("valid draft-07, {} properties, each with description and default", props.size());
    });

    bool defaults_ok = false;
    run_check(report, "defaults validate", [&] {
        const auto defaults = registry.resolve_params(ref, nlohmann::json::object(), "check-plugin");
        defaults_ok = true;
        return "defaults: " + defaults.dump();
    });
    // The plugin's defaults are its own business (a FAIL line); a --params
    // block that does not validate is the caller's mistake: one ConfigError.
    if (!defaults_ok) return nullptr;
    return registry.resolve_params(ref, params, "check-plugin --params");
}

void check_unknown_key_refused(ConformanceReport& report,
                               const std::function<void(const nlohmann::json& params)>& create) {
    run_check(report, "bad parameters refused", [&] {
        expect_throw<ConfigError>([&] { create({{"no_such_key", 1}}); }, "params {\"no_such_key\": 1}",
                                  "ConfigError");
        return std::string("{\"no_such_key\": 1} -> ConfigError");
    });
}

}  // namespace conformance

namespace {

using namespace conformance;

Matrix uniform_matrix(Rng& rng, Index rows, Index cols, double lo = -1.0, double hi = 1.0) {
    Matrix m(rows, cols);
    for (Index j = 0; j < cols; ++j)
        for (Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(lo, hi);
    return m;
}

/// The smooth target the fits are measured on: f_k(x) = sin(a_k . x + b_k).
struct Target {
    Matrix A;  // output_dim x input_dim
    Vector b;

    Target(Rng& rng, Index in, Index out) : A(out, in), b(out) {
        for (Index k = 0; k < out; ++k) {
            for (Index j = 0; j < in; ++j) A(k, j) = 0.9 * rng.normal();
            b[k] = rng.uniform(-1.0, 1.0);
        }
    }
    TrainingSet sample(Rng& rng, Index n, bool slopes) const {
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
};

double value_loss(const Approximator& model, const TrainingSet& data) {
    Matrix Y(model.output_dim(), data.size());
    model.predict_batch(data.inputs, Y);
    return (Y - data.targets).colwise().squaredNorm().mean();
}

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

/// A scratch folder removed on destruction (unless it was given).
struct ScratchDir {
    fs::path path;
    bool owned = false;
    explicit ScratchDir(const fs::path& given, std::uint64_t seed) {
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
    ~ScratchDir() {
        std::error_code ec;
        if (owned) fs::remove_all(path, ec);
    }
};

}  // namespace

ConformanceReport check_approximator_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                            const ConformanceOptions& options) {
    using namespace conformance;
    ConformanceReport report;
    // A plugin that is missing, not an approximator, or given params that do
    // not validate is one error (PluginError, ConfigError), not a report.
    const std::string ref = open_plugin(registry, name_or_path, PluginKind::approximator, report);
    const Index in = options.input_dim, out = options.output_dim;
    std::shared_ptr<Approximator> model, twin;
    ApproximatorSpec spec;
    Rng data_rng(derive_seed(options.seed, "conformance/data"));
    const Target target(data_rng, in, out);
    const TrainingSet train = target.sample(data_rng, 40, false);
    Rng probe_rng(derive_seed(options.seed, "conformance/probes"));
    const Matrix probes = uniform_matrix(probe_rng, in, 6);
    const Matrix cotangents = uniform_matrix(probe_rng, out, probes.cols());
    const Matrix batch = uniform_matrix(probe_rng, in, 13);
    auto need_model = [&] { require(model != nullptr, "skipped: no fitted model (see construction / value fit)"); };
    auto make = [&](std::uint64_t seed) {
        ApproximatorSpec s = spec;
        s.seed = seed;
        return registry.create_approximator(ref, s, "check-plugin");
    };

    const nlohmann::json resolved_params = check_metadata_and_schema(registry, ref, options.params, report);
    check_unknown_key_refused(report, [&](const nlohmann::json& params) {
        registry.create_approximator(ref, ApproximatorSpec{in, out, params, options.seed}, "check-plugin");
    });

    double loss_before = std::numeric_limits<double>::quiet_NaN();
    run_check(report, "construction", [&] {
        require(!resolved_params.is_null(), "skipped: parameters did not resolve");
        spec = ApproximatorSpec{in, out, resolved_params, options.seed};
        auto fresh = make(options.seed);
        require(fresh->input_dim() == in && fresh->output_dim() == out,
                fmt::format("built for {}->{}, reports {}->{}", in, out, fresh->input_dim(), fresh->output_dim()));
        loss_before = value_loss(*fresh, train);
        require(std::isfinite(loss_before), "the untrained model predicts NaN or infinity");
        model = std::move(fresh);
        return fmt::format("{}->{}, untrained model predicts finite values", in, out);
    });

    run_check(report, "value fit", [&] {
        require(model != nullptr, "skipped: no model");
        const double baseline = variance_loss(train);
        const FitReport fit = model->fit(train);
        const double after = value_loss(*model, train);
        const std::string measured =
            fmt::format("value loss {} -> {} (constant predictor {})", sci(loss_before), sci(after), sci(baseline));
        // A poor fit still leaves a model whose derivatives can be checked.
        require(after < options.fit_fraction * baseline && after < loss_before,
                measured + fmt::format(", needs < {} x constant predictor and < untrained", options.fit_fraction));
        require(std::isfinite(fit.value_loss), "FitReport.value_loss is not finite");
        return measured;
    });

    run_check(report, "fit determinism", [&] {
        need_model();
        twin = make(options.seed);
        twin->fit(train);
        require(identical(predictions(*model, batch), predictions(*twin, batch)),
                "two models with the same seed fitted on the same data predict differently");
        return std::string("same seed + same data -> bitwise identical predictions");
    });

    run_check(report, "jacobian vs finite differences", [&] {
        need_model();
        double worst = 0.0;
        Matrix J(out, in);
        for (Index p = 0; p < probes.cols(); ++p) {
            model->jacobian(probes.col(p), J);
            require(J.allFinite(), "jacobian is not finite");
            worst = std::max(worst, relative_error(J, numerical_jacobian(*model, probes.col(p), options.fd_step)));
        }
        require(worst <= options.fd_tolerance,
                fmt::format("max error {} > tolerance {}", sci(worst), sci(options.fd_tolerance)));
        return fmt::format("max error {} (tol {}, {} points)", sci(worst), sci(options.fd_tolerance), probes.cols());
    });

    run_check(report, "vjp vs jacobian", [&] {
        need_model();
        double worst = 0.0;
        Matrix J(out, in);
        Vector g(in);
        for (Index p = 0; p < probes.cols(); ++p) {
            model->jacobian(probes.col(p), J);
            model->vjp(probes.col(p), cotangents.col(p), g);
            worst = std::max(worst, relative_error(g, J.transpose() * cotangents.col(p)));
        }
        require(worst <= options.consistency_tolerance,
                fmt::format("vjp(x, v) != J(x)^T v: max error {}", sci(worst)));
        return fmt::format("max error {} (tol {})", sci(worst), sci(options.consistency_tolerance));
    });

    run_check(report, "predict_and_vjp vs parts", [&] {
        need_model();
        double worst = 0.0;
        Vector y(out), y1(out), g(in), g1(in);
        for (Index p = 0; p < probes.cols(); ++p) {
            model->predict_and_vjp(probes.col(p), cotangents.col(p), y, g);
            model->predict_one(probes.col(p), y1);
            model->vjp(probes.col(p), cotangents.col(p), g1);
            worst = std::max({worst, relative_error(y, y1), relative_error(g, g1)});
        }
        require(worst <= options.consistency_tolerance, fmt::format("max error {}", sci(worst)));
        return fmt::format("max error {} (tol {})", sci(worst), sci(options.consistency_tolerance));
    });

    run_check(report, "predict_batch vs predict_one", [&] {
        need_model();
        // Write into the middle of a larger matrix: outputs are Eigen::Ref
        // views with an outer stride, and nothing outside may be touched.
        constexpr double kSentinel = -12345.678;
        Matrix big = Matrix::Constant(out + 2, batch.cols() + 2, kSentinel);
        model->predict_batch(batch, big.block(1, 1, out, batch.cols()));
        Matrix border = big;
        border.block(1, 1, out, batch.cols()).setConstant(kSentinel);
        require((border.array() == kSentinel).all(), "predict_batch wrote outside its output block");
        double worst = 0.0;
        Vector y(out);
        for (Index c = 0; c < batch.cols(); ++c) {
            y.setConstant(std::numeric_limits<double>::quiet_NaN());
            model->predict_one(batch.col(c), y);
            worst = std::max(worst, relative_error(big.block(1, 1 + c, out, 1), y));
            require(!y.hasNaN(), "predict_one left an output unwritten");
        }
        require(worst <= options.consistency_tolerance, fmt::format("max error {}", sci(worst)));
        return fmt::format("{} columns, max error {} (tol {})", batch.cols(), sci(worst),
                           sci(options.consistency_tolerance));
    });

    run_check(report, "no allocation in const methods", [&] {
        need_model();
        const HeapAllocationCounter count = heap_allocation_counter();
        if (!count)
            return std::string("not measured: this program counts no heap allocations "
                               "(`ebnn check-plugin` does; see ebnn/heap_counter.hpp)");
        // The methods of the learner's inner loops, with caller-sized outputs
        // as it passes them; the first calls may grow a per-thread scratch
        // buffer, the later ones may not allocate. (jacobian() is not one of
        // them: its default, rows by VJP, allocates its two vectors.)
        Matrix Y(out, batch.cols());
        Vector y(out), g(in);
        const std::vector<std::pair<const char*, std::function<void(Index)>>> methods = {
            {"predict_batch", [&](Index) { model->predict_batch(batch, Y); }},
            {"predict_one", [&](Index p) { model->predict_one(probes.col(p), y); }},
            {"vjp", [&](Index p) { model->vjp(probes.col(p), cotangents.col(p), g); }},
            {"predict_and_vjp", [&](Index p) { model->predict_and_vjp(probes.col(p), cotangents.col(p), y, g); }},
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
    });

    run_check(report, "slope fit", [&] {
        need_model();
        Rng rng(derive_seed(options.seed, "conformance/slopes"));
        const TrainingSet with_slopes = target.sample(rng, options.slope_examples, true);
        TrainingSet values_only = with_slopes;
        values_only.slopes.resize(0, 0);
        values_only.slope_weights.resize(0);
        auto a = make(options.seed + 1);
        auto b = make(options.seed + 1);
        a->fit(values_only);
        b->fit(with_slopes);
        if (!model->supports_slopes()) {
            require(identical(predictions(*a, batch), predictions(*b, batch)),
                    "supports_slopes() is false but slope targets change the fit");
            return std::string("supports_slopes() = false; slope targets are ignored");
        }
        const double without = slope_loss(*a, with_slopes), with = slope_loss(*b, with_slopes);
        const std::string measured = fmt::format("slope loss {} (values only) -> {} (values + slopes), {} examples",
                                                 sci(without), sci(with), options.slope_examples);
        require(with < options.slope_fit_fraction * without,
                measured + fmt::format(", needs < {} x", options.slope_fit_fraction));
        return measured;
    });

    ScratchDir scratch(options.scratch_dir, options.seed);
    const fs::path model_path = scratch.path / "model.ebnn";
    // Files name the plugin by its registered name; loading builds it from
    // the reference the user gave, which may be a path off the search path.
    const ModelFileExpectation expectation{in, out, ref};
    run_check(report, "save/load round trip", [&] {
        need_model();
        save_model_file(model_path, report.resolved_name, spec, *model);
        const LoadedModel loaded = load_model_file(model_path, registry, expectation);
        require(loaded.model->input_dim() == in && loaded.model->output_dim() == out, "dimensions changed");
        require(identical(predictions(*model, batch), predictions(*loaded.model, batch)),
                "loaded model predicts differently");
        Vector g(in), g1(in);
        for (Index p = 0; p < probes.cols(); ++p) {
            model->vjp(probes.col(p), cotangents.col(p), g);
            loaded.model->vjp(probes.col(p), cotangents.col(p), g1);
            require(identical(g, g1), "loaded model has a different vjp");
        }
        require(payload_of(*loaded.model) == payload_of(*model), "saving the loaded model gives different bytes");
        return fmt::format("{} payload bytes; predictions, vjp and re-saved bytes identical", payload_of(*model).size());
    });

    run_check(report, "refit after load", [&] {
        need_model();
        // A loaded model must carry everything a later fit uses (learned
        // weights, scaling, random streams, ...): fitted once, saved, loaded,
        // then both fitted again on the same data, it and the original must
        // stay indistinguishable.
        Rng rng(derive_seed(options.seed, "conformance/refit"));
        auto original = make(options.seed + 3);
        original->fit(train);
        const fs::path path = scratch.path / "refit.ebnn";
        save_model_file(path, report.resolved_name, spec_with_seed(spec, options.seed + 3), *original);
        const LoadedModel loaded = load_model_file(path, registry, expectation);
        for (int round = 1; round <= 2; ++round) {
            const TrainingSet more = target.sample(rng, 30, false);
            original->fit(more);
            loaded.model->fit(more);
            require(identical(predictions(*original, batch), predictions(*loaded.model, batch)),
                    fmt::format("after fit {} on new data the loaded model predicts differently from the "
                                "original: its saved state misses something fit() uses",
                                round));
        }
        return std::string("fitted, saved, loaded, then fitted twice more: predictions identical");
    });

    run_check(report, "corrupt model file refused", [&] {
        need_model();
        const std::string bytes = read_file(model_path);
        const fs::path bad = scratch.path / "bad.ebnn";
        for (const std::size_t cut : {bytes.size() / 2, bytes.size() - 1}) {
            write_file_atomically(bad, std::string_view(bytes).substr(0, cut));
            expect_throw<ModelFileError>([&] { load_model_file(bad, registry, expectation); },
                                         fmt::format("file cut to {} of {} bytes", cut, bytes.size()), "ModelFileError");
        }
        std::string flipped = bytes;
        flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
        write_file_atomically(bad, flipped);
        expect_throw<ModelFileError>([&] { load_model_file(bad, registry, expectation); }, "file with a flipped byte",
                                     "ModelFileError");
        return std::string("truncated and corrupted files -> ModelFileError");
    });

    // The plugin's own load(): every defect is a ModelFileError, and the
    // object it was called on is left exactly as it was (strong guarantee).
    auto refuses = [&](const std::string& bytes, const std::string& what) {
        require(twin != nullptr, "skipped: no second model");
        const Matrix before = predictions(*twin, batch);
        std::istringstream in_stream(bytes);
        expect_throw<ModelFileError>([&] { twin->load(in_stream); }, what, "ModelFileError");
        require(identical(before, predictions(*twin, batch)), what + ": refused, but the model was changed");
    };
    run_check(report, "truncated payload refused", [&] {
        need_model();
        Rng rng(derive_seed(options.seed, "conformance/other"));
        twin = make(options.seed + 2);
        twin->fit(target.sample(rng, 25, false));
        const std::string payload = payload_of(*model);
        require(!payload.empty(), "save() wrote nothing");
        std::vector<std::size_t> cuts = {0, 1, payload.size() / 4, payload.size() / 2,
                                         3 * payload.size() / 4, payload.size() - 1};
        int tried = 0;
        for (const std::size_t cut : cuts) {
            if (cut >= payload.size()) continue;
            refuses(payload.substr(0, cut), fmt::format("payload cut to {} of {} bytes", cut, payload.size()));
            ++tried;
        }
        return fmt::format("{} cuts -> ModelFileError, model unchanged", tried);
    });

    run_check(report, "trailing bytes refused", [&] {
        need_model();
        refuses(payload_of(*model) + std::string("\x01trailing", 9), "payload with 9 extra bytes");
        return std::string("extra bytes -> ModelFileError, model unchanged");
    });

    run_check(report, "NaN in training data refused", [&] {
        require(!resolved_params.is_null(), "skipped: parameters did not resolve");
        auto fresh = make(options.seed);
        TrainingSet bad = train;
        bad.inputs(in - 1, 7) = std::numeric_limits<double>::quiet_NaN();
        expect_throw<NumericalError>([&] { fresh->fit(bad); }, "NaN input", "NumericalError");
        bad = train;
        bad.targets(0, 3) = std::numeric_limits<double>::infinity();
        expect_throw<NumericalError>([&] { fresh->fit(bad); }, "infinite target", "NumericalError");
        if (fresh->supports_slopes()) {
            bad = target.sample(data_rng, 12, true);
            bad.slopes(0, 5) = std::numeric_limits<double>::quiet_NaN();
            expect_throw<NumericalError>([&] { fresh->fit(bad); }, "NaN slope", "NumericalError");
        }
        return std::string("NaN/inf in inputs, targets") + (fresh->supports_slopes() ? ", slopes" : "") +
               " -> NumericalError";
    });

    run_check(report, "wrong-sized data refused", [&] {
        require(!resolved_params.is_null(), "skipped: parameters did not resolve");
        auto fresh = make(options.seed);
        TrainingSet bad = train;
        bad.inputs.conservativeResize(in + 1, Eigen::NoChange);
        bad.inputs.row(in).setZero();
        expect_throw<DimensionError>([&] { fresh->fit(bad); }, "inputs with one row too many", "DimensionError");
        return fmt::format("{}-row inputs for a {}-input model -> DimensionError", in + 1, in);
    });

    run_check(report, "thread safety", [&] {
        need_model();
        const Approximator& m = *model;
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
        const char* const method_names[kMethods] = {"predict_one", "vjp", "predict_and_vjp", "jacobian",
                                                    "predict_batch"};
        auto call = [&](int k, Index p, Outputs& r) {
            switch (k) {
                case 0: m.predict_one(probes.col(p), r.y); break;
                case 1: m.vjp(probes.col(p), cotangents.col(p), r.g); break;
                case 2: m.predict_and_vjp(probes.col(p), cotangents.col(p), r.y2, r.g2); break;
                case 3: m.jacobian(probes.col(p), r.J); break;
                default: m.predict_batch(batch, r.Y); break;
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
                            race.fail(fmt::format("{} at probe {} on thread {} differs from the single-threaded "
                                                  "result",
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
    });

    return report;
}

}  // namespace ebnn

#include "ebnn/experiment/saved_q.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/model_file.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kManifest = "manifest.json";

std::string model_file_name(int action) { return fmt::format("action{}.model", action); }

// Q of an action that was never fitted: 0 everywhere, as QFunction has it.
class ZeroModel final : public DifferentiableModel {
public:
    explicit ZeroModel(Index input_dim) : input_dim_(input_dim) {}
    Index input_dim() const override { return input_dim_; }
    Index output_dim() const override { return 1; }
    void predict_batch(ConstMatrixRef, MatrixRef Y) const override { Y.setZero(); }
    void vjp(ConstVectorRef, ConstVectorRef, VectorRef out) const override { out.setZero(); }

private:
    Index input_dim_;
};

// A bound as JSON: null for none (JSON has no infinity).
json bound_json(double b) { return std::isfinite(b) ? json(b) : json(); }
double bound_of(const json& b, double none) { return b.is_null() ? none : b.get<double>(); }

}  // namespace

fs::path saved_q_dir(const fs::path& run_dir, const std::string& unit_id) {
    return run_dir / "runs" / (unit_id + ".q");
}

bool has_saved_q(const fs::path& dir) { return fs::is_regular_file(dir / kManifest); }

void save_q(const fs::path& dir, const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
            const rl::QFunction& q) {
    std::error_code error;
    fs::remove_all(dir, error);  // a stale one (a unit run again)
    fs::create_directories(dir, error);
    if (error) throw Error(dir.string() + ": cannot make the folder of the saved Q: " + error.message());
    json actions = json::array();
    for (int a = 0; a < q.action_count(); ++a) {
        const auto model = q.approximator(a);
        if (!model) throw Error("save_q: the Q function of unit " + variant.file_stem + " is not trainable");
        if (!q.fitted(a)) {
            actions.push_back(nullptr);
            continue;
        }
        save_model_file(dir / model_file_name(a), variant.q_function.plugin,
                        q_function_spec(variant.q_function, plan.observation_dim, a, seed), *model);
        actions.push_back(model_file_name(a));
    }
    const json manifest = {{"format", kSavedQFormat},
                           {"experiment", plan.name},
                           {"variant", variant.name},
                           {"seed", seed},
                           {"plugin", variant.q_function.plugin},
                           {"q_scale", q.value_scale()},
                           {"q_bounds", {bound_json(q.lower_bound()), bound_json(q.upper_bound())}},
                           {"observation_dim", plan.observation_dim},
                           {"action_count", q.action_count()},
                           {"actions", actions}};
    write_file_atomically(dir / kManifest, manifest.dump(2) + "\n");
}

SavedQ load_saved_q(const fs::path& dir, PluginRegistry& registry, long long observation_dim, int action_count) {
    const fs::path file = dir / kManifest;
    if (!fs::is_regular_file(file))
        throw ModelFileError(dir.string() + ": no saved Q here (no " + kManifest + "; `ebnn run --save-q` saves one "
                                            "per unit)");
    const json m = load_json_file(file);
    std::string variant, plugin;
    std::uint64_t seed = 0;
    double scale = 0, lo = 0, hi = 0;
    json actions;
    try {
        if (m.at("format").get<int>() != kSavedQFormat)
            throw ModelFileError(fmt::format("{}: /format: {} is not format {}, the one this ebnn reads", file.string(),
                                             m.at("format").dump(), kSavedQFormat));
        variant = m.at("variant").get<std::string>();
        seed = m.at("seed").get<std::uint64_t>();
        plugin = m.at("plugin").get<std::string>();
        scale = m.at("q_scale").get<double>();
        lo = bound_of(m.at("q_bounds").at(0), -std::numeric_limits<double>::infinity());
        hi = bound_of(m.at("q_bounds").at(1), std::numeric_limits<double>::infinity());
        if (m.at("observation_dim").get<long long>() != observation_dim || m.at("action_count").get<int>() != action_count)
            throw ModelFileError(fmt::format("{}: a Q over {} observations with {} actions; the run's environment has "
                                             "{} and {}",
                                             file.string(), m.at("observation_dim").dump(), m.at("action_count").dump(),
                                             observation_dim, action_count));
        actions = m.at("actions");
        if (!actions.is_array() || actions.size() != static_cast<std::size_t>(action_count))
            throw ModelFileError(fmt::format("{}: /actions: expected one entry per action ({})", file.string(),
                                             action_count));
    } catch (const json::exception& e) {
        throw ModelFileError(file.string() + ": not the manifest of a saved Q: " + e.what());
    }
    if (!(scale > 0) || !(lo < hi)) throw ModelFileError(file.string() + ": /q_scale or /q_bounds out of range");
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    for (int a = 0; a < action_count; ++a) {
        const json& entry = actions[static_cast<std::size_t>(a)];
        if (entry.is_null()) {
            models.push_back(std::make_shared<ZeroModel>(observation_dim));
            continue;
        }
        if (!entry.is_string() || entry.get<std::string>() != model_file_name(a))
            throw ModelFileError(fmt::format("{}: /actions/{}: expected \"{}\" or null", file.string(), a,
                                             model_file_name(a)));
        ModelFileExpectation expected;
        expected.input_dim = observation_dim;
        expected.output_dim = 1;
        auto loaded = load_model_file(dir / model_file_name(a), registry, expected);
        if (loaded.plugin_name != plugin)
            throw ModelFileError(fmt::format("{}: a model of plugin '{}', the manifest says '{}'",
                                             (dir / model_file_name(a)).string(), loaded.plugin_name, plugin));
        models.push_back(std::move(loaded.model));
    }
    rl::QFunction q = rl::QFunction::fixed(std::move(models), scale);
    q.set_bounds(lo, hi);
    return {variant, seed, plugin, std::move(q)};
}

}  // namespace ebnn::experiment

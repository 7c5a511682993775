#pragma once
// Experiment configs of `ebnn run`: parsed, validated against
// schemas/experiment.schema.json (unknown keys are errors), defaults filled,
// variants merged into the base, and every plugin block checked against its
// plugin (existence, kind, parameters) before anything is trained. Parsing
// also builds, once, every plugin object a run builds (environment, Q
// approximators, domain-theory models, test worlds) and reads every setting
// a run reads, so that `ebnn run --check` refuses exactly what a run would
// refuse, and a run never fails half-way for a reason its config holds.
//
// Errors name the file, the JSON path and the reason, e.g.
//   exp.json: /q_function/plugin: plugin 'simworld' is an environment, but an approximator is needed here
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/error.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/rl/learner.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

/// One configuration that is run for every seed.
struct Variant {
    std::string name;
    /// Fully resolved: every default filled in, plugin params resolved
    /// against their plugins' schemas; no "variants" key.
    nlohmann::json config;
    /// JSON path of the block each top-level key came from ("/learner" or
    /// "/variants/1/learner"), for error messages after parsing.
    std::map<std::string, std::string> origin;
    /// The variant's own entry of "variants" (an empty object for the base).
    nlohmann::json overrides = nlohmann::json::object();
    /// JSON path of setting `key` of block `block`: the variant's entry if it
    /// sets that key, else the base block ("/variants/1/learner/q_bounds" or
    /// "/learner/q_bounds").
    std::string origin_of(const std::string& block, const std::string& key) const;
    /// Whether this variant uses a domain theory (its arbitration is not "induction").
    bool uses_domain_theory() const;
};

struct ExperimentConfig {
    std::filesystem::path file;  ///< the config file ("" when parsed from memory)
    std::string label;           ///< how errors name the file
    std::string name;
    nlohmann::json resolved;  ///< base config with defaults and the resolved variants
    std::vector<Variant> variants;
    std::vector<std::uint64_t> seeds;
    int threads = 1;
    /// Observation size and action count of the environment (probed once).
    long long observation_dim = 0;
    int action_count = 0;
};

/// How a variant's runs learn and are evaluated: read from its resolved
/// config with checked conversions and the checks no schema states.
struct RunSettings {
    rl::LearnerSettings learner;
    int episodes = 0;
    int test_starts = 0;
};

/// Throws ConfigError naming `label` and the JSON path of the block (e.g.
/// "exp.json: /variants/1/learner/q_bounds: ...").
RunSettings run_settings(const Variant& variant, const std::string& label);

/// The spec of action `action`'s Q approximator in the run with seed `run_seed`.
ApproximatorSpec q_function_spec(const Variant& variant, Index observation_dim, int action,
                                 std::uint64_t run_seed);

/// A count (or seed) of a config as T, or a ConfigError "<context>: ..." if it
/// is not a whole number from 0 to T's maximum. The schemas bound every
/// count already; this keeps a value that slips past them (a hand-built
/// config, a schema edited apart from the code) from wrapping silently.
template <class T>
T checked_count(const nlohmann::json& value, const std::string& context) {
    static_assert(std::is_integral_v<T>);
    const auto max = static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    // Parsed non-negative integers are unsigned; integers built in code may be signed.
    const bool whole = value.is_number_unsigned() || (value.is_number_integer() && value.get<std::int64_t>() >= 0);
    if (!whole || value.get<std::uint64_t>() > max)
        throw ConfigError(context + ": " + value.dump() + " is not a whole number from 0 to " + std::to_string(max));
    return static_cast<T>(value.get<std::uint64_t>());
}

/// The largest seed a config or the command line may give: what a JSON
/// Schema validator can compare (a signed 64-bit integer).
inline constexpr std::uint64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

/// `text` as a seed written on the command line: decimal digits only, at
/// most kMaxSeed. Returns "" if it is one, else why not (a CLI11 validator).
std::string seed_text_error(const std::string& text);

/// The experiment schema (schema_dir()/experiment.schema.json).
const nlohmann::json& experiment_schema();

/// Load and check a config file. Throws ConfigError, PluginError or
/// DimensionError naming the file and the JSON path.
ExperimentConfig load_experiment(const std::filesystem::path& file, PluginRegistry& registry);

/// The same for a parsed document; `label` names it in errors, relative
/// domain-theory paths are taken relative to `base_dir`.
ExperimentConfig parse_experiment(const nlohmann::json& document, const std::string& label,
                                  const std::filesystem::path& base_dir, PluginRegistry& registry);

/// "EBNN (LOB*)" -> "ebnn-lob": safe as a file name.
std::string slug(const std::string& name);

}  // namespace ebnn::experiment

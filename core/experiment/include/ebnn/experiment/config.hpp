#pragma once
// Experiment configs of `ebnn run`, read into a typed plan (plan.hpp) in
// stages, each in its own file:
//   1. merge: validate against schemas/experiment.schema.json (unknown keys
//      are errors), fill defaults, merge each variant into the base;
//   2. check plugins: the environment and Q plugins exist, have the right
//      kind and parameters, and the settings no schema states hold;
//   3. check conditions: every test world resolves and fits the training world;
//   4. resolve domain theory: a saved one fits, or its training plugin checks;
//   5. build every plugin object a run builds once (environment, Q
//      approximators, domain-theory models, test worlds),
// so that `ebnn run --check` refuses exactly what a run would refuse, and a
// run never fails half-way for a reason its config holds.
//
// Errors name the file, the JSON path and the reason, e.g.
//   exp.json: /q_function/plugin: plugin 'simworld' is an environment, but an approximator is needed here
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/overrides.hpp"
#include "ebnn/experiment/plan.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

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

/// A shipped schema, schema_dir()/file_name, loaded and checked to be a
/// valid JSON Schema (throws ConfigError naming the file otherwise).
nlohmann::json load_shipped_schema(const std::string& file_name);

/// The experiment schema (schema_dir()/experiment.schema.json).
const nlohmann::json& experiment_schema();

/// Load a config file and make its plan. Throws ConfigError, PluginError,
/// DimensionError or ModelFileError naming the file and the JSON path.
ExperimentPlan load_experiment(const std::filesystem::path& file, PluginRegistry& registry);

/// The same with command-line changes applied to the file's document
/// (overrides.hpp); errors name the file with the changes, e.g.
/// "exp.json (with --set learner.episodes=0): /learner/episodes: ...".
ExperimentPlan load_experiment(const std::filesystem::path& file, PluginRegistry& registry,
                               const ConfigOverrides& overrides);

/// The same for a parsed document; `label` names it in errors, relative
/// domain-theory paths are taken relative to `base_dir`.
ExperimentPlan parse_experiment(const nlohmann::json& document, const std::string& label,
                                const std::filesystem::path& base_dir, PluginRegistry& registry);

/// "EBNN (LOB*)" -> "ebnn-lob": safe as a file name.
std::string slug(const std::string& name);

}  // namespace ebnn::experiment

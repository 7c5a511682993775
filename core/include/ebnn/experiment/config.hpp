#pragma once
// Experiment configs of `ebnn run`: parsed, validated against
// schemas/experiment.schema.json (unknown keys are errors), defaults filled,
// variants merged into the base, and every plugin block checked against its
// plugin (existence, kind, parameters) before anything is trained.
//
// Errors name the file, the JSON path and the reason, e.g.
//   exp.json: /q_function/plugin: plugin 'simworld' is an environment, but an approximator is needed here
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

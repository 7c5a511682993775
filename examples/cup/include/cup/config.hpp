#pragma once
// The tutorial's configuration (examples/cup/cup.json), validated against
// examples/cup/cup.schema.json with its defaults filled in. Network parameter
// blocks are passed to the approximator plugin, which validates them
// against its own schema.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/arbitration.hpp"

namespace ebnn::cup {

struct NetSpec {
    std::string approximator;  ///< plugin name, e.g. "mlp"
    nlohmann::json params;     ///< that plugin's parameter block
};

struct DomainTheorySpec {
    NetSpec network;                         ///< used for f1, f2 and f3
    std::optional<double> positive_fraction; ///< class balance of each net's data; none: uniform objects
};

/// One EBNN variant compared against backprop: which domain theory
/// explains the examples, and how their slopes are weighted.
struct Scenario {
    std::string name;
    std::string theory;          ///< "strong", "weak" or "rules"
    ArbitrationSettings arbitration;  ///< from the scenario's "arbitration" block
    nlohmann::json arbitration_block;  ///< that block as written, for the report
    /// theory "rules": the rule file whose concepts the networks learn
    /// (strong_examples each; domain_theory.hpp, rule_concepts).
    std::filesystem::path rules;
};

struct CupConfig {
    nlohmann::json resolved;  ///< the whole config with defaults, as written to the output
    std::uint64_t seed = 1;
    std::filesystem::path output_dir;
    std::vector<std::filesystem::path> plugin_path;

    std::filesystem::path rules;
    std::vector<std::filesystem::path> faulty_rules;
    std::size_t check_objects = 1000;

    double positive_fraction = 0.5;
    std::size_t test_examples = 1000;

    DomainTheorySpec domain_theory;
    std::size_t strong_examples = 0;
    std::size_t weak_examples = 0;
    NetSpec target_net;

    std::vector<std::size_t> n_values;
    int repeats = 1;
    /// Repeat numbers run: first_repeat ... first_repeat + repeats - 1; repeat k's
    /// seed depends on k alone, so a later range never reuses an earlier one's data.
    int first_repeat = 1;
    std::vector<Scenario> scenarios;
    int chain_example = 1;  ///< the Fig. 1(a) example whose chain slopes are printed
};

/// Validate `config` (unknown keys are errors), fill defaults and resolve
/// relative paths: rule files against `base_dir`, output_dir against the
/// current directory. Throws ConfigError naming `context` and the JSON path.
CupConfig parse_config(const nlohmann::json& config, const std::filesystem::path& base_dir,
                       const std::string& context);

/// A scenario's "arbitration" block, {"policy": "lob*", "delta_max": d},
/// {"policy": "static", "alpha": a} or {"policy": "induction"}, as typed
/// settings with their range checks (make_arbitration). Throws ConfigError
/// naming `where` and the key.
ArbitrationSettings read_arbitration(const nlohmann::json& block, const std::string& where);

/// parse_config of a file (paths relative to the file's folder).
CupConfig load_config(const std::filesystem::path& file);

/// examples/cup/cup.schema.json as JSON (embedded in the library at build time).
const nlohmann::json& config_schema();

}  // namespace ebnn::cup

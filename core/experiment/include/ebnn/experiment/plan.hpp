#pragma once
// The typed plan of an experiment: what parse_experiment (config.hpp) makes
// of a config file before any work starts, and everything the runner reads.
// Every value in it has been validated (schema, plugin schemas, plugin
// factories, the checks no schema states), so a run cannot fail half-way
// for a reason its config holds. Plugin parameters stay JSON, because they
// are handed to the plugins as they are, but they are resolved (defaults
// filled in) and checked against their plugin's schema and factory.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/arbitration.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/experiment/summary_settings.hpp"
#include "ebnn/rl/learner.hpp"

namespace ebnn::experiment {

/// A plugin with its parameters, resolved against the plugin's schema.
struct PluginChoice {
    std::string plugin;
    nlohmann::json params = nlohmann::json::object();
    /// How errors name the params block, e.g. "exp.json: /variants/1/q_function/params".
    std::string params_at;
};

/// A test world (evaluation.conditions): the training environment's plugin
/// with other parameters, and the same observation and action sizes.
struct TestCondition {
    std::string name;
    PluginChoice world;
};

struct EvaluationPlan {
    int test_starts = 20;
    std::vector<TestCondition> conditions;  ///< in config order
};

/// Where a variant's action models come from.
struct DomainTheoryPlan {
    enum class Source {
        none,     ///< induction: no domain theory
        trained,  ///< trained per run (or reused from the cache) with `training`
        saved,    ///< loaded from `saved_dir`
    } source = Source::none;
    /// trained: every setting except the seed, which for_run() derives.
    DomainTheorySettings training;
    std::filesystem::path saved_dir;  ///< saved: absolute and normal
    std::string path_at;              ///< "exp.json: /domain_theory/path", for errors
    std::string params_at;            ///< "exp.json: /domain_theory/params", for errors
    /// domain_theory.transfer: action models of another world of the same
    /// plugin are used (a saved one's manifest may name other parameters).
    bool transfer = false;
    /// domain_theory.trained_in, resolved: the world the action models are
    /// trained in (trained) or must have been trained in (saved); null: the
    /// experiment's environment (or, saved with transfer, any world).
    nlohmann::json trained_in;

    /// The training settings of the run with seed `run_seed` (its "domain_theory" stream).
    DomainTheorySettings for_run(std::uint64_t run_seed) const;
};

/// One configuration that is run for every seed.
struct VariantPlan {
    std::string name;
    /// Results go to runs/<file_stem>-seed<seed>.csv (slug(name), unique).
    std::string file_stem;
    /// JSON path of the block each top-level key came from ("/learner" or
    /// "/variants/1/learner").
    std::map<std::string, std::string> origin;

    PluginChoice q_function;  ///< one approximator per action
    double q_scale = 100.0;   ///< QFunction's value scale
    rl::LearnerSettings learner;
    int episodes = 0;
    ArbitrationSettings arbitration;
    std::string arbitration_at;  ///< "exp.json: /arbitration", for errors
    DomainTheoryPlan domain_theory;
    EvaluationPlan evaluation;

    /// Whether this variant uses a domain theory (its arbitration is not "induction").
    bool uses_domain_theory() const { return domain_theory.source != DomainTheoryPlan::Source::none; }
};

/// "diagnostics" (experiment/slope_diagnostics.hpp): off by default.
struct DiagnosticsPlan {
    bool slopes = false;  ///< record every example's extracted and true slopes
    int every = 1;        ///< ... at every `every`-th replay
};

struct ExperimentPlan {
    std::filesystem::path file;  ///< the config file ("" when parsed from memory)
    std::string label;           ///< how errors name the file
    std::string name;
    PluginChoice environment;  ///< shared by every variant
    /// Observation size and action count of the environment (probed once).
    long long observation_dim = 0;
    int action_count = 0;
    std::vector<std::uint64_t> seeds;
    int threads = 1;
    /// domain_theory.cache_dir of the base block; empty: next to the run folder.
    std::filesystem::path cache_dir;
    std::vector<VariantPlan> variants;
    /// How the summary judges runs and compares variants (the base's "summary" block).
    SummarySettings summary;
    DiagnosticsPlan diagnostics;
    /// The config as written to config.resolved.json: every default filled
    /// in and the resolved variants. A record only: nothing reads settings from it.
    nlohmann::json resolved;

    /// Whether some variant trains its domain theory (and so needs the cache).
    bool trains_domain_theories() const;
    /// What a domain theory must fit to be used in this experiment.
    DomainTheoryExpectation domain_theory_fit() const;
    /// What `dt`'s saved domain theory must fit: the world it names in
    /// trained_in, any world of the plugin with transfer, else this one's.
    DomainTheoryExpectation domain_theory_fit(const DomainTheoryPlan& dt) const;
};

/// The spec of action `action`'s Q approximator in the run with seed `run_seed`.
ApproximatorSpec q_function_spec(const PluginChoice& q_function, Index observation_dim, int action,
                                 std::uint64_t run_seed);

}  // namespace ebnn::experiment

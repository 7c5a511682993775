#pragma once
// Runs an experiment: every (variant, seed) pair, in parallel threads if
// asked, each with its own environment, Q approximators and exploration
// stream; results do not depend on the thread count. Writes the run folder:
//   config.resolved.json  versions.json  seeds.json  episodes.csv
//   runs/<variant>-seed<seed>.csv  summary.json
// and, when evaluation.conditions is set, conditions.csv: the final greedy
// policy of each run tested in changed worlds (generalization tests).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/config.hpp"

namespace ebnn::experiment {

struct EpisodeRecord {
    int episode = 0;  ///< 1-based
    int steps = 0;
    double total_reward = 0.0;
    double test_success = 0.0;
    double test_mean_steps = 0.0;
    double mean_alpha = 0.0;
    double seconds = 0.0;  ///< wall time of the episode (explore + replay + evaluation)
};

/// The final greedy policy of a run tested under one condition (a world).
struct ConditionRecord {
    std::string name;  ///< "training": the training world
    double test_success = 0.0;
    double test_mean_steps = 0.0;
};

struct RunResult {
    std::string variant;
    std::uint64_t seed = 0;
    std::vector<EpisodeRecord> episodes;
    /// Empty when the variant has no evaluation.conditions; else "training"
    /// first, then the conditions in config order.
    std::vector<ConditionRecord> conditions;
    double domain_theory_rms = -1.0;  ///< test RMS of the action models; < 0: none used
    std::string domain_theory_dir;
    double seconds = 0.0;
};

struct RunOptions {
    std::filesystem::path out_dir;     ///< the run folder; empty: write nothing
    int threads = 0;                   ///< 0: the config's
    std::vector<std::uint64_t> seeds;  ///< empty: the config's
    /// Called (serialised) after every episode; may be empty.
    std::function<void(const RunResult& run, const EpisodeRecord& last, int episodes)> progress;
};

/// The named seed streams of one run.
nlohmann::json seed_streams(std::uint64_t root);

/// One (variant, seed) run.
RunResult run_single(const ExperimentConfig& config, const Variant& variant, std::uint64_t seed,
                     PluginRegistry& registry, class DomainTheoryCache& cache,
                     const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode = {});

struct ExperimentResult {
    std::vector<RunResult> runs;  ///< variant-major, then seed, in config order
    nlohmann::json summary;
};

ExperimentResult run_experiment(const ExperimentConfig& config, PluginRegistry& registry,
                                const RunOptions& options);

/// Per-episode CSV of one run (header + rows); `with_seconds` false leaves
/// the wall-clock column out (for comparisons).
std::string episodes_csv(const RunResult& run, bool with_seconds = true);

/// conditions.csv: variant,seed,condition,test_success,test_mean_steps, one
/// row per (run, condition), runs in the given order.
std::string conditions_csv(const std::vector<RunResult>& runs);

/// The summary as a fixed-width table for the terminal.
std::string format_summary(const nlohmann::json& summary);

}  // namespace ebnn::experiment

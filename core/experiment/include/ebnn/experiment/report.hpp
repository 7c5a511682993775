#pragma once
// The shared files of a run folder (the layout and the files of each unit:
// run_folder.hpp; the summary itself: summary.hpp): the run record
// (config.resolved.json, versions.json, seeds.json, written first) and the
// results of all units (episodes.csv, timings.csv, conditions.csv,
// summary.json, summary.csv, diagnostics.csv: diagnostics.hpp). conditions.csv only when some variant has
// evaluation.conditions. Wall-clock times go to timings.csv alone, so that
// the other files compare byte for byte. These are output documents; the
// settings of a run come from its plan.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/results.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

struct ExperimentResult {
    std::vector<RunResult> runs;  ///< variant-major, then seed, in config order
    nlohmann::json summary;       ///< as written to summary.json
};

/// The named seed streams of one run.
nlohmann::json seed_streams(std::uint64_t root);

/// Every plugin a run of `plan` loads (the environment, the Q functions and
/// the trainers of domain theories), by name, sorted, once each, with versions.
nlohmann::json plugin_versions(const ExperimentPlan& plan, PluginRegistry& registry);

/// config.resolved.json (`config`: run_config() of run_folder.hpp),
/// versions.json and seeds.json of a run of `plan` with these seeds, into `out_dir`.
void write_run_record(const std::filesystem::path& out_dir, const nlohmann::json& config, const ExperimentPlan& plan,
                      const std::vector<std::uint64_t>& seeds, PluginRegistry& registry);

/// episodes.csv, timings.csv, conditions.csv (if any run has conditions),
/// summary.json, summary.csv and diagnostics.csv.
void write_results(const std::filesystem::path& out_dir, const ExperimentResult& result);

/// timings.csv: variant,seed,episode,seconds (the wall-clock time of each episode).
std::string timings_csv(const std::vector<RunResult>& runs);

/// Per-episode CSV of one run (header + rows); `with_seconds` false leaves
/// the wall-clock column out (for comparisons).
std::string episodes_csv(const RunResult& run, bool with_seconds = true);

/// conditions.csv: variant,seed,condition,test_success,test_mean_steps, one
/// row per (run, condition), runs in the given order.
std::string conditions_csv(const std::vector<RunResult>& runs);

}  // namespace ebnn::experiment

#pragma once
// The files of a run folder (the summary itself: summary.hpp):
//   config.resolved.json  versions.json  seeds.json    (the run record, written first)
//   runs/<variant>-seed<seed>.csv  episodes.csv  conditions.csv  summary.json
// conditions.csv only when some variant has evaluation.conditions. These
// are output documents; the settings of a run come from its plan.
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

/// config.resolved.json, versions.json and seeds.json of a run of `plan`
/// with these seeds and threads, into `out_dir`.
void write_run_record(const std::filesystem::path& out_dir, const ExperimentPlan& plan,
                      const std::vector<std::uint64_t>& seeds, int threads, PluginRegistry& registry);

/// runs/<variant>-seed<seed>.csv of one run.
void write_run_csv(const std::filesystem::path& out_dir, const VariantPlan& variant, const RunResult& run);

/// episodes.csv, conditions.csv (if any run has conditions) and summary.json.
void write_results(const std::filesystem::path& out_dir, const ExperimentResult& result);

/// Per-episode CSV of one run (header + rows); `with_seconds` false leaves
/// the wall-clock column out (for comparisons).
std::string episodes_csv(const RunResult& run, bool with_seconds = true);

/// conditions.csv: variant,seed,condition,test_success,test_mean_steps, one
/// row per (run, condition), runs in the given order.
std::string conditions_csv(const std::vector<RunResult>& runs);

}  // namespace ebnn::experiment

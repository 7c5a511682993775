#pragma once
// The summary of an experiment (summary.json, summary.csv) and its terminal
// tables: per variant, the measures of each run, their means over runs with
// intervals, and paired comparisons with a baseline variant
// (docs/statistics.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/results.hpp"
#include "ebnn/experiment/summary_settings.hpp"

namespace ebnn::experiment {

/// The summary of the runs of `plan` (summary.json).
nlohmann::json make_summary(const ExperimentPlan& plan, const std::vector<RunResult>& runs, double total_seconds,
                            int threads);

/// The summary as fixed-width tables for the terminal: the means, the
/// statistics over runs, the paired comparisons with the baseline, the test
/// conditions and the warnings.
std::string format_summary(const nlohmann::json& summary);

/// summary.csv: per variant and compared measure (final_test_success,
/// mean_test_success) the mean, its interval, the median, the runs that
/// never take off and the paired comparison with the baseline (empty for
/// the baseline itself).
std::string summary_csv(const nlohmann::json& summary);

}  // namespace ebnn::experiment

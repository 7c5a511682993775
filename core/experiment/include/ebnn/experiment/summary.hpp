#pragma once
// The summary of an experiment (summary.json) and its terminal tables:
// per variant, the measures of each run and their means over runs.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/results.hpp"

namespace ebnn::experiment {

/// The summary of the runs of `plan` (summary.json).
nlohmann::json make_summary(const ExperimentPlan& plan, const std::vector<RunResult>& runs, double total_seconds,
                            int threads);

/// The summary as a fixed-width table for the terminal.
std::string format_summary(const nlohmann::json& summary);

}  // namespace ebnn::experiment

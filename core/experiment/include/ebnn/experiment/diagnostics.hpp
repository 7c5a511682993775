#pragma once
// Exploration diagnostics of a run folder (docs/diagnostics.md): per episode,
// how the exploring episode ended (goal, crash, time-out) and the spread and
// ties of the Q values it acted on; per run, the episode of the first goal
// and the counts of goals, crashes and time-outs. Kept apart from the
// per-episode CSVs so that those stay as they were.
//
//   runs/<stem>-seed<seed>.diagnostics.csv  episode,end,q_spread,tied_fraction
//   diagnostics.csv                         variant,seed,episode,end,q_spread,tied_fraction
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/results.hpp"

namespace ebnn::experiment {

/// One unit's diagnostics file (header + one row per episode).
std::string unit_diagnostics_csv(const RunResult& run);

/// Reads a unit's diagnostics file into `episodes` (read from its episodes
/// file before, in order); Error naming the file and line if it is malformed
/// or its episodes do not match.
void read_unit_diagnostics(const std::filesystem::path& file, std::vector<EpisodeRecord>& episodes);

/// diagnostics.csv of a run folder: every run's episodes, runs in the given order.
std::string diagnostics_csv(const std::vector<RunResult>& runs);

/// The per-run entries of summary.json: first_goal_episode (null: the
/// exploring episodes never reached the goal), goals, crashes, timeouts,
/// mean_q_spread and mean_tied_fraction (means over the episodes).
nlohmann::json run_diagnostics(const RunResult& run);

}  // namespace ebnn::experiment

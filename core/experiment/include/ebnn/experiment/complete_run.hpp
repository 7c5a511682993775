#pragma once
// The results of a finished run folder, read back whole: what `ebnn claims`
// measures. A run still running, failed or killed is refused, so that no
// statistic is made from part of its seeds.
#include <filesystem>
#include <vector>

#include "ebnn/experiment/results.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

/// Every unit of run folder `dir` (run order), read with read_unit. Throws
/// Error naming the folder when it is not a run folder, its status.json
/// does not say "complete", or a unit's files are missing.
std::vector<RunResult> read_complete_run(const std::filesystem::path& dir, PluginRegistry& registry);

}  // namespace ebnn::experiment

#pragma once
// What a run produces: per-episode records, the final policy's results in
// each test world, and what it used.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ebnn/rl/exploration_diagnostics.hpp"

namespace ebnn::experiment {

class SlopeTable;  // slope_diagnostics.hpp

struct EpisodeRecord {
    int episode = 0;  ///< 1-based
    int steps = 0;
    double total_reward = 0.0;
    double test_success = 0.0;
    double test_mean_steps = 0.0;
    double mean_alpha = 0.0;
    double seconds = 0.0;  ///< wall time of the episode (explore + replay + evaluation)
    /// How the exploring episode ended and the Q it acted on (diagnostics.hpp).
    rl::ExplorationDiagnostics exploration;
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
    /// The slope diagnostics of the run (null when off or without slopes).
    std::shared_ptr<const SlopeTable> slopes;
};

}  // namespace ebnn::experiment

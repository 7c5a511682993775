#pragma once
// Runs an experiment plan: every (variant, seed) pair, in parallel threads
// if asked, each with its own environment, Q approximators and exploration
// stream; results do not depend on the thread count. Each run is built
// (objects from the plan), trained (explore, replay, evaluate per episode)
// and reported (the final policy in each test world). The run folder it
// writes is described in report.hpp, its summary in summary.hpp.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/report.hpp"
#include "ebnn/experiment/summary.hpp"
#include "ebnn/experiment/results.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

class DomainTheoryCache;
class UnitScheduler;

struct RunOptions {
    std::filesystem::path out_dir;     ///< the run folder; empty: write nothing
    int threads = 0;                   ///< 0: the plan's
    std::vector<std::uint64_t> seeds;  ///< empty: the plan's
    /// Where the units run; null: a ThreadScheduler with `threads` threads.
    UnitScheduler* scheduler = nullptr;
    /// Called (serialised) after every episode; may be empty.
    std::function<void(const RunResult& run, const EpisodeRecord& last, int episodes)> progress;
};

/// One (variant, seed) run.
RunResult run_single(const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
                     PluginRegistry& registry, DomainTheoryCache& cache,
                     const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode = {});

ExperimentResult run_experiment(const ExperimentPlan& plan, PluginRegistry& registry, const RunOptions& options);

}  // namespace ebnn::experiment

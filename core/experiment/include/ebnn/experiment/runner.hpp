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
#include <string>
#include <vector>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/report.hpp"
#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/experiment/summary.hpp"
#include "ebnn/experiment/results.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

class DomainTheoryCache;
class UnitScheduler;

/// Receives a line for a person (a domain theory trains, say); may be empty.
using MessageSink = std::function<void(const std::string&)>;

struct RunOptions {
    std::filesystem::path out_dir;     ///< the run folder (run_folder.hpp); empty: write nothing
    ExistingRun existing = ExistingRun::refuse;  ///< what to do if out_dir holds a run
    int threads = 0;                   ///< 0: the plan's
    std::vector<std::uint64_t> seeds;  ///< empty: the plan's
    /// Where the units run; null: a ThreadScheduler with `threads` threads.
    UnitScheduler* scheduler = nullptr;
    /// Save each unit's final Q in the run folder (saved_q.hpp), for `ebnn
    /// evaluate` and `ebnn trajectory`. A resumed unit counts as done only
    /// if its Q is saved too (else it runs again, with the same results).
    bool save_q = false;
    /// For provenance.json: the command line that started the run.
    std::vector<std::string> command_line;
    // Progress, for a person; every callback may be empty and is called
    // serialised (never two at once), in the process that ran the unit.
    /// Once, before the first unit: all units, those kept from the run
    /// resumed, and the episodes of the units still to run.
    std::function<void(std::size_t units, std::size_t kept, long long episodes)> on_start;
    /// After every episode.
    std::function<void(const RunResult& run, const EpisodeRecord& last, int episodes)> progress;
    /// After every unit this process ran, with the units done so far (kept ones included).
    std::function<void(const RunResult& run, std::size_t done, std::size_t units)> on_unit;
    /// While domain theories train.
    MessageSink on_message;
};

/// Receives a unit's final Q once, after its last episode and before its
/// test conditions are evaluated.
using TrainedQSink = std::function<void(const rl::QFunction& q)>;

/// One (variant, seed) run.
RunResult run_single(const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
                     PluginRegistry& registry, DomainTheoryCache& cache,
                     const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode = {},
                     const MessageSink& on_message = {}, const TrainedQSink& on_trained = {});

/// The reset seeds of a run's test starts (its "test_starts" stream): the
/// first `count` of one sequence, so fewer starts are a prefix of more.
std::vector<std::uint64_t> test_starts(int count, std::uint64_t seed);

/// Runs every unit not yet done in the run folder, then writes the results.
/// With a scheduler of several processes, every process calls it; only the
/// leader writes the shared files and returns the summary, the others
/// return the runs they ran and an empty summary.
ExperimentResult run_experiment(const ExperimentPlan& plan, PluginRegistry& registry, const RunOptions& options);

}  // namespace ebnn::experiment

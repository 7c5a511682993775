#pragma once
// `ebnn run` under an MPI launcher (`mpirun -np N ebnn run ...`,
// docs/cluster.md): the ranks share the units of the run, and an error
// ends every rank instead of leaving some waiting.
#include <functional>
#include <memory>

#include "ebnn/experiment/scheduler.hpp"

namespace ebnn::app {

/// The ranks of the MPI job that started this process, `threads` threads
/// each (MPI starts here), or null when no MPI launcher started it (the
/// runner's own threads). A build without MPI refuses a launch of more than
/// one process (Error), rather than run the experiment once per process.
std::unique_ptr<experiment::UnitScheduler> launched_scheduler(int threads);

/// ebnn::run_reporting_errors for a command that may run on MPI ranks.
/// While MPI runs: an error that every rank learnt (a unit that failed) is
/// reported once, by the rank where it happened, and every rank ends with
/// its exit code; an error that only this rank saw (the leader cannot write
/// the run folder while the others wait for it) is reported naming the
/// rank, and ends every rank with its exit code (MPI_Abort).
int run_on_every_rank(const std::string& program, const std::function<int()>& command);

}  // namespace ebnn::app

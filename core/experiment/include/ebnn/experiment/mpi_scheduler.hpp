#pragma once
// The units of an experiment on the ranks of an MPI job (`mpirun -np N ebnn
// run ...`, docs/cluster.md). Rank 0 hands out units one at a time as
// workers ask, so long and short units balance out; every rank, rank 0
// included, runs units on `threads` threads. Rank 0 is the leader. MPI is
// started on the first make_mpi_scheduler() and finished when the process
// exits (after main returns, so that every rank gets there).
//
// A unit that throws stops the handing out; each rank finishes the units it
// is running, then run() throws on every rank: on the rank that failed its
// own error, prefixed with "rank R of N: ", on the others
// FailedOnAnotherRank. So every rank ends with the same exit code.
#include <exception>
#include <memory>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/experiment/scheduler.hpp"

namespace ebnn::experiment {

/// True if this build has MPI (CMake option EBNN_WITH_MPI).
bool built_with_mpi();

/// How many processes an MPI launcher (mpirun, mpiexec, srun) started with
/// this one, read from the environment before MPI starts: 0 if none did;
/// `launcher_variable` gets the variable it was read from.
int launched_processes(std::string* launcher_variable = nullptr);

/// The ranks of this MPI job, `threads` threads each (< 1: 1). Throws Error
/// in a build without MPI, naming the launcher variable when one is set.
/// Only the thread that made it may call its run() and barrier() (the one
/// thread that calls MPI; the worker threads never do).
std::unique_ptr<UnitScheduler> make_mpi_scheduler(int threads);

/// "rank R of N: " while MPI runs in a job of N > 1 processes, else "".
std::string mpi_rank_prefix();

/// Throws `error` again with mpi_rank_prefix() before its message, as an
/// exception of a class that maps to the same exit code (exit_codes.hpp).
[[noreturn]] void rethrow_naming_rank(const std::exception_ptr& error);

/// True once a run() of this process threw on every rank (the failure of
/// a unit, as described above): each rank can end in order, none waits.
bool failure_reached_every_rank();

/// Ends every process of the MPI job with `exit_code` (MPI_Abort) if MPI is
/// running in this process; returns otherwise. For an error that only this
/// rank saw and that would leave the others waiting (at a barrier).
void abort_mpi_job(int exit_code);

/// Thrown by MpiScheduler::run on the ranks where no unit failed: the rank
/// that failed reports the error, these end quietly with its exit code.
struct FailedOnAnotherRank : Error {
    FailedOnAnotherRank(const std::string& message, int exit_code) : Error(message), exit_code(exit_code) {}
    ~FailedOnAnotherRank() override;
    int exit_code;
};

}  // namespace ebnn::experiment

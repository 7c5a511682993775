#pragma once
// Where the units of an experiment run. A unit is one (variant, seed) run;
// the runner gives a scheduler the units still to do, and the scheduler calls
// run_unit(i) exactly once for each, on some thread of some process. Units
// write their own result files, so results do not depend on where they ran.
// Threads of one process: ThreadScheduler (thread_scheduler.hpp); MPI
// ranks: make_mpi_scheduler (mpi_scheduler.hpp).
#include <cstddef>
#include <functional>
#include <vector>

namespace ebnn::experiment {

class UnitScheduler {
public:
    virtual ~UnitScheduler() = default;

    /// Calls run_unit(i) once for every i in `units`, across all workers, and
    /// returns on every process when all are done. The first exception stops
    /// the handing out of further units and is rethrown (on every process).
    /// Units are handed out in the order given, each to the next idle
    /// worker: put the longest first, so that no worker is left with a long
    /// unit while the others are done. With several processes, the
    /// leader's `units` are the ones handed out (the others' are ignored),
    /// and every process must mean the same unit by the same index.
    virtual void run(const std::vector<std::size_t>& units, const std::function<void(std::size_t)>& run_unit) = 0;

    /// True in exactly one process: the one that writes the run folder's
    /// shared files (resolved config, status, summary).
    virtual bool leader() const = 0;

    /// Returns when every process got here (nothing to wait for in one process).
    virtual void barrier() = 0;

    /// Processes taking part (1 without MPI).
    virtual int processes() const = 0;
};

}  // namespace ebnn::experiment

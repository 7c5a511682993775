// What every build knows of MPI: whether it has it, and whether an MPI
// launcher started this process. A build without MPI refuses a launched
// run instead of running it N times over, once per process.
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "ebnn/experiment/mpi_scheduler.hpp"

namespace ebnn::experiment {

FailedOnAnotherRank::~FailedOnAnotherRank() = default;

bool built_with_mpi() { return EBNN_WITH_MPI != 0; }

namespace {

int positive(const char* text) {
    if (!text || !*text) return 0;
    char* end = nullptr;
    const long n = std::strtol(text, &end, 10);
    return *end == '\0' && n > 0 && n < (1L << 30) ? static_cast<int>(n) : 0;
}

}  // namespace

int launched_processes(std::string* launcher_variable) {
    // Open MPI's mpirun; MPICH's and Intel MPI's mpiexec and srun --mpi=pmi2 (PMI).
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
        if (const int n = positive(std::getenv(name))) {
            if (launcher_variable) *launcher_variable = name;
            return n;
        }
    }
    // srun --mpi=pmix names the rank only; Slurm tells the task count.
    if (std::getenv("PMIX_RANK")) {
        if (launcher_variable) *launcher_variable = "PMIX_RANK";
        const int n = positive(std::getenv("SLURM_NTASKS"));
        return n > 0 ? n : 1;
    }
    return 0;
}

#if !EBNN_WITH_MPI
std::unique_ptr<UnitScheduler> make_mpi_scheduler(int) {
    std::string variable;
    const int n = launched_processes(&variable);
    throw Error(fmt::format(
        "this ebnn was built without MPI (CMake option EBNN_WITH_MPI=OFF){}: each process would run the whole "
        "experiment; run it without mpirun, or rebuild with an MPI library (Debian: libopenmpi-dev)",
        n > 0 ? fmt::format(", but an MPI launcher started {} processes ({}={})", n, variable, n) : ""));
}

std::string mpi_rank_prefix() { return ""; }
void rethrow_naming_rank(const std::exception_ptr& error) { std::rethrow_exception(error); }
bool failure_reached_every_rank() { return false; }
void abort_mpi_job(int) {}
#endif

}  // namespace ebnn::experiment

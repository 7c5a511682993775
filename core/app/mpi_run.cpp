#include "mpi_run.hpp"

#include <exception>

#include "ebnn/exit_codes.hpp"
#include "ebnn/experiment/mpi_scheduler.hpp"

namespace ebnn::app {

std::unique_ptr<experiment::UnitScheduler> launched_scheduler(int threads) {
    const int processes = experiment::launched_processes();
    if (processes == 0) return nullptr;
    if (!experiment::built_with_mpi() && processes == 1) return nullptr;  // nothing to share
    return experiment::make_mpi_scheduler(threads);
}

int run_on_every_rank(const std::string& program, const std::function<int()>& command) {
    std::exception_ptr unshared;  // an error that only this rank saw
    const int code = run_reporting_errors(program, [&]() -> int {
        try {
            return command();
        } catch (const experiment::FailedOnAnotherRank& e) {
            return e.exit_code;  // the rank where it happened reports it
        } catch (...) {
            if (experiment::mpi_rank_prefix().empty() || experiment::failure_reached_every_rank()) throw;
            unshared = std::current_exception();
            return kExitSuccess;
        }
    });
    if (!unshared) return code;
    const int unshared_code = run_reporting_errors(program, [&]() -> int { experiment::rethrow_naming_rank(unshared); });
    experiment::abort_mpi_job(unshared_code);
    return unshared_code;
}

}  // namespace ebnn::app

// MpiScheduler under `mpiexec -n 2`: every unit runs once, on every rank at
// the same time; a failing unit ends the run on every rank, naming the rank.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <utility>

#include "ebnn/error.hpp"
#include "ebnn/exit_codes.hpp"
#include "mpi_test_support.hpp"

using namespace ebnn;

TEST_CASE("every unit runs once, and every rank, rank 0 included, runs units at the same time") {
    auto scheduler = test::mpi_scheduler();
    CHECK(scheduler->processes() == test::world_size());
    CHECK(test::sum_over_ranks(scheduler->leader() ? 1 : 0) == 1);
    CHECK(scheduler->leader() == (test::world_rank() == 0));

    test::SharedScratch scratch("every-unit-once");
    const int rank = test::world_rank();
    std::vector<std::size_t> units;
    for (std::size_t i = 0; i < 40; ++i) units.push_back(i * 3);  // indices, not positions
    std::vector<int> ran(units.size() * 3, 0);
    bool first = true, saw_the_other_rank = false;
    scheduler->run(units, [&](std::size_t unit) {
        ++ran[unit];
        // Each rank's first unit waits until the other rank has started one:
        // both run units at once, so 2 ranks on 2 cores can take half the time.
        test::touch(scratch / ("started-by-" + std::to_string(rank)));
        if (std::exchange(first, false) && test::world_size() > 1)
            saw_the_other_rank = test::wait_for_file(scratch / ("started-by-" + std::to_string(1 - rank)));
        std::this_thread::sleep_for(std::chrono::milliseconds(unit % 7));  // units of different lengths
    });
    CHECK(saw_the_other_rank == (test::world_size() > 1));
    const auto total = test::sum_over_ranks(ran);
    for (std::size_t i = 0; i < total.size(); ++i) {
        INFO("unit " << i);
        CHECK(total[i] == (i % 3 == 0 ? 1 : 0));
    }
    scheduler->barrier();
}

TEST_CASE("the units handed out are rank 0's list, several workers per rank share them") {
    auto scheduler = test::mpi_scheduler(3);
    const std::vector<std::size_t> units = test::world_rank() == 0 ? std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}
                                                                   : std::vector<std::size_t>{};
    std::vector<std::atomic<int>> ran(7);
    scheduler->run(units, [&](std::size_t unit) {
        ++ran[unit];
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    });
    std::vector<int> counts;
    for (auto& r : ran) counts.push_back(r);
    for (int count : test::sum_over_ranks(counts)) CHECK(count == 1);
    // Nothing to do: every rank returns.
    scheduler->run({}, [](std::size_t) { throw std::logic_error("no unit to run"); });
}

TEST_CASE("a unit that fails ends the run on every rank: its rank reports the error, the others its exit code") {
    auto scheduler = test::mpi_scheduler();
    const auto fails = [&](std::size_t failing_unit, auto make_error, int exit_code) {
        std::vector<std::size_t> units;
        for (std::size_t i = 0; i < 30; ++i) units.push_back(i);
        int failed_here = 0;
        std::string message;
        try {
            scheduler->run(units, [&](std::size_t unit) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
                if (unit == failing_unit) {
                    failed_here = 1;
                    make_error();
                }
            });
            FAIL_CHECK("run() returned on rank " << test::world_rank());
        } catch (const experiment::FailedOnAnotherRank& e) {
            CHECK(failed_here == 0);
            CHECK(e.exit_code == exit_code);
            message = e.what();
        } catch (const std::exception& e) {
            CHECK(failed_here == 1);
            // The class that gives the same exit code, the rank named first.
            CHECK(run_reporting_errors("test", [&]() -> int { throw; }) == exit_code);
            message = e.what();
        }
        CHECK(test::sum_over_ranks(failed_here) == 1);
        int failing_rank = failed_here ? test::world_rank() : 0;
        MPI_Allreduce(MPI_IN_PLACE, &failing_rank, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
        if (test::world_size() > 1)
            CHECK_THAT(message, Catch::StartsWith("rank " + std::to_string(failing_rank) + " of " +
                                                  std::to_string(test::world_size()) + ": "));
        CHECK_THAT(message, Catch::Contains("unit 17 is broken"));
        CHECK(experiment::failure_reached_every_rank());
    };
    SECTION("an ebnn::Error: a user error") {
        fails(17, [] { throw ConfigError("unit 17 is broken"); }, kExitUserError);
    }
    SECTION("anything else: an internal error") {
        fails(17, [] { throw std::logic_error("unit 17 is broken"); }, kExitInternalError);
    }
    // The scheduler runs again after a failure.
    std::vector<int> ran(4, 0);
    scheduler->run({0, 1, 2, 3}, [&](std::size_t unit) { ++ran[unit]; });
    for (int count : test::sum_over_ranks(ran)) CHECK(count == 1);
}

TEST_CASE("an MPI launcher is recognised by the variables it sets") {
    const auto scheduler = test::mpi_scheduler();
    std::string variable;
    CHECK(experiment::launched_processes(&variable) == scheduler->processes());
    CHECK(variable == "OMPI_COMM_WORLD_SIZE");
    // Another launcher's variables, then none; Open MPI's put back after.
    const std::string ompi = std::getenv("OMPI_COMM_WORLD_SIZE");
    ::unsetenv("OMPI_COMM_WORLD_SIZE");
    ::setenv("PMI_SIZE", "3", 1);
    CHECK(experiment::launched_processes(&variable) == 3);
    CHECK(variable == "PMI_SIZE");
    ::unsetenv("PMI_SIZE");
    ::setenv("PMIX_RANK", "0", 1);
    ::setenv("SLURM_NTASKS", "5", 1);
    CHECK(experiment::launched_processes() == 5);
    ::unsetenv("PMIX_RANK");
    CHECK(experiment::launched_processes() == 0);  // a batch script, not a task of srun
    ::unsetenv("SLURM_NTASKS");
    ::setenv("OMPI_COMM_WORLD_SIZE", "not a number", 1);
    CHECK(experiment::launched_processes() == 0);
    ::setenv("OMPI_COMM_WORLD_SIZE", ompi.c_str(), 1);
    CHECK(experiment::built_with_mpi());
}

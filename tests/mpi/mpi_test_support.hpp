#pragma once
// What the tests of tests/mpi share. They run on every rank of
// `mpiexec -n 2`, the same test cases in the same order, so the
// collective calls below meet; CHECK, never REQUIRE, before a collective,
// so that a failed check on one rank cannot leave the other waiting.
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ebnn/experiment/mpi_scheduler.hpp"

namespace ebnn::test {

/// The scheduler over every rank (MPI starts with the first one).
inline std::unique_ptr<experiment::UnitScheduler> mpi_scheduler(int threads = 1) {
    return experiment::make_mpi_scheduler(threads);
}

inline int world_rank() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

inline int world_size() {
    int n = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

/// Element-wise sums over the ranks.
inline std::vector<int> sum_over_ranks(std::vector<int> values) {
    std::vector<int> sums(values.size());
    MPI_Allreduce(values.data(), sums.data(), static_cast<int>(values.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    return sums;
}

inline int sum_over_ranks(int value) { return sum_over_ranks(std::vector<int>{value}).front(); }

/// Until `file` exists, for at most a minute (a test that fails, not hangs).
inline bool wait_for_file(const std::filesystem::path& file) {
    for (int i = 0; i < 6000 && !std::filesystem::exists(file); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return std::filesystem::exists(file);
}

inline void touch(const std::filesystem::path& file) { std::ofstream(file) << "\n"; }

/// A folder all ranks share, new for each call (rank 0 makes it), removed
/// by rank 0 at the end.
class SharedScratch {
public:
    explicit SharedScratch(const std::string& name) {
        long id = world_rank() == 0 ? static_cast<long>(::getpid()) : 0;
        MPI_Bcast(&id, 1, MPI_LONG, 0, MPI_COMM_WORLD);
        path_ = std::filesystem::path(EBNN_BINARY_DIR) / "tests" / "mpi" / "scratch" / (name + "-" + std::to_string(id));
        if (world_rank() == 0) {
            std::filesystem::remove_all(path_);
            std::filesystem::create_directories(path_);
        }
        MPI_Barrier(MPI_COMM_WORLD);
    }
    ~SharedScratch() {
        MPI_Barrier(MPI_COMM_WORLD);
        std::error_code ignored;
        if (world_rank() == 0) std::filesystem::remove_all(path_, ignored);
    }
    SharedScratch(const SharedScratch&) = delete;
    SharedScratch& operator=(const SharedScratch&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

}  // namespace ebnn::test

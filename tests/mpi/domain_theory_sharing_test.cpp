// The domain-theory cache shared by the ranks of an MPI job through one
// folder: ranks that ask for one domain theory at the same moment train it
// once and all use the same models; a published one is read without the lock.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/registry.hpp"
#include "mpi_test_support.hpp"

using namespace ebnn;

namespace {

experiment::DomainTheorySettings toy_settings(std::uint64_t seed) {
    experiment::DomainTheorySettings s;
    s.env_plugin = "toy-env";
    s.env_params = nlohmann::json::object();
    s.plugin = "toy-linear";
    s.params = {{"bias", 0.0}};
    s.examples_per_action = 400;
    s.test_examples_per_action = 400;
    s.walk_length = 5;
    s.seed = seed;
    return s;
}

/// Holds the write lock of a domain-theory folder, as a writer does.
class HeldLock {
public:
    explicit HeldLock(const std::filesystem::path& dir)
        : fd_(::open((dir / ".ebnn-write.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
        locked_ = fd_ >= 0 && ::flock(fd_, LOCK_EX) == 0;
    }
    ~HeldLock() {
        if (fd_ >= 0) ::close(fd_);
    }
    HeldLock(const HeldLock&) = delete;
    HeldLock& operator=(const HeldLock&) = delete;
    bool locked() const { return locked_; }

private:
    int fd_;
    bool locked_ = false;
};

}  // namespace

TEST_CASE("ranks that ask for one domain theory at once train it once and share it") {
    auto scheduler = test::mpi_scheduler();
    test::SharedScratch scratch("domain-theory-sharing");
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    // Each rank's own cache object, as in `ebnn run`: only the folder is shared.
    experiment::DomainTheoryCache cache(scratch / "cache", registry);
    for (std::uint64_t seed = 11; seed < 14; ++seed) {
        const auto s = toy_settings(seed);
        scheduler->barrier();
        const auto dt = cache.get(s);
        CHECK(test::sum_over_ranks(dt.trained_now ? 1 : 0) == 1);
        // The same models everywhere: every rank's prediction is rank 0's.
        const double prediction = dt.models->model(1).predict(Vector::Constant(1, 0.25))(0);
        double rank0 = prediction;
        MPI_Bcast(&rank0, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        CHECK(prediction == rank0);
    }
}

TEST_CASE("a published domain theory is read while a writer holds its folder's lock") {
    auto scheduler = test::mpi_scheduler();
    test::SharedScratch scratch("domain-theory-published");
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto s = toy_settings(5);
    const auto folder = scratch / "cache" / s.key(s.code_versions(registry));
    if (scheduler->leader()) experiment::DomainTheoryCache(scratch / "cache", registry).get(s);
    scheduler->barrier();
    // Rank 1 holds the lock until rank 0 has loaded the published folder
    // (at most a minute: a test that fails, not hangs).
    const auto loaded = scratch / "loaded-by-0";
    bool loaded_under_the_lock = true;
    if (test::world_rank() == 1) {
        HeldLock lock(folder);
        CHECK(lock.locked());
        test::touch(scratch / "locked-by-1");
        loaded_under_the_lock = test::wait_for_file(loaded);
    } else if (test::world_rank() == 0 && test::world_size() > 1) {
        CHECK(test::wait_for_file(scratch / "locked-by-1"));
        CHECK_FALSE(experiment::DomainTheoryCache(scratch / "cache", registry).get(s).trained_now);
        test::touch(loaded);
    }
    CHECK(test::sum_over_ranks(loaded_under_the_lock ? 1 : 0) == test::world_size());
}

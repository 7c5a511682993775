// The domain-theory cache shared by the ranks of an MPI job through one
// folder: ranks that ask for one domain theory at the same moment train it
// once, and all use the same models.
#include <catch2/catch.hpp>

#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/registry.hpp"
#include "mpi_test_support.hpp"

using namespace ebnn;

TEST_CASE("ranks that ask for one domain theory at once train it once and share it") {
    auto scheduler = test::mpi_scheduler();
    test::SharedScratch scratch("domain-theory-sharing");
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    experiment::DomainTheorySettings s;
    s.env_plugin = "toy-env";
    s.env_params = nlohmann::json::object();
    s.plugin = "toy-linear";
    s.params = {{"bias", 0.0}};
    s.examples_per_action = 400;
    s.test_examples_per_action = 400;
    s.walk_length = 5;
    s.seed = 11;
    // Each rank's own cache object, as in `ebnn run`: only the folder is shared.
    experiment::DomainTheoryCache cache(scratch / "cache", registry);
    for (int round = 0; round < 3; ++round) {
        s.seed = 11 + static_cast<std::uint64_t>(round);
        scheduler->barrier();
        const auto dt = cache.get(s);
        CHECK(test::sum_over_ranks(dt.trained_now ? 1 : 0) == 1);
        // The same models everywhere: the prediction of rank 0's equals every rank's.
        double prediction = dt.models->model(1).predict(Vector::Constant(1, 0.25))(0);
        double rank0 = prediction;
        MPI_Bcast(&rank0, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        CHECK(prediction == rank0);
        CHECK(test::sum_over_ranks(dt.test_rms == experiment::DomainTheoryCache(scratch / "cache", registry).get(s).test_rms ? 1 : 0) ==
              test::world_size());
    }
}

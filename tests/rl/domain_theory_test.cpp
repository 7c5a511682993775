// Domain theories: sampled transitions, training, saving, loading, caching.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/domain_theory_training.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;

namespace {

experiment::DomainTheorySettings toy_settings() {
    experiment::DomainTheorySettings s;
    s.env_plugin = "toy-env";
    s.env_params = nlohmann::json::object();
    s.plugin = "toy-linear";
    s.params = {{"bias", 0.0}};
    s.examples_per_action = 30;
    s.test_examples_per_action = 50;
    s.walk_length = 5;
    s.payoff_scale = 100.0;
    s.seed = 7;
    return s;
}

}  // namespace

TEST_CASE("random transitions fill every action's quota with consistent targets") {
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto env = registry.create_environment("toy-env", nlohmann::json::object());
    const auto data = rl::sample_transitions(*env, 25, 4, 100.0, 3);
    REQUIRE(data.inputs.size() == 2);
    for (int a = 0; a < 2; ++a) {
        const auto& X = data.inputs[static_cast<std::size_t>(a)];
        const auto& Y = data.targets[static_cast<std::size_t>(a)];
        REQUIRE(X.cols() == 25);
        REQUIRE(Y.rows() == 2);
        // The corridor moves by exactly +-1, and pays 100 (scaled: 1) at x >= 3.
        for (Index i = 0; i < 25; ++i) {
            CHECK(Y(0, i) == X(0, i) + (a == 1 ? 1.0 : -1.0));
            CHECK(Y(1, i) == (Y(0, i) >= 3.0 ? 1.0 : 0.0));
        }
    }
    // Same seed, same data.
    const auto again = rl::sample_transitions(*env, 25, 4, 100.0, 3);
    CHECK(again.inputs[0] == data.inputs[0]);
    CHECK(again.targets[1] == data.targets[1]);
}

TEST_CASE("a trained domain theory is saved, reloads to the same predictions, and is cached by its settings") {
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto s = toy_settings();
    const auto trained = experiment::train_domain_theory(s, registry, dir / "dt");
    CHECK(trained.trained_now);
    CHECK(trained.test_rms >= 0.0);
    CHECK(trained.manifest["observation_dim"] == 1);
    CHECK(trained.manifest["examples_per_action"] == 30);
    CHECK(trained.manifest["key"] == s.key());

    const experiment::DomainTheoryExpectation fits{"toy-env", nlohmann::json::object(), 1, 2};
    const auto loaded = experiment::load_domain_theory(dir / "dt", registry, fits, "test");
    const Vector x = Vector::Constant(1, 1.5);
    for (int a = 0; a < 2; ++a) CHECK(loaded.models->model(a).predict(x) == trained.models->model(a).predict(x));
    CHECK(loaded.test_rms == trained.test_rms);

    const experiment::DomainTheoryExpectation other{"toy-env", nlohmann::json::object(), 3, 2};
    CHECK_THROWS_AS(experiment::load_domain_theory(dir / "dt", registry, other, "test"), DimensionError);

    experiment::DomainTheoryCache cache(dir / "cache", registry);
    const auto first = cache.get(s);
    CHECK(first.trained_now);
    CHECK_FALSE(cache.get(s).trained_now);  // in memory
    experiment::DomainTheoryCache fresh(dir / "cache", registry);
    const auto from_disk = fresh.get(s);
    CHECK_FALSE(from_disk.trained_now);  // from the folder the first cache wrote
    CHECK(from_disk.models->model(1).predict(x) == first.models->model(1).predict(x));
    auto other_seed = s;
    other_seed.seed = 8;
    CHECK(other_seed.key() != s.key());
    CHECK(fresh.get(other_seed).trained_now);
}

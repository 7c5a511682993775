// Domain-theory transfer (domain_theory.transfer, domain_theory.trained_in):
// action models of another world of the same plugin are refused unless the
// config asks for them, and a run that uses them records both worlds.
// simworld as the environment, toy-linear as the action models (fast).
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

const json kMovedGoal = {{"goal", {{"center", {2.0, 8.0}}}}};

json config_in(const json& world) {
    return {{"environment", {{"plugin", "simworld"}, {"params", world}}},
            {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}, {"test_examples_per_action", 20}}},
            {"q_function", {{"plugin", "toy-linear"}}},
            {"learner", {{"episodes", 1}, {"max_steps", 5}}},
            {"evaluation", {{"test_starts", 2}}},
            {"seeds", {1}}};
}

/// A toy domain theory trained in the paper's world (simworld's defaults).
struct PaperWorldTheory {
    test::TempDir dir;
    PluginRegistry registry{{EBNN_TEST_PLUGIN_DIR}};
    std::filesystem::path path = dir / "paper-world";
    json world = registry.resolve_params("simworld", json::object(), "test");
    PaperWorldTheory() {
        experiment::DomainTheorySettings s;
        s.env_plugin = "simworld";
        s.env_params = world;
        s.plugin = "toy-linear";
        s.params = registry.resolve_params("toy-linear", json::object(), "test");
        s.examples_per_action = 20;
        s.test_examples_per_action = 20;
        s.seed = 3;
        experiment::train_domain_theory(s, registry, path);
    }
};

experiment::ExperimentPlan load(const test::TempDir& dir, const json& config, PluginRegistry& registry) {
    return experiment::load_experiment(test::write_json(dir / "exp.json", config), registry);
}

}  // namespace

TEST_CASE("a saved domain theory of another world is refused without transfer, naming what differs") {
    const PaperWorldTheory dt;
    json config = config_in(kMovedGoal);
    config["domain_theory"]["path"] = dt.path.string();
    const auto message = test::load_error<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json: /domain_theory/path") &&
                            Catch::Contains("the domain theory was trained for other environment parameters:") &&
                            Catch::Contains("/goal/center/0: trained with 8.0, the experiment has 2.0") &&
                            Catch::Contains("\"transfer\": true"));
    config["domain_theory"]["transfer"] = false;
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("/goal/center/0"));
}

TEST_CASE("with transfer a saved domain theory of another world is used, and the run records both worlds") {
    const PaperWorldTheory dt;
    json config = config_in(kMovedGoal);
    config["domain_theory"]["path"] = dt.path.string();
    config["domain_theory"]["transfer"] = true;
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto plan = load(dir, config, registry);
    experiment::RunOptions options;
    options.out_dir = dir / "run";
    const auto result = experiment::run_experiment(plan, registry, options);
    REQUIRE(result.runs.size() == 1);
    CHECK(result.runs[0].domain_theory_dir == dt.path.string());
    const json record = load_json_file(options.out_dir / "config.resolved.json");
    CHECK(record["environment"]["params"]["goal"]["center"] == json({2.0, 8.0}));
    const json& used = record["variants"][0]["domain_theory"];
    CHECK(used["transfer"] == true);
    CHECK(used["trained_in"] == dt.world);
    CHECK(used["trained_in"]["goal"]["center"] == json({8.0, 8.0}));

    // The record runs again as it is: trained_in now says which world the saved theory must come from.
    PluginRegistry again({EBNN_TEST_PLUGIN_DIR});
    CHECK_NOTHROW(load(dir, record, again));
    json other = record;
    other["variants"][0]["domain_theory"]["trained_in"]["goal"]["radius"] = 0.5;
    CHECK_THAT(test::load_error<ConfigError>(other), Catch::Contains("/goal/radius"));
}

TEST_CASE("trained_in trains the action models in another world, only with transfer") {
    json config = config_in(kMovedGoal);
    config["domain_theory"]["trained_in"] = json::object();
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("exp.json: /domain_theory/trained_in") &&
                                                  Catch::Contains("/goal/center/0") &&
                                                  Catch::Contains("\"transfer\": true"));

    config["domain_theory"]["transfer"] = true;
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto plan = load(dir, config, registry);
    const json paper_world = registry.resolve_params("simworld", json::object(), "test");
    const auto& dt = plan.variants[0].domain_theory;
    CHECK(dt.training.env_params == paper_world);
    CHECK(plan.environment.params["goal"]["center"] == json({2.0, 8.0}));
    CHECK(plan.resolved["variants"][0]["domain_theory"]["trained_in"] == paper_world);
    CHECK(plan.resolved["environment"]["params"]["goal"]["center"] == json({2.0, 8.0}));

    // The cache key is the one of the same models trained for the paper's world: they are shared.
    PluginRegistry registry2({EBNN_TEST_PLUGIN_DIR});
    const auto native = load(dir, config_in(json::object()), registry2);
    const auto& native_dt = native.variants[0].domain_theory;
    CHECK(native_dt.for_run(1).key(json::object()) == dt.for_run(1).key(json::object()));

    // The same world as the experiment's needs no transfer.
    json same = config_in(kMovedGoal);
    same["domain_theory"]["trained_in"] = kMovedGoal;
    PluginRegistry registry3({EBNN_TEST_PLUGIN_DIR});
    CHECK_NOTHROW(load(dir, same, registry3));
}

TEST_CASE("transfer needs a world to transfer from, of the experiment's sizes") {
    json config = config_in(kMovedGoal);
    config["domain_theory"]["transfer"] = true;
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/transfer") && Catch::Contains("nothing to transfer"));
    config["domain_theory"]["trained_in"] = {{"turn_angles_deg", {-30.0, 0.0, 30.0}}};
    CHECK_THAT(test::load_error<DimensionError>(config),
               Catch::Contains("exp.json: /domain_theory/trained_in") && Catch::Contains("3 actions"));
    config["domain_theory"]["trained_in"] = {{"no_such_key", 1}};
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("/domain_theory/trained_in"));
    // Induction variants have no domain theory, so their transfer settings are not looked at.
    config["arbitration"] = {{"policy", "induction"}};
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    CHECK_NOTHROW(load(dir, config, registry));
}

TEST_CASE("the shipped transfer configs parse, and train their transfer variant in the paper's world") {
    const auto configs = std::filesystem::path(EBNN_SOURCE_DIR) / "examples" / "transfer" / "configs";
    int checked = 0;
    for (const auto& entry : std::filesystem::directory_iterator(configs)) {
        INFO(entry.path().string());
        PluginRegistry registry;
        const auto plan = experiment::load_experiment(entry.path(), registry);
        const json paper_world = registry.resolve_params("simworld", json::object(), "test");
        REQUIRE(plan.variants.size() == 3);
        CHECK(plan.environment.params != paper_world);
        CHECK(plan.variants[0].domain_theory.training.env_params == paper_world);
        CHECK(plan.variants[1].domain_theory.training.env_params == plan.environment.params);
        CHECK_FALSE(plan.variants[2].uses_domain_theory());
        ++checked;
    }
    CHECK(checked == 3);
}

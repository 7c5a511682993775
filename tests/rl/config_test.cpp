// Experiment configs are refused before any training, with the file, the
// JSON path and the reason. Uses the registry's test plugins (toy-env: an
// environment, toy-linear: an approximator).
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

json valid_config() {
    return {{"environment", {{"plugin", "toy-env"}}},
            {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}}},
            {"q_function", {{"plugin", "toy-linear"}, {"params", {{"bias", 0.5}}}}},
            {"learner", {{"episodes", 3}, {"max_steps", 10}}},
            {"seeds", {1}}};
}

// Load `config` from a file named exp.json; return the error message of type E.
template <class E>
std::string error_of(const json& config) {
    test::TempDir dir;
    const auto file = test::write_json(dir / "exp.json", config);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    try {
        experiment::load_experiment(file, registry);
    } catch (const E& e) {
        return e.what();
    } catch (const std::exception& e) {
        FAIL("wrong exception type: " << e.what());
    }
    FAIL("config was accepted");
    return {};
}

}  // namespace

TEST_CASE("a valid config resolves with every default filled in") {
    test::TempDir dir;
    json config = valid_config();
    config["variants"] = {{{"name", "EBNN"}}, {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}};
    const auto file = test::write_json(dir / "exp.json", config);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto c = experiment::load_experiment(file, registry);
    CHECK(c.name == "exp");
    CHECK(c.observation_dim == 1);
    CHECK(c.action_count == 2);
    REQUIRE(c.variants.size() == 2);
    CHECK(c.variants[0].config["learner"]["gamma"] == 0.9);
    CHECK(c.variants[0].config["learner"]["lambda"] == 0.7);
    CHECK(c.variants[0].config["learner"]["episodes"] == 3);
    CHECK(c.variants[0].config["q_function"]["params"]["bias"] == 0.5);
    CHECK(c.variants[0].config["domain_theory"]["params"]["bias"] == 0.0);  // plugin default filled
    CHECK(c.variants[0].uses_domain_theory());
    CHECK_FALSE(c.variants[1].uses_domain_theory());
    CHECK(c.variants[1].origin.at("arbitration") == "/variants/1/arbitration");
    CHECK(c.resolved["variants"].size() == 2);
}

TEST_CASE("a value of the wrong type names the file and the JSON path") {
    json config = valid_config();
    config["learner"]["gamma"] = "high";
    const auto message = error_of<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json") && Catch::Contains("/learner/gamma"));
}

TEST_CASE("an unknown key is an error") {
    json config = valid_config();
    config["learner"]["gama"] = 0.9;
    const auto message = error_of<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json") && Catch::Contains("/learner") && Catch::Contains("gama"));
    json top = valid_config();
    top["episodes"] = 10;
    CHECK_THAT(error_of<ConfigError>(top), Catch::Contains("exp.json") && Catch::Contains("episodes"));
}

TEST_CASE("errors inside a variant name the variant's JSON path") {
    json config = valid_config();
    config["variants"] = {{{"name", "a"}}, {{"name", "b"}, {"learner", {{"lambda", 2.0}}}}};
    CHECK_THAT(error_of<ConfigError>(config), Catch::Contains("exp.json") && Catch::Contains("/variants/1/learner/lambda"));
    config["variants"][1] = {{"name", "b"}, {"q_function", {{"params", {{"bais", 1.0}}}}}};
    CHECK_THAT(error_of<ConfigError>(config),
               Catch::Contains("exp.json: /variants/1/q_function/params") && Catch::Contains("bais"));
}

TEST_CASE("a plugin's params block is validated against the plugin's schema") {
    json config = valid_config();
    config["q_function"]["params"] = {{"bias", "zero"}};
    CHECK_THAT(error_of<ConfigError>(config), Catch::Contains("exp.json: /q_function/params"));
    config = valid_config();
    config["domain_theory"]["params"] = {{"unknown", 1}};
    CHECK_THAT(error_of<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/params") && Catch::Contains("unknown"));
}

TEST_CASE("an unknown plugin name is a PluginError naming the JSON path") {
    json config = valid_config();
    config["q_function"]["plugin"] = "no-such-plugin";
    CHECK_THAT(error_of<PluginError>(config),
               Catch::Contains("exp.json: /q_function/plugin") && Catch::Contains("no-such-plugin"));
    config = valid_config();
    config["environment"]["plugin"] = "no-such-world";
    CHECK_THAT(error_of<PluginError>(config), Catch::Contains("exp.json: /environment/plugin"));
}

TEST_CASE("a plugin of the wrong kind is refused") {
    json config = valid_config();
    config["q_function"]["plugin"] = "toy-env";
    CHECK_THAT(error_of<PluginError>(config), Catch::Contains("exp.json: /q_function/plugin") &&
                                                  Catch::Contains("environment") && Catch::Contains("approximator"));
    config = valid_config();
    config["environment"]["plugin"] = "toy-linear";
    CHECK_THAT(error_of<PluginError>(config), Catch::Contains("exp.json: /environment/plugin"));
}

TEST_CASE("a saved domain theory for other dimensions or another environment is refused") {
    test::TempDir dt;
    json manifest = {{"format", 1},
                     {"environment", {{"plugin", "simworld"}, {"params", json::object()}}},
                     {"observation_dim", 4},
                     {"action_count", 5},
                     {"approximator", {{"plugin", "toy-linear"}, {"params", json::object()}}},
                     {"payoff_scale", 100},
                     {"models", {"a0", "a1", "a2", "a3", "a4"}}};
    test::write_json(dt / "manifest.json", manifest);
    json config = valid_config();
    config["domain_theory"]["path"] = dt.path().string();
    CHECK_THAT(error_of<DimensionError>(config), Catch::Contains("exp.json: /domain_theory/path") &&
                                                     Catch::Contains("size 4") && Catch::Contains("size 1"));

    manifest["observation_dim"] = 1;
    manifest["action_count"] = 2;
    manifest["models"] = {"a0", "a1"};
    test::write_json(dt / "manifest.json", manifest);
    CHECK_THAT(error_of<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/path") && Catch::Contains("simworld"));

    config["domain_theory"]["path"] = (dt.path() / "nowhere").string();
    CHECK_THAT(error_of<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/path") && Catch::Contains("manifest.json"));
}

TEST_CASE("induction variants need no domain theory, so a bad one does not matter there") {
    json config = valid_config();
    config["arbitration"] = {{"policy", "induction"}};
    config["domain_theory"]["plugin"] = "toy-env";  // would be the wrong kind
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    CHECK_NOTHROW(experiment::load_experiment(test::write_json(dir / "exp.json", config), registry));
}

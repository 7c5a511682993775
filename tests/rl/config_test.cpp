// Experiment configs are refused before any training, with the file, the
// JSON path and the reason. Uses the registry's test plugins (toy-env: an
// environment, toy-linear: an approximator).
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/random.hpp"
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
    CHECK(c.variants[0].learner.td.gamma == 0.9);
    CHECK(c.variants[0].learner.td.lambda == 0.7);
    CHECK(c.variants[0].episodes == 3);
    CHECK(c.variants[0].q_function.params["bias"] == 0.5);
    CHECK(c.variants[0].domain_theory.training.params["bias"] == 0.0);  // plugin default filled
    CHECK(c.variants[0].uses_domain_theory());
    CHECK_FALSE(c.variants[1].uses_domain_theory());
    CHECK(c.variants[1].origin.at("arbitration") == "/variants/1/arbitration");
    CHECK(c.resolved["variants"].size() == 2);
}

TEST_CASE("the plan holds typed learner, exploration, replay, arbitration and evaluation settings") {
    test::TempDir dir;
    json config = valid_config();
    config["learner"]["exploration"] = {{"policy", "boltzmann"}, {"temperature", 4.0}};
    config["learner"]["delta"] = "chain";
    config["learner"]["slope_clip"] = 50.0;
    config["learner"]["q_bounds"] = {-10, 10};
    config["evaluation"] = {{"test_starts", 7}};
    config["variants"] = {{{"name", "static"}, {"arbitration", {{"policy", "static"}, {"alpha", 0.25}}}},
                          {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}};
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto plan = experiment::load_experiment(test::write_json(dir / "exp.json", config), registry);
    const auto& v = plan.variants[0];
    CHECK(v.learner.exploration.policy == rl::ExplorationSettings::Policy::boltzmann);
    CHECK(v.learner.exploration.temperature == 4.0);
    CHECK(v.learner.exploration.temperature_decay == 0.95);  // schema default
    CHECK(v.learner.replay.delta_mode == rl::DeltaMode::chain);
    CHECK(v.learner.replay.slope_clip == 50.0);
    CHECK(v.learner.q_min == -10.0);
    CHECK(v.learner.q_max == 10.0);
    CHECK(v.learner.max_steps == 10);
    CHECK(v.q_scale == 100.0);
    CHECK(v.arbitration.policy == ArbitrationSettings::Policy::static_alpha);
    CHECK(v.arbitration.alpha == 0.25);
    CHECK(v.evaluation.test_starts == 7);
    CHECK(v.file_stem == "static");
    CHECK_THAT(v.q_function.params_at, Catch::EndsWith("exp.json: /q_function/params"));
    REQUIRE(v.domain_theory.source == experiment::DomainTheoryPlan::Source::trained);
    CHECK(v.domain_theory.training.examples_per_action == 20);
    CHECK(v.domain_theory.training.env_plugin == "toy-env");
    CHECK(v.domain_theory.for_run(1).seed == derive_seed(1, "domain_theory"));
    CHECK(plan.variants[1].domain_theory.source == experiment::DomainTheoryPlan::Source::none);
    CHECK(plan.trains_domain_theories());
}

TEST_CASE("a value of the wrong type names the file and the JSON path") {
    json config = valid_config();
    config["learner"]["gamma"] = "high";
    const auto message = test::load_error<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json") && Catch::Contains("/learner/gamma"));
}

TEST_CASE("an unknown key is an error") {
    json config = valid_config();
    config["learner"]["gama"] = 0.9;
    const auto message = test::load_error<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json") && Catch::Contains("/learner") && Catch::Contains("gama"));
    json top = valid_config();
    top["episodes"] = 10;
    CHECK_THAT(test::load_error<ConfigError>(top), Catch::Contains("exp.json") && Catch::Contains("episodes"));
}

TEST_CASE("errors inside a variant name the variant's JSON path") {
    json config = valid_config();
    config["variants"] = {{{"name", "a"}}, {{"name", "b"}, {"learner", {{"lambda", 2.0}}}}};
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("exp.json") && Catch::Contains("/variants/1/learner/lambda"));
    config["variants"][1] = {{"name", "b"}, {"q_function", {{"params", {{"bais", 1.0}}}}}};
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /variants/1/q_function/params") && Catch::Contains("bais"));
}

TEST_CASE("a plugin's params block is validated against the plugin's schema") {
    json config = valid_config();
    config["q_function"]["params"] = {{"bias", "zero"}};
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("exp.json: /q_function/params"));
    config = valid_config();
    config["domain_theory"]["params"] = {{"unknown", 1}};
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/params") && Catch::Contains("unknown"));
}

TEST_CASE("an unknown plugin name is a PluginError naming the JSON path") {
    json config = valid_config();
    config["q_function"]["plugin"] = "no-such-plugin";
    CHECK_THAT(test::load_error<PluginError>(config),
               Catch::Contains("exp.json: /q_function/plugin") && Catch::Contains("no-such-plugin"));
    config = valid_config();
    config["environment"]["plugin"] = "no-such-world";
    CHECK_THAT(test::load_error<PluginError>(config), Catch::Contains("exp.json: /environment/plugin"));
}

TEST_CASE("a plugin of the wrong kind is refused") {
    json config = valid_config();
    config["q_function"]["plugin"] = "toy-env";
    CHECK_THAT(test::load_error<PluginError>(config), Catch::Contains("exp.json: /q_function/plugin") &&
                                                  Catch::Contains("environment") && Catch::Contains("approximator"));
    config = valid_config();
    config["environment"]["plugin"] = "toy-linear";
    CHECK_THAT(test::load_error<PluginError>(config), Catch::Contains("exp.json: /environment/plugin"));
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
    CHECK_THAT(test::load_error<DimensionError>(config), Catch::Contains("exp.json: /domain_theory/path") &&
                                                     Catch::Contains("size 4") && Catch::Contains("size 1"));

    manifest["observation_dim"] = 1;
    manifest["action_count"] = 2;
    manifest["models"] = {"a0", "a1"};
    test::write_json(dt / "manifest.json", manifest);
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /domain_theory/path") && Catch::Contains("simworld"));

    config["domain_theory"]["path"] = (dt.path() / "nowhere").string();
    CHECK_THAT(test::load_error<ConfigError>(config),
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

TEST_CASE("q_bounds with lo >= hi is refused at parse time, naming the block it came from") {
    json config = valid_config();
    config["variants"] = {{{"name", "a"}}, {{"name", "b"}, {"learner", {{"q_bounds", {100, -100}}}}}};
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /variants/1/learner/q_bounds") && Catch::Contains("lo < hi"));
    // From the base, although variant b overrides another learner setting.
    config["learner"]["q_bounds"] = {1, 1};
    config["variants"][1]["learner"] = {{"gamma", 0.5}};
    CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("exp.json: /learner/q_bounds"));
}

TEST_CASE("variant names that give one results file name are refused, naming both") {
    json config = valid_config();
    config["variants"] = {{{"name", "A b"}}, {{"name", "x"}}, {{"name", "a-B"}}};
    const auto message = test::load_error<ConfigError>(config);
    CHECK_THAT(message, Catch::Contains("exp.json: /variants/2/name") && Catch::Contains("'a-B'") &&
                            Catch::Contains("'A b'") && Catch::Contains("/variants/0/name") &&
                            Catch::Contains("runs/a-b-seed"));
    config["variants"] = {{{"name", "a"}}, {{"name", "a"}}};
    CHECK_THAT(test::load_error<ConfigError>(config),
               Catch::Contains("exp.json: /variants/1/name") && Catch::Contains("used twice"));
}

TEST_CASE("counts beyond what the code holds are refused, not wrapped") {
    auto refused = [](const std::string& pointer, const json& value) {
        json config = valid_config();
        config[json::json_pointer(pointer)] = value;
        INFO(pointer << " = " << value.dump());
        CHECK_THAT(test::load_error<ConfigError>(config), Catch::Contains("exp.json") && Catch::Contains(pointer));
    };
    refused("/learner/episodes", 4294967297LL);  // int: 1
    refused("/learner/episodes", 1000000000000LL);
    refused("/learner/max_steps", 4294967297LL);
    refused("/evaluation/test_starts", 3000000000LL);
    refused("/domain_theory/walk_length", 4294967297LL);
    refused("/domain_theory/examples_per_action", 4294967297LL);
    refused("/threads", 4294967297LL);
    refused("/seeds/0", -1);
    refused("/seeds/0", 18446744073709551615ULL);
}

TEST_CASE("checked_count converts whole numbers that fit and names the context otherwise") {
    using experiment::checked_count;
    CHECK(checked_count<int>(json(0), "c") == 0);
    CHECK(checked_count<int>(json(2147483647), "c") == 2147483647);
    CHECK(checked_count<std::uint64_t>(json(18446744073709551615ULL), "c") == 18446744073709551615ULL);
    CHECK_THROWS_WITH(checked_count<int>(json(4294967297LL), "exp.json: /learner/episodes"),
                      "exp.json: /learner/episodes: 4294967297 is not a whole number from 0 to 2147483647");
    CHECK_THROWS_AS(checked_count<int>(json(-1), "c"), ConfigError);
    CHECK_THROWS_AS(checked_count<std::uint64_t>(json(-1), "c"), ConfigError);
    CHECK_THROWS_AS(checked_count<std::int64_t>(json(9223372036854775808ULL), "c"), ConfigError);
    CHECK_THROWS_AS(checked_count<int>(json(2.5), "c"), ConfigError);
    CHECK_THROWS_AS(checked_count<int>(json("3"), "c"), ConfigError);
}

TEST_CASE("a seed on the command line is decimal digits that fit, nothing else") {
    using experiment::seed_text_error;
    for (const char* good : {"0", "1", "42", "9223372036854775807"}) CHECK(seed_text_error(good).empty());
    for (const char* bad : {"", "-1", "+1", " 1", "1 ", "0x10", "1.5", "1e3", "9223372036854775808",
                            "18446744073709551616", "seed"}) {
        INFO("'" << bad << "'");
        CHECK_THAT(seed_text_error(bad), Catch::Contains("is not a seed"));
    }
}

// The real plugins (simworld, nearest): their factories refuse what no
// schema states, and parsing builds every object a run builds, so these are
// refused before any training, with the block's JSON path.
TEST_CASE("what only a plugin's factory refuses is refused at parse time, naming the block") {
    const json base = {{"environment", {{"plugin", "simworld"}}},
                       {"domain_theory", {{"plugin", "nearest"}}},
                       {"q_function", {{"plugin", "nearest"}}},
                       {"seeds", {1}}};
    const json bad_scale = {{"input_scale", {1, 2}}};  // simworld has 4 observations
    auto refused = [](const json& config, const std::string& path) {
        test::TempDir dir;
        PluginRegistry registry;
        INFO(config.dump());
        try {
            experiment::load_experiment(test::write_json(dir / "exp.json", config), registry);
            FAIL("accepted");
        } catch (const Error& e) {
            CHECK_THAT(e.what(), Catch::Contains("exp.json: " + path) && Catch::Contains("input_scale"));
        }
    };
    json config = base;
    config["variants"] = {{{"name", "a"}}, {{"name", "b"}, {"q_function", {{"params", bad_scale}}}}};
    refused(config, "/variants/1/q_function/params");
    config = base;
    config["domain_theory"]["params"] = bad_scale;
    refused(config, "/domain_theory/params");
    config["arbitration"] = {{"policy", "induction"}};  // no domain theory: nothing to refuse
    test::TempDir dir;
    PluginRegistry registry;
    CHECK_NOTHROW(experiment::load_experiment(test::write_json(dir / "exp.json", config), registry));
}

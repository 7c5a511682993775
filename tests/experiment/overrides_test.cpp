// Command-line changes to a config (--set, --episodes, --seeds, --sweep):
// applied to the document, judged by the schema like the file, errors
// naming the option and the path.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/overrides.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

json override_config() {
    return {{"environment", {{"plugin", "toy-env"}}},
            {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}, {"test_examples_per_action", 20}}},
            {"q_function", {{"plugin", "toy-linear"}}},
            {"learner", {{"episodes", 4}, {"max_steps", 8}}},
            {"seeds", {3, 4}},
            {"variants", {{{"name", "ebnn"}}, {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}}}};
}

json with(const experiment::ConfigOverrides& o, json document = override_config()) {
    return experiment::apply_overrides(std::move(document), o);
}

experiment::ConfigOverrides sets(std::vector<std::string> s) {
    experiment::ConfigOverrides o;
    o.sets = std::move(s);
    return o;
}

experiment::ConfigOverrides sweeps(std::vector<std::string> s) {
    experiment::ConfigOverrides o;
    o.sweeps = std::move(s);
    return o;
}

}  // namespace

TEST_CASE("ebnn run --set takes dotted paths and JSON pointers, values are JSON, else strings") {
    CHECK(experiment::override_pointer("learner.exploration.epsilon", "--set").to_string() ==
          "/learner/exploration/epsilon");
    CHECK(experiment::override_pointer("/variants/1/name", "--set").to_string() == "/variants/1/name");
    const json d = with(sets({"learner.episodes=7", "/learner/max_steps=9", "arbitration.policy=induction",
                              "q_function.params={\"a\": [1, 2]}", "variants.1.learner.episodes=2",
                              "evaluation.test_starts=5"}));
    CHECK(d["learner"]["episodes"] == 7);
    CHECK(d["learner"]["max_steps"] == 9);
    CHECK(d["arbitration"]["policy"] == "induction");
    CHECK(d["q_function"]["params"]["a"] == json({1, 2}));
    CHECK(d["variants"][1]["learner"]["episodes"] == 2);
    CHECK(d["evaluation"]["test_starts"] == 5);  // a missing block is made
}

TEST_CASE("ebnn run --set errors name the option and the path") {
    auto refused = [](const std::string& text) {
        try {
            with(sets({text}));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("not refused");
    };
    CHECK_THAT(refused("learner.episodes"), Contains("--set learner.episodes: expected PATH=VALUE"));
    CHECK_THAT(refused("learner..episodes=1"), Contains("--set learner..episodes=1") && Contains("empty key"));
    CHECK_THAT(refused("learner.episodes.x=1"), Contains("--set learner.episodes.x=1: /learner/episodes is number"));
    CHECK_THAT(refused("variants.5.name=x"), Contains("--set variants.5.name=x: /variants has 2 entries"));
    CHECK_THAT(refused("/a~2=1"), Contains("--set /a~2=1: '/a~2' is not a JSON pointer"));
}

TEST_CASE("a value --set gives is validated by the schema like the file, and the error names --set and the path") {
    test::TempDir dir;
    const auto file = test::write_json(dir / "exp.json", override_config());
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    try {
        experiment::load_experiment(file, registry, sets({"learner.episodes=0"}));
        FAIL("not refused");
    } catch (const ConfigError& e) {
        CHECK_THAT(e.what(), Contains("(with --set learner.episodes=0)") && Contains("/learner/episodes"));
    }
    try {
        experiment::load_experiment(file, registry, sets({"learner.no_such_key=1"}));
        FAIL("not refused");
    } catch (const ConfigError& e) {
        CHECK_THAT(e.what(), Contains("--set learner.no_such_key=1") && Contains("no_such_key"));
    }
    const auto plan = experiment::load_experiment(file, registry, sets({"learner.episodes=3"}));
    CHECK(plan.variants[0].episodes == 3);
    CHECK(plan.resolved["learner"]["episodes"] == 3);  // the record says what ran
}

TEST_CASE("ebnn run --episodes sets the base and every variant that sets its own, and --seeds replaces the seeds") {
    json config = override_config();
    config["variants"][1]["learner"] = {{"episodes", 9}};
    experiment::ConfigOverrides o;
    o.episodes = 2;
    o.seeds = {7, 8, 9};
    const json d = with(o, config);
    CHECK(d["learner"]["episodes"] == 2);
    CHECK(d["variants"][1]["learner"]["episodes"] == 2);
    CHECK_FALSE(d["variants"][0].contains("learner"));
    CHECK(d["seeds"] == json({7, 8, 9}));
    CHECK(o.label("exp.json") == "exp.json (with --episodes 2, --seeds)");
}

TEST_CASE("ebnn run --sweep makes one variant per value with a derived name, two sweeps form a grid") {
    const json one = with(sweeps({"learner.max_steps=4,8"}));
    REQUIRE(one["variants"].size() == 4);
    CHECK(one["variants"][0]["name"] == "ebnn learner.max_steps=4");
    CHECK(one["variants"][1]["name"] == "ebnn learner.max_steps=8");
    CHECK(one["variants"][3]["name"] == "induction learner.max_steps=8");
    CHECK(one["variants"][3]["learner"]["max_steps"] == 8);
    CHECK(one["variants"][3]["arbitration"]["policy"] == "induction");  // the variant's own settings stay

    const json grid = with(sweeps({"learner.max_steps=4,8", "q_function.params={\"a\":1,\"b\":2},{}"}));
    REQUIRE(grid["variants"].size() == 8);
    CHECK(grid["variants"][0]["name"] == "ebnn learner.max_steps=4 q_function.params={\"a\":1,\"b\":2}");
    CHECK(grid["variants"][1]["q_function"]["params"] == json::object());

    json single = override_config();
    single.erase("variants");
    single["name"] = "exp";
    const json from_base = with(sweeps({"learner.episodes=1,2"}), single);
    REQUIRE(from_base["variants"].size() == 2);
    CHECK(from_base["variants"][1]["name"] == "exp learner.episodes=2");
}

TEST_CASE("a swept config runs every variant with its value, bad sweeps are refused naming --sweep") {
    test::TempDir dir;
    const auto file = test::write_json(dir / "exp.json", override_config());
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto plan = experiment::load_experiment(file, registry, sweeps({"learner.episodes=1,3"}));
    REQUIRE(plan.variants.size() == 4);
    CHECK(plan.variants[1].episodes == 3);
    CHECK(plan.variants[1].file_stem == "ebnn-learner-episodes-3");
    CHECK(plan.resolved["variants"][1]["name"] == "ebnn learner.episodes=3");
    CHECK_THROWS_WITH(with(sweeps({"seeds=1,2"})), Contains("--sweep seeds=1,2: /seeds is not in a block a variant"));
    CHECK_THROWS_WITH(with(sweeps({"learner.episodes=1,1"})), Contains("--sweep learner.episodes=1,1: the value 1"));
    CHECK_THROWS_WITH(with(sweeps({"learner.episodes"})), Contains("--sweep learner.episodes: expected PATH=VALUE"));
}

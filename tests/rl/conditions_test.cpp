// Test conditions (evaluation.conditions, generalization tests): refused
// before training with the file and JSON path; after training, one result
// per (variant, seed, condition), the training world equal to the last
// episode's evaluation, whatever the thread count.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

json config_with_conditions() {
    return {{"environment", {{"plugin", "toy-env"}}},
            {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}, {"test_examples_per_action", 20}}},
            {"q_function", {{"plugin", "toy-linear"}}},
            {"learner", {{"episodes", 4}, {"max_steps", 8}, {"exploration", {{"epsilon", 0.5}}}}},
            {"evaluation", {{"test_starts", 5}, {"conditions", {{{"name", "same world"}, {"params", json::object()}}}}}},
            {"seeds", {3, 4}},
            {"variants",
             {{{"name", "ebnn"}},
              {{"name", "induction"},
               {"arbitration", {{"policy", "induction"}}},
               {"evaluation",
                {{"conditions",
                  {{{"name", "a"}, {"params", json::object()}}, {{"name", "b"}, {"params", json::object()}}}}}}}}}};
}

std::string read(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string load_error(const json& config) {
    test::TempDir dir;
    const auto file = test::write_json(dir / "exp.json", config);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    try {
        experiment::load_experiment(file, registry);
    } catch (const Error& e) {
        return e.what();
    }
    FAIL("config was accepted");
    return {};
}

}  // namespace

TEST_CASE("a bad condition is refused before training, naming the file and JSON path") {
    SECTION("a parameter the environment does not know") {
        json c = config_with_conditions();
        c["variants"][1]["evaluation"]["conditions"][1]["params"] = {{"goal", 5}};
        const auto message = load_error(c);
        CHECK_THAT(message, Catch::Contains("exp.json: /variants/1/evaluation/conditions/1/params"));
    }
    SECTION("in the base block") {
        json c = config_with_conditions();
        c["evaluation"]["conditions"][0]["params"] = {{"width", 2}};
        CHECK_THAT(load_error(c), Catch::Contains("exp.json: /evaluation/conditions/0/params"));
    }
    SECTION("a name used twice, or 'training'") {
        json c = config_with_conditions();
        c["variants"][1]["evaluation"]["conditions"][1]["name"] = "a";
        CHECK_THAT(load_error(c), Catch::Contains("/variants/1/evaluation/conditions/1/name"));
        c["variants"][1]["evaluation"]["conditions"][1]["name"] = "training";
        CHECK_THAT(load_error(c), Catch::Contains("/variants/1/evaluation/conditions/1/name"));
    }
    SECTION("a condition without params (schema)") {
        json c = config_with_conditions();
        c["evaluation"]["conditions"][0].erase("params");
        CHECK_THAT(load_error(c), Catch::Contains("exp.json"));
        CHECK_THAT(load_error(c), Catch::Contains("/evaluation/conditions/0"));
    }
}

TEST_CASE("variants inherit the base conditions unless they give their own") {
    test::TempDir dir;
    json c = config_with_conditions();
    c["variants"].push_back({{"name", "more starts"}, {"evaluation", {{"test_starts", 7}}}});
    const auto file = test::write_json(dir / "exp.json", c);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto config = experiment::load_experiment(file, registry);
    REQUIRE(config.variants.size() == 3);
    CHECK(config.variants[0].evaluation.conditions.size() == 1);
    CHECK(config.variants[1].evaluation.conditions.size() == 2);
    CHECK(config.variants[2].evaluation.conditions.size() == 1);
    CHECK(config.variants[2].evaluation.test_starts == 7);
}

TEST_CASE("a run with conditions writes one row per (variant, seed, condition), the same for 1 and 2 threads") {
    test::TempDir dir;
    const auto file = test::write_json(dir / "exp.json", config_with_conditions());
    std::vector<std::string> csvs;
    for (int threads : {1, 2}) {
        PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
        const auto config = experiment::load_experiment(file, registry);
        experiment::RunOptions options;
        options.out_dir = dir / (std::to_string(threads) + "-threads");
        options.threads = threads;
        const auto result = experiment::run_experiment(config, registry, options);
        REQUIRE(result.runs.size() == 4);
        for (const auto& run : result.runs) {
            const std::size_t expected = run.variant == "ebnn" ? 2 : 3;  // "training" + the variant's own
            REQUIRE(run.conditions.size() == expected);
            CHECK(run.conditions[0].name == "training");
            CHECK(run.conditions[0].test_success == run.episodes.back().test_success);
            CHECK(run.conditions[0].test_mean_steps == run.episodes.back().test_mean_steps);
            // toy-env has no parameters: every test world is the training world.
            for (const auto& cond : run.conditions) {
                CHECK(cond.test_success == run.conditions[0].test_success);
                CHECK(cond.test_mean_steps == run.conditions[0].test_mean_steps);
            }
        }
        const std::string csv = read(options.out_dir / "conditions.csv");
        CHECK(csv == experiment::conditions_csv(result.runs));
        CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 2 + 2 * 3);
        CHECK_THAT(csv, Catch::StartsWith("variant,seed,condition,test_success,test_mean_steps\n\"ebnn\",3,\"training\","));
        const json summary = json::parse(read(options.out_dir / "summary.json"));
        REQUIRE(summary["variants"][1]["conditions"].size() == 3);
        CHECK(summary["variants"][1]["conditions"][2]["name"] == "b");
        CHECK(summary["variants"][1]["conditions"][2]["runs"] == 2);
        CHECK_THAT(experiment::format_summary(result.summary), Catch::Contains("test conditions"));
        csvs.push_back(csv);
    }
    CHECK(csvs[0] == csvs[1]);
}

TEST_CASE("without conditions no conditions.csv is written and the summary has none") {
    test::TempDir dir;
    json c = config_with_conditions();
    c["evaluation"].erase("conditions");
    c["variants"][1].erase("evaluation");
    const auto file = test::write_json(dir / "exp.json", c);
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    const auto config = experiment::load_experiment(file, registry);
    experiment::RunOptions options;
    options.out_dir = dir / "out";
    const auto result = experiment::run_experiment(config, registry, options);
    CHECK_FALSE(std::filesystem::exists(options.out_dir / "conditions.csv"));
    CHECK_FALSE(result.summary["variants"][0].contains("conditions"));
    CHECK_THAT(experiment::format_summary(result.summary), !Catch::Contains("test conditions"));
}

TEST_CASE("conditions are evaluated in their own world (real simworld)") {
    // A world identical to the training one gives the training numbers
    // (re-evaluated in a fresh environment); a 1-step cap must show in the
    // mean steps, so the test world is really used.
    test::TempDir dir;
    const json config = {
        {"environment", {{"plugin", "simworld"}}},
        {"q_function", {{"plugin", "nearest"}}},
        {"arbitration", {{"policy", "induction"}}},
        {"learner", {{"episodes", 6}, {"max_steps", 30}}},
        {"evaluation",
         {{"test_starts", 8},
          {"conditions",
           {{{"name", "same world"}, {"params", json::object()}},
            {{"name", "one step"}, {"params", {{"max_steps", 1}}}}}}}},
        {"seeds", {1, 2}}};
    const auto file = test::write_json(dir / "exp.json", config);
    PluginRegistry registry;
    const auto c = experiment::load_experiment(file, registry);
    experiment::RunOptions options;
    options.out_dir = dir / "out";
    const auto result = experiment::run_experiment(c, registry, options);
    for (const auto& run : result.runs) {
        REQUIRE(run.conditions.size() == 3);
        CHECK(run.conditions[1].test_success == run.conditions[0].test_success);
        CHECK(run.conditions[1].test_mean_steps == run.conditions[0].test_mean_steps);
        CHECK(run.conditions[0].test_mean_steps > 1.0);
        CHECK(run.conditions[2].test_mean_steps <= 1.0);
    }
}

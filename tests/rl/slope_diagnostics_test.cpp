// Slope diagnostics and the oracle through `ebnn run`'s runner, on simworld
// (the one shipped environment with true derivatives): the files in the run
// folder, and the refusal of an environment without derivatives.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

json small_config(json diagnostics) {
    return {{"environment", {{"plugin", "simworld"}}},
            {"domain_theory",
             {{"plugin", "mlp"},
              {"params", {{"hidden", {5}}, {"epochs", 20}}},
              {"examples_per_action", 20},
              {"test_examples_per_action", 20}}},
            {"q_function", {{"plugin", "nearest"}}},
            {"learner", {{"episodes", 4}, {"max_steps", 20}}},
            {"evaluation", {{"test_starts", 2}}},
            {"diagnostics", std::move(diagnostics)},
            {"seeds", {1}},
            {"threads", 1},
            {"variants",
             {{{"name", "lob"}},
              {{"name", "oracle"}, {"arbitration", {{"policy", "oracle"}, {"slope_error_max", 3.0}}}},
              {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}}}};
}

std::string read_text(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("slope diagnostics: per-example slopes and correlations in the run folder") {
    test::TempDir dir;
    PluginRegistry registry;
    const auto file = test::write_json(dir / "diag.json", small_config({{"slopes", true}, {"every", 2}}));
    experiment::RunOptions options;
    options.out_dir = dir / "run";
    const auto result = experiment::run_experiment(experiment::load_experiment(file, registry), registry, options);
    const auto runs = dir.path() / "run" / "runs";
    for (const std::string unit : {"lob-seed1", "oracle-seed1"}) {
        const std::string csv = read_text(runs / (unit + "-slopes.csv"));
        CHECK(csv.starts_with("replay,episode,step,action,delta,alpha,slope_error,true_slope_norm,g0,g1,g2,g3,"
                              "true_g0,true_g1,true_g2,true_g3\n"));
        CHECK(csv.find("\n2,") != std::string::npos);  // the replays after episodes 2 and 4
        CHECK(csv.find("\n4,") != std::string::npos);
        CHECK(csv.find("\n1,") == std::string::npos);
        const json c = json::parse(read_text(runs / (unit + "-slope-correlation.json")));
        CHECK(c["examples"].get<int>() > 0);
    }
    CHECK_FALSE(std::filesystem::exists(runs / "induction-seed1-slopes.csv"));  // no slopes without a theory
    const std::string summary = read_text(dir.path() / "run" / "slope-correlation.csv");
    CHECK(summary.starts_with("variant,units,examples,spearman_mean,"));
    CHECK(summary.find("\n\"lob\",") != std::string::npos);
    CHECK(summary.find("\n\"oracle\",") != std::string::npos);
    CHECK(summary.find("induction") == std::string::npos);
}

TEST_CASE("slope diagnostics are off by default: no slope files") {
    test::TempDir dir;
    PluginRegistry registry;
    json config = small_config(json::object());
    config["variants"].erase(1);  // no oracle
    const auto file = test::write_json(dir / "plain.json", config);
    experiment::RunOptions options;
    options.out_dir = dir / "run";
    experiment::run_experiment(experiment::load_experiment(file, registry), registry, options);
    CHECK_FALSE(std::filesystem::exists(dir.path() / "run" / "runs" / "lob-seed1-slopes.csv"));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "run" / "slope-correlation.csv"));
}

TEST_CASE("the oracle and slope diagnostics are refused for an environment without true derivatives") {
    test::TempDir dir;
    PluginRegistry registry;
    json config = small_config({{"slopes", true}});
    config["environment"] = {{"plugin", "xavier"}};
    auto file = test::write_json(dir / "xavier.json", config);
    CHECK_THROWS_WITH(experiment::load_experiment(file, registry),
                      Catch::Matchers::Contains("/diagnostics/slopes: environment 'xavier' offers no true "
                                                "transition derivatives"));
    config["diagnostics"] = json::object();
    file = test::write_json(dir / "xavier-oracle.json", config);
    CHECK_THROWS_WITH(experiment::load_experiment(file, registry),
                      Catch::Matchers::Contains("/variants/1/arbitration/policy: environment 'xavier' offers no "
                                                "true transition derivatives"));
}

// The shipped best-tuned induction baseline (examples/paper/configs/
// fig13-tuned-baseline.json) keeps what it was tuned for: it takes off where
// the paper-style induction does not. Both induction variants of the shipped
// config, 30 episodes, 30 seeds used neither for tuning (1-30) nor for the
// report (31-60). Measured (never take off within 30 episodes, of 30 runs,
// paper-style vs tuned): seeds 101-130 4 vs 0, 201-230 9 vs 0, 301-330 8 vs 0,
// 401-430 4 vs 0, 501-530 5 vs 0. Over 30 episodes the mean test success is
// not reliably higher (the tuned schedule explores at random first), so it is
// not asserted here; over 100 episodes it is (examples/paper/README.md).
#include <catch2/catch.hpp>

#include <fstream>

#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"
#include "summary_entry.hpp"

using namespace ebnn;
using nlohmann::json;

TEST_CASE("the shipped tuned induction baseline takes off where the paper-style induction does not") {
    json config;
    std::ifstream(std::filesystem::path(EBNN_SOURCE_DIR) / "examples/paper/configs/fig13-tuned-baseline.json") >> config;
    json inductions = json::array();
    for (const auto& v : config["variants"])
        if (v["name"] == "induction" || v["name"] == "induction (tuned)") inductions.push_back(v);
    REQUIRE(inductions.size() == 2);
    config["variants"] = inductions;
    config["learner"]["episodes"] = 30;
    std::vector<std::uint64_t> seeds;
    for (std::uint64_t s = 101; s <= 130; ++s) seeds.push_back(s);
    config["seeds"] = seeds;
    config["threads"] = 2;
    test::TempDir dir;
    PluginRegistry registry;
    const auto plan = experiment::load_experiment(test::write_json(dir / "baseline.json", config), registry);
    const auto result = experiment::run_experiment(plan, registry, {});
    const json& paper = test::summary_entry(result.summary, "induction")["statistics"];
    const json& tuned = test::summary_entry(result.summary, "induction (tuned)")["statistics"];
    const int paper_grounded = paper["never_take_off"], tuned_grounded = tuned["never_take_off"];
    WARN("never take off in 30 episodes, of 30 runs: paper-style " << paper_grounded << ", tuned " << tuned_grounded);
    CHECK(tuned_grounded <= 1);
    CHECK(paper_grounded >= tuned_grounded + 3);
}

// The shipped best-tuned induction baseline (the variant "induction (tuned)"
// of examples/paper/configs/fig13.json, fig15.json and fig17.json: the
// paper's induction with the nearest plugin's optimistic prior) keeps what it
// was tuned for. Both induction variants of
// the shipped config, 30 episodes, 30 seeds used neither for tuning (1-30)
// nor for the report (31-60), paired. Measured (mean test success over the
// 30 episodes, paper-style minus tuned [95% interval]; never take off,
// paper-style vs tuned, of 30): seeds 101-130 -0.212 [-0.301, -0.124], 4 vs 0;
// 201-230 -0.201 [-0.290, -0.114], 9 vs 0; 301-330 -0.192 [-0.301, -0.077],
// 8 vs 0; 401-430 -0.132 [-0.220, -0.048], 4 vs 0; 501-530 -0.186
// [-0.282, -0.090], 5 vs 0.
#include <catch2/catch.hpp>

#include <fstream>

#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"
#include "summary_entry.hpp"

using namespace ebnn;
using nlohmann::json;

TEST_CASE("the shipped tuned induction baseline takes off where the paper-style induction does not, and learns faster") {
    json config;
    std::ifstream(std::filesystem::path(EBNN_SOURCE_DIR) / "examples/paper/configs/fig13.json") >> config;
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
    config["summary"]["baseline"] = "induction (tuned)";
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
    // Paper-style minus tuned.
    const json& diff = test::summary_entry(result.summary, "induction")["paired_vs_baseline"]["mean_test_success"];
    WARN("mean test success, paper-style - tuned: " << diff["difference"] << " " << diff["ci95"]);
    CHECK(diff["difference"].get<double>() < -0.08);
    CHECK(diff["ci95"][1].get<double>() < 0.0);
}

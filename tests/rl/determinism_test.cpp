// Same seed, same results, whatever the thread count.
#include <catch2/catch.hpp>

#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

std::vector<std::string> run_csvs(const std::filesystem::path& file, const std::filesystem::path& out, int threads) {
    std::vector<std::filesystem::path> dirs{EBNN_TEST_PLUGIN_DIR};
    PluginRegistry registry(dirs);
    const auto config = experiment::load_experiment(file, registry);
    experiment::RunOptions options;
    options.out_dir = out;
    options.threads = threads;
    const auto result = experiment::run_experiment(config, registry, options);
    std::vector<std::string> csvs;
    for (const auto& run : result.runs) csvs.push_back(run.variant + "/" + std::to_string(run.seed) + "\n" +
                                                       experiment::episodes_csv(run, false));
    return csvs;
}

}  // namespace

TEST_CASE("runs give identical per-episode results with 1 and 2 threads") {
    test::TempDir dir;
    const json config = {
        {"environment", {{"plugin", "toy-env"}}},
        {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}, {"test_examples_per_action", 20}}},
        {"q_function", {{"plugin", "toy-linear"}}},
        {"learner", {{"episodes", 6}, {"max_steps", 8}, {"exploration", {{"epsilon", 0.5}}}}},
        {"seeds", {3, 4, 5}},
        {"variants", {{{"name", "ebnn"}}, {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}}}};
    const auto file = test::write_json(dir / "det.json", config);
    const auto one = run_csvs(file, dir / "one", 1);
    const auto two = run_csvs(file, dir / "two", 2);
    REQUIRE(one.size() == 6);
    CHECK(one == two);
    // Different seeds do differ (the comparison is not vacuous).
    CHECK(one[0].substr(one[0].find('\n')) != one[1].substr(one[1].find('\n')));
    for (const char* name : {"config.resolved.json", "versions.json", "seeds.json", "episodes.csv", "summary.json",
                             "runs/ebnn-seed3.csv", "runs/induction-seed5.csv"})
        CHECK(std::filesystem::exists(dir / "two" / name));
}

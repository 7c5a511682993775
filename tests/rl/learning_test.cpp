// EBNN learns faster than inductive Q-learning when its domain theory is
// good (paper Fig. 13), for both Q approximators: the real simworld, mlp and
// nearest plugins. Seeded and deterministic; the margin is on the mean test
// success over the first episodes, averaged over several seeds.
#include <catch2/catch.hpp>

#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

constexpr int kEpisodes = 30;
const std::vector<std::uint64_t> kSeeds{1, 2, 3, 4, 5, 6};

// Every run trains its own domain theory (from its seed's stream), as
// `ebnn run` does; they are cached under one folder, so the tests below train
// each only once.
const std::filesystem::path& root() {
    static test::TempDir dir;
    return dir.path();
}

// Mean test success over all episodes and seeds, per variant name.
std::map<std::string, double> compare(const json& q_function, double delta_max, double slope_clip,
                                      PluginRegistry& registry, int threads = 2) {
    static int count = 0;
    const auto out = root() / ("experiment-" + std::to_string(count++));
    std::filesystem::create_directories(out);
    const json config = {
        {"environment", {{"plugin", "simworld"}}},
        {"domain_theory",
         {{"plugin", "mlp"},
          {"params", {{"hidden", {15}}, {"epochs", 200}, {"patience", 30}}},
          {"examples_per_action", 2048},
          {"test_examples_per_action", 500}}},
        {"q_function", q_function},
        {"arbitration", {{"policy", "lob*"}, {"delta_max", delta_max}}},
        {"learner", {{"episodes", kEpisodes}, {"slope_clip", slope_clip}}},
        {"seeds", kSeeds},
        {"threads", threads},
        {"variants", {{{"name", "ebnn"}}, {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}}}};
    const auto file = test::write_json(out / "learn.json", config);
    const auto parsed = experiment::load_experiment(file, registry);
    experiment::RunOptions options;
    options.out_dir = out / "run";
    const auto result = experiment::run_experiment(parsed, registry, options);
    std::map<std::string, double> mean;
    for (const auto& v : result.summary["variants"]) mean[v["name"]] = v["mean_test_success"].get<double>();
    for (const auto& run : result.runs) CHECK((run.variant == "induction" || run.domain_theory_rms < 0.3));
    return mean;
}

}  // namespace

TEST_CASE("EBNN beats induction over the first episodes with a nearest-neighbour Q") {
    PluginRegistry registry;
    const auto mean = compare({{"plugin", "nearest"}, {"params", {{"neighbors", 3}}}}, 0.05, 1000.0, registry);
    WARN("nearest Q: mean test success over " << kEpisodes << " episodes x " << kSeeds.size()
                                                << " seeds: EBNN " << mean.at("ebnn") << ", induction "
                                                << mean.at("induction"));
    CHECK(mean.at("ebnn") > mean.at("induction") + 0.05);
    // With the real plugins too, the thread count does not change results.
    const auto serial = compare({{"plugin", "nearest"}, {"params", {{"neighbors", 3}}}}, 0.05, 1000.0, registry, 1);
    CHECK(serial == mean);
}

// Backpropagation Q (4-8-1 per action). Each refit starts from the initial
// weights (warm_start false) and runs all its epochs on every example
// (validation_fraction 0): with a held-out split of a few examples the fits
// stopped after `patience` epochs and restored epoch-1 weights, so the Q nets
// barely learned (EBNN 0.10 vs induction 0.24). The target slopes are mostly
// at the clip (2-3 Q/100 per observation unit, steeper than |Q| <= 1 allows
// over the unit range), so slope_clip 50 and delta_max 0.03 keep the slope
// term to the examples the domain theory explains well. Measured with these
// settings (mean test success, 30 episodes), EBNN vs induction: seeds 1-6
// 0.34 vs 0.27, 7-12 0.28 vs 0.19, 13-18 0.38 vs 0.27, 19-24 0.27 vs 0.19.
TEST_CASE("EBNN beats induction over the first episodes with an mlp Q") {
    PluginRegistry registry;
    const json q = {{"plugin", "mlp"},
                    {"params",
                     {{"hidden", {8}},
                      {"epochs", 200},
                      {"validation_fraction", 0},
                      {"warm_start", false},
                      {"scale_outputs", false}}}};
    const auto mean = compare(q, 0.03, 50.0, registry);
    WARN("mlp Q: mean test success over " << kEpisodes << " episodes x " << kSeeds.size()
                                            << " seeds: EBNN " << mean.at("ebnn") << ", induction "
                                            << mean.at("induction"));
    CHECK(mean.at("ebnn") > mean.at("induction") + 0.05);
}

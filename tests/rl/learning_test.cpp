// EBNN learns faster than inductive Q-learning when its domain theory is
// good (paper Fig. 13), for both Q approximators: the real simworld, mlp and
// nearest plugins. Seeded and deterministic; the margin is on the mean test
// success over the first episodes, averaged over several seeds.
#include <catch2/catch.hpp>

#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

constexpr int kEpisodes = 25;
const std::vector<std::uint64_t> kSeeds{1, 2, 3, 4, 5, 6};

// One domain theory shared by every run (trained once per test process).
const std::filesystem::path& shared_domain_theory(PluginRegistry& registry) {
    static test::TempDir dir;
    static const bool trained = [&] {
        experiment::DomainTheorySettings s;
        s.env_plugin = "simworld";
        s.env_params = registry.resolve_params("simworld", json::object());
        s.plugin = "mlp";
        s.params = registry.resolve_params("mlp", {{"hidden", {15}}, {"epochs", 200}, {"patience", 30}});
        s.examples_per_action = 2048;
        s.test_examples_per_action = 500;
        s.seed = 2024;
        const auto dt = experiment::train_domain_theory(s, registry, dir / "dt");
        INFO("domain theory test RMS " << dt.test_rms);
        CHECK(dt.test_rms < 0.3);
        return true;
    }();
    (void)trained;
    static const auto path = dir / "dt";
    return path;
}

// Mean test success over all episodes and seeds, per variant name.
std::map<std::string, double> compare(const json& q_function, double delta_max, double slope_clip,
                                      PluginRegistry& registry, int threads = 2) {
    test::TempDir out;
    const json config = {
        {"environment", {{"plugin", "simworld"}}},
        {"domain_theory", {{"path", shared_domain_theory(registry).string()}}},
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

TEST_CASE("EBNN beats induction over the first episodes with an mlp Q") {
    PluginRegistry registry;
    // Unscaled outputs: with standardised outputs the slope term's weight
    // depends on the spread of the current targets, not on alpha alone.
    const json q = {{"plugin", "mlp"},
                    {"params", {{"hidden", {8}}, {"epochs", 100}, {"patience", 20}, {"scale_outputs", false}}}};
    const auto mean = compare(q, 0.1, 300.0, registry);
    WARN("mlp Q: mean test success over " << kEpisodes << " episodes x " << kSeeds.size()
                                            << " seeds: EBNN " << mean.at("ebnn") << ", induction "
                                            << mean.at("induction"));
    CHECK(mean.at("ebnn") > mean.at("induction") + 0.05);
}

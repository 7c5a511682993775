// The "summary" block of an experiment config: read with its defaults,
// checked by the schema (range, base config only), and carried into
// config.resolved.json, where the summary reads it.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/summary_settings.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

json config(json summary) {
    json c = {{"environment", {{"plugin", "toy-env"}}},
              {"q_function", {{"plugin", "toy-linear"}}},
              {"arbitration", {{"policy", "induction"}}},
              {"learner", {{"episodes", 2}, {"max_steps", 4}}},
              {"seeds", {1}},
              {"variants", {{{"name", "a"}}, {{"name", "b"}}}}};
    if (!summary.is_null()) c["summary"] = summary;
    return c;
}

experiment::ExperimentPlan load(const json& c) {
    test::TempDir dir;
    PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    return experiment::load_experiment(test::write_json(dir / "exp.json", c), registry);
}

}  // namespace

TEST_CASE("the summary block: defaults, a named baseline, refusals") {
    SECTION("absent: threshold 0.1, the first induction variant") {
        const auto plan = load(config(nullptr));
        const auto s = experiment::read_summary_settings(plan.resolved, plan.variants, plan.label);
        CHECK(s.take_off_threshold == 0.1);
        CHECK(s.baseline.empty());
        CHECK(experiment::baseline_variant(s, plan.variants) == "a");
    }
    SECTION("set") {
        const auto plan = load(config({{"take_off_threshold", 0.25}, {"baseline", "b"}}));
        const auto s = experiment::read_summary_settings(plan.resolved, plan.variants, plan.label);
        CHECK(s.take_off_threshold == 0.25);
        CHECK(experiment::baseline_variant(s, plan.variants) == "b");
    }
    SECTION("a threshold out of [0, 1] is refused by the schema, naming its path") {
        CHECK_THROWS_WITH(load(config({{"take_off_threshold", 1.5}})), Catch::Contains("/summary/take_off_threshold"));
    }
    SECTION("an unknown key is refused") {
        CHECK_THROWS_AS(load(config({{"threshold", 0.2}})), ConfigError);
    }
    SECTION("a variant cannot set it") {
        json c = config(nullptr);
        c["variants"][1]["summary"] = {{"baseline", "a"}};
        CHECK_THROWS_AS(load(c), ConfigError);
    }
}

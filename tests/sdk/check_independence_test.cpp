// Each check of a checker tests the same thing whichever checks run before
// it: run alone (ConformanceOptions::only), it gives the verdict and the
// detail of the full run, for every defect of the test plugins. Details are
// compared where two full runs agree on them: the race checks count calls,
// and a plugin that fits differently every time ("nondeterministic")
// measures rounding errors that vary in their last digits.
#include <algorithm>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "ebnn/conformance.hpp"
#include "ebnn/environment_conformance.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

namespace {

// Three runs per check and defect: shorter races than the default (they
// still catch the planted races: the approximator's runs until enough calls
// were overtaken, the environments' until every episode ran twice).
constexpr double kRaceSeconds = 0.1;

const std::vector<std::string> kRaceChecks = {"thread safety", "thread independence"};

bool is_race_check(const std::string& name) {
    return std::find(kRaceChecks.begin(), kRaceChecks.end(), name) != kRaceChecks.end();
}

/// For each defect of test plugin `plugin`: every check of `names` run alone
/// by `checker` (check_approximator_plugin or check_environment_plugin)
/// gives the verdict, and where stable the detail, of the full run.
template <class Options>
void require_each_alone_as_in_full_run(
    const std::string& plugin, const std::vector<std::string>& defects, const std::vector<std::string>& names,
    ebnn::ConformanceReport (*checker)(ebnn::PluginRegistry&, const std::string&, const Options&)) {
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    for (const auto& defect : defects) {
        INFO("defect " << defect);
        Options options;
        options.params = {{"defect", defect}};
        options.race_seconds = kRaceSeconds;
        const auto full = checker(registry, plugin, options), again = checker(registry, plugin, options);
        REQUIRE(full.checks.size() == names.size());
        for (const auto& name : names) {
            Options one = options;
            one.only = {name};
            const ebnn::ConformanceReport alone = checker(registry, plugin, one);
            INFO("check '" << name << "' alone:\n" << alone.format() << "in the full run:\n" << full.format());
            REQUIRE(alone.checks.size() == 1);
            CHECK(alone.checks[0].name == name);
            CHECK(alone.checks[0].passed == full.at(name).passed);
            const bool stable = !is_race_check(name) && full.at(name).detail == again.at(name).detail;
            if (stable) CHECK(alone.checks[0].detail == full.at(name).detail);
        }
    }
}

}  // namespace

TEST_CASE("an approximator check run alone gives the verdict of the full run", "[sdk][independence]") {
    // Every defect of sdk-faulty (faulty.schema.json), and none.
    require_each_alone_as_in_full_run<ebnn::ConformanceOptions>(
        "sdk-faulty",
        {"none", "vjp", "jacobian", "batch", "batch_stride", "predict_and_vjp", "nondeterministic", "no_fit",
         "slopes_ignored", "save_inexact", "load_not_strong", "load_trailing", "accepts_nan", "accepts_wrong_size",
         "thread_dependent", "vjp_allocates", "vjp_race", "refit_state", "nan_q"},
        ebnn::conformance_check_names(), &ebnn::check_approximator_plugin);
}

TEST_CASE("an environment check run alone gives the verdict of the full run", "[sdk][env][independence]") {
    // Every defect of sdk-faulty-env (faulty_env.schema.json), and none.
    require_each_alone_as_in_full_run<ebnn::EnvironmentConformanceOptions>(
        "sdk-faulty-env",
        {"none", "no_actions", "reset_ignores_seed", "reset_nondeterministic", "observation_size", "observation_nan",
         "accepts_bad_action", "both_flags", "ignores_cap", "step_after_end", "thread_race"},
        ebnn::environment_check_names(), &ebnn::check_environment_plugin);
}

TEST_CASE("a selection runs its checks in the table's order, an unknown name is one error", "[sdk][independence]") {
    using Catch::Matchers::Contains;
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    ebnn::ConformanceOptions options;
    options.only = {"trailing bytes refused", "metadata"};
    const auto report = ebnn::check_approximator_plugin(registry, "sdk-faulty", options);
    REQUIRE(report.checks.size() == 2);
    CHECK(report.checks[0].name == "metadata");
    CHECK(report.checks[1].name == "trailing bytes refused");
    CHECK(report.passed());

    options.only = {"no such check"};
    CHECK_THROWS_AS(ebnn::check_approximator_plugin(registry, "sdk-faulty", options), ebnn::ConfigError);
    CHECK_THROWS_WITH(ebnn::check_approximator_plugin(registry, "sdk-faulty", options),
                      Contains("no such check") && Contains("thread safety"));
    ebnn::EnvironmentConformanceOptions env_options;
    env_options.only = {"thread safety"};  // an approximator check
    CHECK_THROWS_AS(ebnn::check_environment_plugin(registry, "sdk-faulty-env", env_options), ebnn::ConfigError);
}

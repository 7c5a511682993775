// The environment checker must pass a correct environment, fail each
// deliberately broken one on its own check, and pass the shipped environments.
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "ebnn/environment_conformance.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

namespace {

ebnn::ConformanceReport check_env(const std::string& plugin,
                                  const nlohmann::json& params = nlohmann::json::object()) {
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    ebnn::EnvironmentConformanceOptions options;
    options.params = params;
    return ebnn::check_environment_plugin(registry, plugin, options);
}

std::vector<std::string> shipped_environments() {
    std::vector<std::string> names;
    std::stringstream ss(EBNN_SDK_SHIPPED_ENVIRONMENTS);
    for (std::string name; std::getline(ss, name, ',');)
        if (!name.empty()) names.push_back(name);
    return names;
}

}  // namespace

TEST_CASE("environment checker: a correct environment passes every check", "[sdk][env]") {
    const auto report = check_env("sdk-faulty-env");
    INFO(report.format());
    CHECK(report.passed());
    REQUIRE(report.checks.size() == ebnn::environment_check_names().size());
    for (std::size_t i = 0; i < report.checks.size(); ++i)
        CHECK(report.checks[i].name == ebnn::environment_check_names()[i]);
    CHECK(report.resolved_name == "sdk-faulty-env");
}

TEST_CASE("environment checker: each broken contract fails its own check", "[sdk][env]") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"no_actions", "construction"},
        {"reset_nondeterministic", "reset determinism"},
        {"reset_ignores_seed", "reset seed sensitivity"},
        {"observation_size", "observations"},
        {"observation_nan", "observations"},
        {"accepts_bad_action", "invalid actions refused"},
        {"both_flags", "terminated/truncated semantics"},
        {"ignores_cap", "step cap"},
        {"step_after_end", "step after the end"},
        {"thread_race", "thread independence"},
    };
    for (const auto& [defect, failing] : cases) {
        const auto report = check_env("sdk-faulty-env", {{"defect", defect}});
        INFO("defect " << defect << "\n" << report.format());
        CHECK_FALSE(report.at(failing).passed);
        CHECK(report.at("metadata").passed);
        if (defect == "no_actions") continue;  // every later check needs an environment
        CHECK(report.at("construction").passed);
        // Only its own check fails; a non-deterministic reset also makes the
        // threaded episodes differ from the sequential ones.
        CHECK(report.failures() == (defect == "reset_nondeterministic" ? 2 : 1));
    }
}

TEST_CASE("environment checker: a planted race between objects is caught every time", "[sdk][env][race]") {
    for (int run = 0; run < 20; ++run) {
        ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
        ebnn::EnvironmentConformanceOptions options;
        options.params = {{"defect", "thread_race"}};
        options.seed = 500 + static_cast<std::uint64_t>(run);
        const auto report = ebnn::check_environment_plugin(registry, "sdk-faulty-env", options);
        INFO("run " << run << ": " << report.at("thread independence").detail);
        CHECK_FALSE(report.at("thread independence").passed);
    }
}

TEST_CASE("environment checker: a loose schema and a default the schema refuses fail", "[sdk][env]") {
    const auto loose = check_env("sdk-loose-env");
    INFO(loose.format());
    CHECK_FALSE(loose.at("parameter schema").passed);
    CHECK_FALSE(loose.at("bad parameters refused").passed);
    CHECK(loose.at("step cap").passed);

    const auto bad = check_env("sdk-bad-default-env");
    INFO(bad.format());
    CHECK_FALSE(bad.at("defaults validate").passed);
    CHECK(bad.at("defaults validate").detail.find("max_steps") != std::string::npos);
    CHECK(bad.at("parameter schema").passed);
}

TEST_CASE("environment checker: wrong kind, missing plugin and bad params are one error", "[sdk][env]") {
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(check_env("sdk-faulty"), Contains("is an approximator plugin, not an environment"));
    CHECK_THROWS_AS(check_env("sdk-no-such-env"), ebnn::PluginError);
    CHECK_THROWS_AS(check_env("sdk-faulty-env", {{"length", "long"}}), ebnn::ConfigError);
}

TEST_CASE("environment checker: the shipped environments conform", "[sdk][env][shipped]") {
    const auto names = shipped_environments();
    if (names.empty()) WARN("no shipped environment plugins in this build");
    for (const auto& name : names) {
        ebnn::PluginRegistry registry;
        const auto report = ebnn::check_environment_plugin(registry, name);
        INFO(report.format());
        CHECK(report.passed());
    }
}

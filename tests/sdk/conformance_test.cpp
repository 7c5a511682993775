// The conformance checker must pass a correct plugin, fail each deliberately
// broken one on the right check, and pass the shipped approximators.
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "ebnn/conformance.hpp"
#include "ebnn/error.hpp"
#include "ebnn/heap_counter.hpp"
#include "ebnn/registry.hpp"

namespace {

ebnn::ConformanceReport check(const std::string& plugin, const nlohmann::json& params = nlohmann::json::object()) {
    ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
    ebnn::ConformanceOptions options;
    options.params = params;
    return ebnn::check_approximator_plugin(registry, plugin, options);
}

std::vector<std::string> shipped_approximators() {
    std::vector<std::string> names;
    std::stringstream ss(EBNN_SDK_SHIPPED_APPROXIMATORS);
    for (std::string name; std::getline(ss, name, ',');)
        if (!name.empty()) names.push_back(name);
    return names;
}

}  // namespace

TEST_CASE("a correct plugin passes every check", "[sdk]") {
    const auto report = check("sdk-faulty");
    INFO(report.format());
    CHECK(report.passed());
    CHECK(report.checks.size() == ebnn::conformance_check_names().size());
    for (std::size_t i = 0; i < report.checks.size(); ++i) CHECK(report.checks[i].name == ebnn::conformance_check_names()[i]);
    CHECK(report.resolved_name == "sdk-faulty");
    CHECK(report.format().find("CONFORMS") != std::string::npos);
}

TEST_CASE("each broken contract fails its own check", "[sdk]") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"vjp", "vjp vs jacobian"},
        {"jacobian", "jacobian vs finite differences"},
        {"batch", "predict_batch vs predict_one"},
        {"batch_stride", "predict_batch vs predict_one"},
        {"vjp_batch_inexact", "batched derivatives vs per example"},
        {"jacobian_batch", "batched derivatives vs per example"},
        {"predict_and_vjp", "predict_and_vjp vs parts"},
        {"nondeterministic", "fit determinism"},
        {"no_fit", "value fit"},
        {"slopes_ignored", "slope fit"},
        {"save_inexact", "save/load round trip"},
        {"load_not_strong", "truncated payload refused"},
        {"load_trailing", "trailing bytes refused"},
        {"accepts_nan", "NaN in training data refused"},
        {"accepts_wrong_size", "wrong-sized data refused"},
        {"thread_dependent", "thread safety"},
        {"vjp_allocates", "no allocation in const methods"},
        {"refit_state", "refit after load"},
        {"vjp_race", "thread safety"},
    };
    for (const auto& [defect, failing] : cases) {
        const auto report = check("sdk-faulty", {{"defect", defect}});
        INFO("defect " << defect << "\n" << report.format());
        CHECK_FALSE(report.passed());
        CHECK_FALSE(report.at(failing).passed);
        // The basics are unaffected, so the failure is attributed correctly.
        CHECK(report.at("metadata").passed);
        CHECK(report.at("construction").passed);
        // The new checks' defects break nothing else.
        if (defect == "vjp_allocates" || defect == "refit_state" || defect == "vjp_race" ||
            defect == "vjp_batch_inexact" || defect == "jacobian_batch")
            CHECK(report.failures() == 1);
    }
}

TEST_CASE("the allocation check measures in this program", "[sdk]") {
    REQUIRE(ebnn::heap_allocation_counter() != nullptr);  // heap_counter.cpp is linked in
    const auto report = check("sdk-faulty", {{"defect", "vjp_allocates"}});
    const auto& result = report.at("no allocation in const methods");
    INFO(result.detail);
    CHECK(result.detail.find("vjp (") != std::string::npos);  // names the method
    CHECK(result.detail.find("predict_batch") == std::string::npos);
}

TEST_CASE("a planted race in shared scratch memory is caught every time", "[sdk][race]") {
    // The check used to catch this only in some runs; 20 runs in a row now.
    for (int run = 0; run < 20; ++run) {
        ebnn::PluginRegistry registry({EBNN_TEST_PLUGIN_DIR});
        ebnn::ConformanceOptions options;
        options.params = {{"defect", "vjp_race"}};
        options.seed = 1000 + static_cast<std::uint64_t>(run);
        const auto report = ebnn::check_approximator_plugin(registry, "sdk-faulty", options);
        INFO("run " << run << ": " << report.at("thread safety").detail);
        CHECK_FALSE(report.at("thread safety").passed);
    }
}

TEST_CASE("a schema that accepts unknown keys fails", "[sdk]") {
    const auto report = check("sdk-loose");
    INFO(report.format());
    CHECK_FALSE(report.at("parameter schema").passed);
    CHECK_FALSE(report.at("bad parameters refused").passed);
    CHECK(report.at("jacobian vs finite differences").passed);
}

TEST_CASE("a missing plugin, another kind of plugin and invalid params are one error, not a report", "[sdk]") {
    using Catch::Matchers::Contains;
    CHECK_THROWS_AS(check("sdk-no-such-plugin"), ebnn::PluginError);
    CHECK_THROWS_WITH(check("sdk-no-such-plugin"), Contains("sdk-no-such-plugin"));
    try {
        check("sdk-faulty", {{"ridge", -1}});
        FAIL("invalid params accepted");
    } catch (const ebnn::ConfigError& e) {
        CHECK_THAT(e.what(), Contains("--params") && Contains("ridge"));
    }
    CHECK_THROWS_WITH(check("sdk-faulty-env"), Contains("is an environment plugin, not an approximator"));
}

TEST_CASE("the checker accepts a path to the .so", "[sdk]") {
    const auto report = check(std::string(EBNN_TEST_PLUGIN_DIR) + "/ebnn-sdk-faulty.so");
    INFO(report.format());
    CHECK(report.passed());
    CHECK(report.resolved_name == "sdk-faulty");
}

TEST_CASE("the shipped approximator plugins conform", "[sdk][shipped]") {
    const auto names = shipped_approximators();
    if (names.empty()) WARN("no shipped approximator plugins in this build");
    for (const auto& name : names) {
        ebnn::PluginRegistry registry;
        const auto report = ebnn::check_approximator_plugin(registry, name);
        INFO(report.format());
        CHECK(report.passed());
    }
}

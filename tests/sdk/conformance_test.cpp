// The conformance checker must pass a correct plugin, fail each deliberately
// broken one on the right check, and pass the shipped approximators.
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "ebnn/conformance.hpp"
#include "ebnn/error.hpp"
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
    };
    for (const auto& [defect, failing] : cases) {
        const auto report = check("sdk-faulty", {{"defect", defect}});
        INFO("defect " << defect << "\n" << report.format());
        CHECK_FALSE(report.passed());
        CHECK_FALSE(report.at(failing).passed);
        // The basics are unaffected, so the failure is attributed correctly.
        CHECK(report.at("metadata").passed);
        CHECK(report.at("construction").passed);
    }
}

TEST_CASE("a schema that accepts unknown keys fails", "[sdk]") {
    const auto report = check("sdk-loose");
    INFO(report.format());
    CHECK_FALSE(report.at("parameter schema").passed);
    CHECK_FALSE(report.at("bad parameters refused").passed);
    CHECK(report.at("jacobian vs finite differences").passed);
}

TEST_CASE("a missing plugin and invalid params are reported, not thrown", "[sdk]") {
    const auto missing = check("sdk-no-such-plugin");
    CHECK_FALSE(missing.passed());
    CHECK_FALSE(missing.at("metadata").passed);
    CHECK(missing.at("metadata").detail.find("no plugin named") != std::string::npos);
    CHECK_FALSE(missing.at("value fit").passed);

    const auto bad = check("sdk-faulty", {{"ridge", -1}});
    CHECK_FALSE(bad.at("defaults validate").passed);
    CHECK(bad.at("defaults validate").detail.find("ridge") != std::string::npos);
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

// The conformance checks every approximator plugin must pass (the same code
// as `ebnn check-plugin mlp`), with the default parameters and a variant.
#include <catch2/catch.hpp>

#include "ebnn/conformance.hpp"
#include "mlp_helpers.hpp"

using namespace mlp_test;

TEST_CASE("mlp: passes the approximator conformance checks") {
    for (const nlohmann::json& params :
         {nlohmann::json::object(),
          nlohmann::json{{"hidden", {6, 5}}, {"hidden_activation", "tanh"}, {"optimizer", "sgd"},
                         {"learning_rate", 0.05}}}) {
        ebnn::ConformanceOptions options;
        options.params = params;
        const auto report = ebnn::check_approximator_plugin(registry(), "mlp", options);
        INFO(report.format());
        CHECK(report.passed());
    }
}

// Parameter blocks: schema defaults, and errors naming the JSON path.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "mlp_helpers.hpp"

using namespace mlp_test;
using Catch::Matchers::Contains;

TEST_CASE("mlp: the registry fills every default from the schema") {
    const auto& info = registry().info("mlp");
    CHECK(info.kind == ebnn::PluginKind::approximator);
    const auto resolved = registry().resolve_params("mlp", nlohmann::json::object());
    CHECK(resolved.at("hidden") == nlohmann::json::array({8}));
    CHECK(resolved.at("optimizer") == "adam");
    for (const auto& [key, property] : info.parameter_schema.at("properties").items()) {
        CAPTURE(key);
        CHECK(property.contains("description"));
        CHECK(property.contains("default"));
        CHECK(resolved.contains(key));
    }
    auto model = make(46, 1, nlohmann::json::object());
    CHECK(model->supports_slopes());
    CHECK(model->input_dim() == 46);
}

TEST_CASE("mlp: bad parameters are refused with ConfigError naming the JSON path") {
    auto refuse = [](const nlohmann::json& params, const std::string& path) {
        CAPTURE(params.dump(), path);
        CHECK_THROWS_AS(make(2, 1, params), ebnn::ConfigError);
        CHECK_THROWS_WITH(make(2, 1, params), Contains(path));
    };
    refuse({{"hidden", "8"}}, "/hidden");
    refuse({{"hidden", {4, -1}}}, "/hidden/1");
    refuse({{"hidden", {4, 0}}}, "/hidden/1");
    refuse({{"learning_rate", -0.1}}, "/learning_rate");
    refuse({{"epochs", 2.5}}, "/epochs");
    refuse({{"hidden_activation", "relu"}}, "/hidden_activation");
    refuse({{"validation_fraction", 1.5}}, "/validation_fraction");
    refuse({{"hiden", {4}}}, "hiden");
}

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/version.hpp"

namespace {

std::vector<std::string> shipped() {
    std::vector<std::string> names;
    std::stringstream ss(EBNN_SHIPPED_PLUGINS);
    for (std::string name; std::getline(ss, name, ',');) names.push_back(name);
    return names;
}

}  // namespace

TEST_CASE("every shipped plugin exports exactly the schema shipped beside its sources") {
    ebnn::PluginRegistry registry;
    REQUIRE(!shipped().empty());
    for (const auto& name : shipped()) {
        INFO("plugin " << name);
        const auto& info = registry.info(name);
        CHECK(info.name == name);
        CHECK(info.api_version == ebnn::kPluginApiVersion);
        CHECK(info.file.parent_path() == std::filesystem::path(EBNN_BINARY_DIR) / "plugins");
        const auto source = std::filesystem::path(EBNN_SOURCE_DIR);
        auto file = source / "plugins" / name / (name + ".schema.json");
        if (!std::filesystem::exists(file)) file = source / "environments" / name / (name + ".schema.json");
        REQUIRE(std::filesystem::exists(file));
        CHECK(info.parameter_schema == ebnn::load_json_file(file));
    }
}

TEST_CASE("every shipped plugin reports the version of the code it was built from") {
    // Was "1.0.0" for every plugin whatever changed; now the project version
    // plus git describe of the same tree, as the core reports it.
    ebnn::PluginRegistry registry;
    const std::string core = ebnn::kVersion;
    CHECK(core.starts_with(std::string(EBNN_PROJECT_VERSION)));
    for (const auto& name : shipped()) {
        INFO("plugin " << name);
        CHECK(registry.info(name).version == core);
    }
}

TEST_CASE("every shipped schema is a usable JSON Schema whose defaults validate and that refuses unknown keys") {
    ebnn::PluginRegistry registry;
    for (const auto& name : shipped()) {
        INFO("plugin " << name);
        const auto& schema = registry.info(name).parameter_schema;
        CHECK_NOTHROW(ebnn::check_schema(schema, name));
        CHECK(schema.value("additionalProperties", true) == false);
        for (const auto& [key, property] : schema["properties"].items()) {
            INFO("property " << key);
            CHECK(property.contains("description"));
        }
        CHECK_NOTHROW(registry.resolve_params(name, nlohmann::json::object()));
        CHECK_THROWS_WITH(registry.resolve_params(name, {{"no_such_key", 1}}),
                          Catch::Matchers::Contains("no_such_key"));
    }
}

TEST_CASE("ebnn plugins lists every shipped plugin") {
    ebnn::PluginRegistry registry;
    const auto found = registry.discover();
    for (const auto& name : shipped()) {
        INFO("plugin " << name);
        CHECK(std::any_of(found.begin(), found.end(), [&](const auto& p) { return p.name == name; }));
    }
}

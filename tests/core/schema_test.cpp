#include <catch2/catch.hpp>

#include <filesystem>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"

using Catch::Matchers::Contains;
using nlohmann::json;

namespace {
const json kSchema = json::parse(R"({
  "type": "object", "additionalProperties": false, "required": ["layers"],
  "properties": {
    "layers": {"type": "array", "items": {"type": "integer", "minimum": 1}},
    "rate": {"type": "number", "default": 0.1},
    "optimizer": {"type": "object", "additionalProperties": false,
                  "properties": {"momentum": {"type": "number", "default": 0.9}}}
  }
})");
}

TEST_CASE("valid documents pass, and defaults are filled recursively") {
    const json doc = {{"layers", {3, 4}}};
    const json full = ebnn::with_defaults(doc, kSchema);
    CHECK(full["rate"] == 0.1);
    CHECK(full["optimizer"]["momentum"] == 0.9);
    CHECK_NOTHROW(ebnn::validate_json(full, kSchema, "cfg"));
    CHECK(ebnn::with_defaults({{"layers", {1}}, {"rate", 0.5}}, kSchema)["rate"] == 0.5);
}

TEST_CASE("violations name the context, the JSON path and what was expected") {
    CHECK_THROWS_WITH(ebnn::validate_json({{"layers", {3, "four"}}}, kSchema, "net.json"),
                      Contains("net.json") && Contains("at /layers/1") && Contains("integer"));
    CHECK_THROWS_WITH(ebnn::validate_json({{"layers", {3}}, {"speed", 1}}, kSchema, "net.json"),
                      Contains("speed"));
    CHECK_THROWS_WITH(ebnn::validate_json({{"layers", {3}}, {"optimizer", {{"momentum", "high"}}}}, kSchema, "n"),
                      Contains("at /optimizer/momentum"));
    CHECK_THROWS_WITH(ebnn::validate_json(json::object(), kSchema, "n"), Contains("layers"));
}

TEST_CASE("bad JSON files name the file") {
    const auto path = std::filesystem::path(EBNN_BINARY_DIR) / "broken.json";
    ebnn::write_file_atomically(path, "{\"a\": [1, 2,}");
    CHECK_THROWS_AS(ebnn::load_json_file(path), ebnn::ConfigError);
    CHECK_THROWS_WITH(ebnn::load_json_file(path), Contains("broken.json"));
    CHECK_THROWS_AS(ebnn::check_schema(json::array(), "s"), ebnn::ConfigError);
}

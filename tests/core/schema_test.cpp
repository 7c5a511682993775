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

TEST_CASE("parse_json builds the same document as nlohmann's parser") {
    const std::string text = R"({"b": [1, -2, 3.5, 18446744073709551615, true, null, "\u00e9x"],
        "a": {"nested": [[], {}, [{"k": "v"}]]}, "": 0})";
    const json ours = ebnn::parse_json(text, "t.json");
    CHECK(ours == json::parse(text));
    CHECK(ours["b"][1].is_number_integer());
    CHECK(ours["b"][3].is_number_unsigned());
    CHECK(ebnn::parse_json("7", "t") == 7);
}

TEST_CASE("a key given twice is refused, naming the key, the object's JSON path and the line") {
    CHECK_THROWS_AS(ebnn::parse_json("{\"learner\": 1,\n \"learner\": 2}", "exp.json"), ebnn::ConfigError);
    CHECK_THROWS_WITH(ebnn::parse_json("{\"learner\": 1,\n \"learner\": 2}", "exp.json"),
                      Contains("exp.json: /: duplicate key \"learner\" at line 2"));
    const std::string nested = "{\"variants\": [\n  {\"name\": \"a\"},\n  {\"name\": \"b\",\n"
                               "   \"q_function\": {\"plugin\": \"mlp\", \"plugin\": \"nearest\"}}]}";
    CHECK_THROWS_WITH(ebnn::parse_json(nested, "exp.json"),
                      Contains("exp.json: /variants/1/q_function: duplicate key \"plugin\" at line 4"));
    CHECK_THROWS_WITH(ebnn::parse_json(R"({"a/b~": {"x": 1, "x": 1}})", "e"), Contains("/a~1b~0: duplicate key"));
    // The same key in different objects is fine.
    CHECK_NOTHROW(ebnn::parse_json(R"({"a": {"name": 1}, "b": {"name": 2}, "name": [{"name": 3}]})", "e"));
}

TEST_CASE("a number out of range and a syntax error name the file and the line") {
    CHECK_THROWS_AS(ebnn::parse_json("{\n  \"episodes\": 1e999\n}", "exp.json"), ebnn::ConfigError);
    CHECK_THROWS_WITH(ebnn::parse_json("{\n  \"episodes\": 1e999\n}", "exp.json"),
                      Contains("exp.json: line 2") && Contains("number out of range: 1e999"));
    CHECK_THROWS_WITH(ebnn::parse_json("{\"x\": -1e400}", "e"), Contains("number out of range: -1e400"));
    CHECK_THROWS_WITH(ebnn::parse_json("{\n\n  \"a\": tru}", "exp.json"),
                      Contains("exp.json: line 3, column ") && Contains("not valid JSON: syntax error"));
    CHECK_THROWS_WITH(ebnn::parse_json("", "empty.json"), Contains("empty.json: line 1") && Contains("not valid JSON"));
}

TEST_CASE("nesting deeper than the limit is refused") {
    const std::size_t deep = ebnn::kMaxJsonDepth + 1;
    CHECK_THROWS_WITH(ebnn::parse_json(std::string(deep, '[') + std::string(deep, ']'), "deep.json"),
                      Contains("deep.json") && Contains("nested deeper than 256 levels"));
    const std::size_t ok = ebnn::kMaxJsonDepth;
    CHECK_NOTHROW(ebnn::parse_json(std::string(ok, '[') + std::string(ok, ']'), "ok.json"));
}

TEST_CASE("JSON files: only regular files up to the JSON size limit") {
    const auto dir = std::filesystem::path(EBNN_BINARY_DIR) / "test-json-files";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto big = dir / "big.json";
    ebnn::write_file_atomically(big, "{}");
    std::filesystem::resize_file(big, ebnn::kMaxJsonFileBytes + 1);  // sparse: refused from its size
    CHECK_THROWS_WITH(ebnn::load_json_file(big), Contains("big.json: too large") && Contains("64 MiB"));
    CHECK_THROWS_WITH(ebnn::load_json_file(dir), Contains("not a regular file (a directory)"));
    ebnn::write_file_atomically(dir / "dup.json", "{\"a\": 1, \"a\": 1}");
    CHECK_THROWS_WITH(ebnn::load_json_file(dir / "dup.json"), Contains("dup.json: /: duplicate key \"a\""));
}

TEST_CASE("a NUL byte is refused, not taken for the end of the input") {
    CHECK_THROWS_WITH(ebnn::parse_json(std::string("{}\n\0garbage", 11), "bin.json"),
                      Contains("bin.json: line 2, column 1: not valid JSON: a NUL byte"));
}

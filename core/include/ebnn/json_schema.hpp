#pragma once
// JSON Schema (draft-07, via valijson) validation with messages that name the
// file, the JSON path and what was expected.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace ebnn {

/// Parse a JSON file; a syntax error names the file and byte position.
nlohmann::json load_json_file(const std::filesystem::path& path);

/// Throws ConfigError if `schema` is not a usable JSON Schema.
void check_schema(const nlohmann::json& schema, const std::string& context);

/// Throws ConfigError listing every violation as "<context>: at <json-pointer>: <reason>".
void validate_json(const nlohmann::json& instance, const nlohmann::json& schema,
                   const std::string& context);

/// A copy of `instance` with the schema's "default"s filled into absent
/// object properties, recursively (through "properties" only).
nlohmann::json with_defaults(const nlohmann::json& instance, const nlohmann::json& schema);

/// The schemas/ folder: $EBNN_SCHEMA_DIR, the source tree's, or the install one.
std::filesystem::path schema_dir();

}  // namespace ebnn

#pragma once
// JSON Schema (draft-07, via valijson) validation with messages that name the
// file, the JSON path and what was expected.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace ebnn {

/// Largest JSON file load_json_file reads (configs, schemas, manifests): 64 MiB.
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{64} << 20;

/// Deepest nesting of arrays and objects parse_json accepts: far beyond any
/// config, well below what the recursive code that walks documents can take.
inline constexpr std::size_t kMaxJsonDepth = 256;

/// Parse JSON text; throws ConfigError naming `source` (a file name, or
/// e.g. "--params") and the line for a syntax error, a number out of range
/// (1e999), a key given twice in one object (with the object's JSON path;
/// nlohmann's parser would keep the last silently) or nesting deeper than
/// kMaxJsonDepth.
nlohmann::json parse_json(std::string_view text, const std::string& source);

/// Parse a JSON file (a regular file of at most kMaxJsonFileBytes, see
/// read_file) as parse_json does; every error names the file.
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

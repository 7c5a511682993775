#include "ebnn/json_schema.hpp"

#include <cstdlib>
#include <fstream>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "paths.hpp"

namespace ebnn {
namespace {

// valijson contexts look like {"<root>", "[q_function]", "[0]"}.
std::string json_pointer(const std::vector<std::string>& context) {
    std::string pointer;
    for (const auto& part : context) {
        if (part == "<root>") continue;
        std::string token = part;
        if (token.size() >= 2 && token.front() == '[' && token.back() == ']')
            token = token.substr(1, token.size() - 2);
        pointer += '/';
        pointer += token;
    }
    return pointer.empty() ? "/" : pointer;
}

// The subschema that governs the instance at `context`, following
// "properties", "items" and "additionalProperties" (enough for our schemas).
const nlohmann::json* subschema_at(const nlohmann::json& schema, const std::vector<std::string>& context) {
    const nlohmann::json* node = &schema;
    for (const auto& part : context) {
        if (part == "<root>") continue;
        const std::string token = part.size() >= 2 ? part.substr(1, part.size() - 2) : part;
        if (!node->is_object()) return nullptr;
        if (node->contains("properties") && (*node)["properties"].contains(token))
            node = &(*node)["properties"][token];
        else if (node->contains("items") && (*node)["items"].is_object())
            node = &(*node)["items"];
        else if (node->contains("additionalProperties") && (*node)["additionalProperties"].is_object())
            node = &(*node)["additionalProperties"];
        else
            return nullptr;
    }
    return node;
}

// "type integer, minimum 1": what the schema wants at one place, briefly.
std::string expectation(const nlohmann::json* sub) {
    if (!sub || !sub->is_object()) return {};
    std::string text;
    for (const char* key : {"type", "enum", "const", "minimum", "exclusiveMinimum", "maximum",
                            "exclusiveMaximum", "minItems", "maxItems", "minLength", "pattern", "required"}) {
        if (!sub->contains(key)) continue;
        if (!text.empty()) text += ", ";
        const auto& value = (*sub)[key];
        text += std::string(key) + " " + (value.is_string() ? value.get<std::string>() : value.dump());
    }
    return text;
}

bool is_strict_prefix(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    return a.size() < b.size() && std::equal(a.begin(), a.end(), b.begin());
}

void parse_schema(const nlohmann::json& schema_json, const std::string& context,
                  valijson::Schema& schema) {
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(schema_json);
    try {
        parser.populateSchema(adapter, schema);
    } catch (const std::exception& e) {
        throw ConfigError(context + ": invalid JSON Schema: " + e.what());
    }
}

}  // namespace

nlohmann::json load_json_file(const std::filesystem::path& path) {
    const std::string text = read_file(path);
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw ConfigError(path.string() + ": not valid JSON: " + e.what());
    }
}

void check_schema(const nlohmann::json& schema, const std::string& context) {
    if (!schema.is_object()) throw ConfigError(context + ": a JSON Schema must be an object");
    valijson::Schema parsed;
    parse_schema(schema, context, parsed);
}

void validate_json(const nlohmann::json& instance, const nlohmann::json& schema_json,
                   const std::string& context) {
    valijson::Schema schema;
    parse_schema(schema_json, context, schema);
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(instance);
    if (validator.validate(schema, target, &results)) return;

    std::vector<valijson::ValidationResults::Error> errors(results.begin(), results.end());
    // Keep the most specific errors: drop summaries of errors reported deeper.
    std::string message = context + ": does not match its schema";
    int shown = 0;
    for (const auto& e : errors) {
        bool summary = false;
        for (const auto& other : errors) summary = summary || is_strict_prefix(e.context, other.context);
        if (summary) continue;
        message += "\n  at " + json_pointer(e.context) + ": " + e.description;
        if (const auto wanted = expectation(subschema_at(schema_json, e.context)); !wanted.empty())
            message += " (expected " + wanted + ")";
        if (++shown == 10) break;
    }
    throw ConfigError(message);
}

nlohmann::json with_defaults(const nlohmann::json& instance, const nlohmann::json& schema) {
    nlohmann::json result = instance;
    if (!result.is_object() || !schema.is_object() || !schema.contains("properties")) return result;
    for (const auto& [key, sub] : schema["properties"].items()) {
        if (!result.contains(key)) {
            if (sub.is_object() && sub.contains("default")) result[key] = sub["default"];
            else if (sub.is_object() && sub.value("type", "") == "object" && sub.contains("properties"))
                result[key] = nlohmann::json::object();
            else
                continue;
        }
        result[key] = with_defaults(result[key], sub);
    }
    return result;
}

std::filesystem::path schema_dir() {
    if (const char* env = std::getenv("EBNN_SCHEMA_DIR"); env && *env) return env;
    if (const auto installed = detail::installed_schema_dir(); std::filesystem::is_directory(installed))
        return installed;
    return EBNN_SOURCE_SCHEMA_DIR;
}

}  // namespace ebnn

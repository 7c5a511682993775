#include "ebnn/json_schema.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>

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

// A char iterator over the text that publishes how far the parser has read,
// so that a SAX callback knows its line (nlohmann's SAX interface tells the
// position only on errors).
class TrackingIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    TrackingIterator(const char* at, const char** cursor) : at_(at), cursor_(cursor) {}
    reference operator*() const { return *at_; }
    TrackingIterator& operator++() {
        *cursor_ = ++at_;
        return *this;
    }
    TrackingIterator operator++(int) {
        TrackingIterator before = *this;
        ++*this;
        return before;
    }
    bool operator==(const TrackingIterator& other) const { return at_ == other.at_; }
    bool operator!=(const TrackingIterator& other) const { return at_ != other.at_; }

private:
    const char* at_;
    const char** cursor_;
};

// RFC 6901 escaping of one reference token.
std::string pointer_token(const std::string& key) {
    std::string token;
    for (const char c : key) {
        if (c == '~') token += "~0";
        else if (c == '/') token += "~1";
        else token += c;
    }
    return token;
}

// The SAX handler of parse_json: builds the document as nlohmann's own parser
// would, but refuses what that parser accepts silently: a key given twice in
// one object (it keeps the last value) and nesting deep enough to overflow
// the stack of the recursive code that walks documents later. It also turns
// nlohmann's parse errors (and the out_of_range error of a number such as
// 1e999, which is not a parse_error) into ConfigErrors with file and line.
class JsonBuilder {
public:
    JsonBuilder(const std::string& source, std::string_view text, const char* const* cursor)
        : source_(source), text_(text), cursor_(cursor) {}

    nlohmann::json take() { return std::move(root_); }

    bool null() { return put(nullptr); }
    bool boolean(bool value) { return put(value); }
    bool number_integer(nlohmann::json::number_integer_t value) { return put(value); }
    bool number_unsigned(nlohmann::json::number_unsigned_t value) { return put(value); }
    bool number_float(nlohmann::json::number_float_t value, const std::string&) { return put(value); }
    bool string(std::string& value) { return put(std::move(value)); }
    bool binary(nlohmann::json::binary_t& value) { return put(nlohmann::json::binary(std::move(value))); }
    bool start_object(std::size_t) { return open(nlohmann::json::object()); }
    bool start_array(std::size_t) { return open(nlohmann::json::array()); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }

    bool key(std::string& key) {
        if (open_.back().node->contains(key))
            throw ConfigError(source_ + ": " + path() + ": duplicate key \"" + key + "\" at line " +
                              std::to_string(line_at(read_so_far())) + " (a key may be given only once)");
        key_ = std::move(key);
        return true;
    }

    bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& e) {
        if (e.id == 406)  // out_of_range: a number a double cannot hold
            refuse(position, "number out of range: " + last_token +
                                 " (a number must fit a double, at most about 1.8e308)");
        // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
        std::string reason = e.what();
        if (const auto pos = reason.find("] "); pos != std::string::npos) reason.erase(0, pos + 2);
        if (reason.rfind("parse error", 0) == 0)
            if (const auto pos = reason.find(": "); pos != std::string::npos) reason.erase(0, pos + 2);
        refuse(position, "not valid JSON: " + reason);
    }

    /// Throws "<source>: line L, column C: <reason>"; `offset` counts the bytes
    /// read up to and including the offending one, as nlohmann's positions do.
    [[noreturn]] void refuse(std::size_t offset, const std::string& reason) const {
        const std::size_t at = std::min(offset, text_.size());
        const std::size_t line_start = at == 0 ? std::string_view::npos : text_.rfind('\n', at - 1);
        const std::size_t column = line_start == std::string_view::npos ? at : at - line_start - 1;
        throw ConfigError(source_ + ": line " + std::to_string(line_at(at)) + ", column " + std::to_string(column) +
                          ": " + reason);
    }

private:
    struct Open {
        nlohmann::json* node;
        std::string token;  ///< its reference token in its parent ("" for the root)
    };

    std::size_t read_so_far() const { return static_cast<std::size_t>(*cursor_ - text_.data()); }
    std::size_t line_at(std::size_t offset) const {
        const auto end = text_.begin() + static_cast<std::ptrdiff_t>(offset);
        return 1 + static_cast<std::size_t>(std::count(text_.begin(), end, '\n'));
    }

    // JSON pointer of the innermost open container ("/" for the root).
    std::string path() const {
        std::string pointer;
        for (std::size_t i = 1; i < open_.size(); ++i) pointer += "/" + open_[i].token;
        return pointer.empty() ? "/" : pointer;
    }

    // Adds `value` to the innermost open container (or makes it the root).
    Open place(nlohmann::json&& value) {
        if (open_.empty()) {
            root_ = std::move(value);
            return {&root_, ""};
        }
        nlohmann::json& parent = *open_.back().node;
        if (parent.is_array()) {
            parent.push_back(std::move(value));
            return {&parent.back(), std::to_string(parent.size() - 1)};
        }
        std::string token = pointer_token(key_);
        return {&(parent[std::move(key_)] = std::move(value)), std::move(token)};
    }

    bool put(nlohmann::json value) {
        place(std::move(value));
        return true;
    }
    bool open(nlohmann::json container) {
        if (open_.size() >= kMaxJsonDepth)
            refuse(read_so_far(), "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        open_.push_back(place(std::move(container)));
        return true;
    }
    bool close() {
        open_.pop_back();
        return true;
    }

    const std::string& source_;
    std::string_view text_;
    const char* const* cursor_;
    nlohmann::json root_;
    std::vector<Open> open_;
    std::string key_;
};

}  // namespace

nlohmann::json parse_json(std::string_view text, const std::string& source) {
    const char* cursor = text.data();
    JsonBuilder builder(source, text, &cursor);
    // nlohmann's lexer takes a NUL byte for the end of the input, so a binary
    // file (or a config padded with NULs) would parse as its prefix.
    if (const auto nul = text.find('\0'); nul != std::string_view::npos)
        builder.refuse(nul + 1, "not valid JSON: a NUL byte (a binary file?)");
    nlohmann::json::sax_parse(TrackingIterator(text.data(), &cursor),
                              TrackingIterator(text.data() + text.size(), &cursor), &builder);
    return builder.take();
}

nlohmann::json load_json_file(const std::filesystem::path& path) {
    return parse_json(read_file(path, kMaxJsonFileBytes), path.string());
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

#include "ebnn/experiment/overrides.hpp"

#include <algorithm>
#include <iterator>

#include "ebnn/error.hpp"

namespace ebnn::experiment {

using nlohmann::json;

namespace {

// The blocks a variant may set (merge.cpp merges them into the base).
constexpr const char* kVariantBlocks[] = {"domain_theory", "q_function", "arbitration", "learner", "evaluation"};

struct Assignment {
    std::string path;
    std::string value;
};

Assignment split_assignment(const std::string& text, const std::string& option) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError(option + " " + text + ": expected PATH=VALUE (e.g. learner.episodes=5)");
    return {text.substr(0, eq), text.substr(eq + 1)};
}

json parse_value(const std::string& text) {
    json value = json::parse(text, nullptr, false);
    return value.is_discarded() ? json(text) : value;
}

// "1,[2,3],{"a":1,"b":2}" -> "1" "[2,3]" "{"a":1,"b":2}": commas inside
// brackets, braces or strings do not split.
std::vector<std::string> split_values(const std::string& text) {
    std::vector<std::string> out(1);
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\' && i + 1 < text.size()) out.back() += text[i++];
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            ++depth;
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c == ',' && depth == 0) {
            out.emplace_back();
            continue;
        }
        out.back() += c;
    }
    return out;
}

// The value at `pointer` inside `root`, made (as objects) where missing.
json& place(json& root, const json::json_pointer& pointer, const std::string& context) {
    json* at = &root;
    std::string walked;
    auto tokens = std::vector<std::string>();
    for (json::json_pointer p = pointer; !p.empty(); p.pop_back()) tokens.push_back(p.back());
    std::reverse(tokens.begin(), tokens.end());
    for (const auto& token : tokens) {
        if (at->is_null()) *at = json::object();
        if (at->is_object()) {
            at = &(*at)[token];
        } else if (at->is_array()) {
            const bool digits = !token.empty() && std::all_of(token.begin(), token.end(), ::isdigit);
            if (!digits || std::stoull(token) >= at->size())
                throw ConfigError(context + ": " + (walked.empty() ? "/" : walked) + " has " +
                                  std::to_string(at->size()) + " entries; '" + token + "' is not one of them");
            at = &(*at)[std::stoull(token)];
        } else {
            throw ConfigError(context + ": " + walked + " is " + at->type_name() + ", not an object or array");
        }
        walked += "/" + token;
    }
    return *at;
}

void set_value(json& root, const std::string& path, const json& value, const std::string& context) {
    const auto pointer = override_pointer(path, context);
    if (pointer.empty()) throw ConfigError(context + ": the whole config cannot be replaced; name a key");
    place(root, pointer, context) = value;
}

json sweep(json document, const std::string& text) {
    const std::string option = "--sweep " + text;
    const auto [path, list] = split_assignment(text, "--sweep");
    const auto pointer = override_pointer(path, option);
    const std::string block = pointer.empty() ? "" : pointer.to_string().substr(1, pointer.to_string().find('/', 1) - 1);
    if (std::find(std::begin(kVariantBlocks), std::end(kVariantBlocks), block) == std::end(kVariantBlocks))
        throw ConfigError(option + ": " + pointer.to_string() +
                          " is not in a block a variant may set (domain_theory, q_function, arbitration, learner, "
                          "evaluation); --set changes it for the whole experiment");
    const auto values = split_values(list);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (parse_value(values[i]) == parse_value(values[j]))
                throw ConfigError(option + ": the value " + values[i] + " is given twice");
    json entries = document.value("variants", json::array());
    if (entries.empty()) {
        const std::string name = document.value("name", std::string());
        entries.push_back({{"name", name.empty() ? "main" : name}});
    }
    json expanded = json::array();
    for (const auto& entry : entries)
        for (const auto& v : values) {
            json variant = entry;
            set_value(variant, pointer.to_string(), parse_value(v), option);
            variant["name"] = entry.value("name", std::string()) + " " + path + "=" + v;
            expanded.push_back(variant);
        }
    document["variants"] = expanded;
    return document;
}

}  // namespace

std::string ConfigOverrides::label(const std::string& file_label) const {
    if (empty()) return file_label;
    std::string with;
    auto add = [&](const std::string& text) { with += (with.empty() ? "" : ", ") + text; };
    for (const auto& s : sets) add("--set " + s);
    if (episodes) add("--episodes " + std::to_string(*episodes));
    if (!seeds.empty()) add("--seeds");
    for (const auto& s : sweeps) add("--sweep " + s);
    return file_label + " (with " + with + ")";
}

json::json_pointer override_pointer(const std::string& path, const std::string& option) {
    if (path.empty()) throw ConfigError(option + ": empty path");
    if (path.front() == '/') {
        try {
            return json::json_pointer(path);
        } catch (const json::exception& e) {
            throw ConfigError(option + ": '" + path + "' is not a JSON pointer: " + e.what());
        }
    }
    std::string pointer;
    std::size_t start = 0;
    for (;;) {
        const auto dot = path.find('.', start);
        std::string key = path.substr(start, dot - start);
        if (key.empty()) throw ConfigError(option + ": '" + path + "' has an empty key (two dots, or a dot at an end)");
        for (std::size_t at = 0; (at = key.find('~', at)) != std::string::npos; at += 2) key.replace(at, 1, "~0");
        for (std::size_t at = 0; (at = key.find('/', at)) != std::string::npos; at += 2) key.replace(at, 1, "~1");
        pointer += "/" + key;
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    return json::json_pointer(pointer);
}

json apply_overrides(json document, const ConfigOverrides& overrides) {
    if (!document.is_object()) return document;  // the schema says what is wrong with it
    for (const auto& text : overrides.sets) {
        const auto [path, value] = split_assignment(text, "--set");
        set_value(document, path, parse_value(value), "--set " + text);
    }
    if (overrides.episodes) {
        const std::string context = "--episodes " + std::to_string(*overrides.episodes);
        set_value(document, "/learner/episodes", *overrides.episodes, context);
        if (document.contains("variants") && document["variants"].is_array())
            for (auto& v : document["variants"])
                if (v.is_object() && v.contains("learner") && v["learner"].is_object() && v["learner"].contains("episodes"))
                    v["learner"]["episodes"] = *overrides.episodes;
    }
    if (!overrides.seeds.empty()) document["seeds"] = overrides.seeds;
    for (const auto& text : overrides.sweeps) document = sweep(std::move(document), text);
    return document;
}

}  // namespace ebnn::experiment

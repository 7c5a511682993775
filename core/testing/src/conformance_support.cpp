#include "conformance_support.hpp"

#include <algorithm>
#include <filesystem>
#include <latch>
#include <thread>
#include <typeinfo>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ebnn/error.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::conformance {

std::string short_error(const std::exception& e) {
    std::string what;
    for (const char c : std::string(e.what())) {
        if (c == '\n') what += " |";
        else if (c != ' ' || what.empty() || what.back() != ' ') what += c;
    }
    if (what.size() > 400) what = what.substr(0, 397) + "...";
    return what;
}

std::string exception_kind(const std::exception& e) {
    if (dynamic_cast<const ConfigError*>(&e)) return "ConfigError";
    if (dynamic_cast<const PluginError*>(&e)) return "PluginError";
    if (dynamic_cast<const ModelFileError*>(&e)) return "ModelFileError";
    if (dynamic_cast<const NumericalError*>(&e)) return "NumericalError";
    if (dynamic_cast<const DimensionError*>(&e)) return "DimensionError";
    if (dynamic_cast<const Error*>(&e)) return "ebnn::Error";
    return typeid(e).name();
}

void run_check(ConformanceReport& report, const std::string& name, const std::function<std::string()>& body) {
    CheckResult result{name, false, ""};
    try {
        result.detail = body();
        result.passed = true;
    } catch (const CheckFailed& e) {
        result.detail = e.what();
    } catch (const std::exception& e) {
        result.detail = "threw " + exception_kind(e) + ": " + short_error(e);
    } catch (...) {
        result.detail = "threw a non-std exception";
    }
    report.checks.push_back(std::move(result));
}

void require_known_checks(const std::vector<std::string>& only, const std::vector<std::string>& names,
                          const std::string& kind) {
    for (const auto& name : only)
        if (std::find(names.begin(), names.end(), name) == names.end())
            throw ConfigError(fmt::format("no {} check named '{}'; the checks are: {}", kind, name,
                                          fmt::join(names, ", ")));
}

bool selected(const std::vector<std::string>& only, const std::string& name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
}

std::string ThreadRace::run(int threads, const std::function<void(int)>& body) {
    std::latch start(threads + 1);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            start.arrive_and_wait();
            try {
                body(t);
            } catch (const std::exception& e) {
                fail(fmt::format("thread {} threw {}: {}", t, exception_kind(e), short_error(e)));
            }
        });
    start.arrive_and_wait();
    for (auto& th : pool) th.join();
    return first_;
}

void ThreadRace::fail(const std::string& what) {
    std::lock_guard lock(mutex_);
    if (first_.empty()) first_ = what;
    stop_ = true;
}

bool identical(ConstMatrixRef a, ConstMatrixRef b) {
    if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
    for (Index j = 0; j < a.cols(); ++j)
        for (Index i = 0; i < a.rows(); ++i)
            if (!(a(i, j) == b(i, j) || (std::isnan(a(i, j)) && std::isnan(b(i, j))))) return false;
    return true;
}

std::string open_plugin(PluginRegistry& registry, const std::string& name_or_path, PluginKind kind,
                        ConformanceReport& report) {
    report.plugin = name_or_path;
    const PluginInfo& info = registry.info(name_or_path);  // PluginError: not found, not loadable
    report.resolved_name = info.name;
    report.file = info.file.string();
    report.version = info.version;
    if (info.kind != kind)
        throw PluginError(fmt::format("plugin '{}' ({}) is an {} plugin, not an {}", info.name,
                                      info.file.string(), to_string(info.kind), to_string(kind)));
    if (name_or_path != info.name) {
        try {
            std::error_code ec;
            if (std::filesystem::equivalent(registry.info(info.name).file, info.file, ec)) return info.name;
        } catch (const PluginError&) {
            // Not on the search path under its name: model files will name the path.
        }
    }
    return name_or_path;
}

nlohmann::json resolve_params(const PluginUnderTest& plugin, const nlohmann::json& params) {
    try {
        plugin.registry.resolve_params(plugin.ref, nlohmann::json::object(), "check-plugin");
    } catch (const std::exception&) {
        return nullptr;  // the plugin's own defaults: its business, a FAIL line
    }
    return plugin.registry.resolve_params(plugin.ref, params, "check-plugin --params");
}

std::string check_metadata(const PluginUnderTest& plugin) {
    const PluginInfo& info = plugin.registry.info(plugin.ref);
    require(info.api_version == kPluginApiVersion,
            fmt::format("API version {}, host speaks {}", info.api_version, kPluginApiVersion));
    require(!info.name.empty(), "empty name");
    require(info.file.filename() == PluginRegistry::file_name(info.name),
            "file " + info.file.filename().string() + " should be named " + PluginRegistry::file_name(info.name));
    require(!info.version.empty(), "empty version string");
    require(!info.description.empty(), "empty description");
    return fmt::format("{} '{}' {}, API {}", to_string(info.kind), info.name, info.version, info.api_version);
}

std::string check_parameter_schema(const PluginUnderTest& plugin) {
    const auto& schema = plugin.registry.info(plugin.ref).parameter_schema;
    check_schema(schema, "parameter schema of '" + plugin.ref + "'");
    require(schema.value("type", "") == "object", "top level must be \"type\": \"object\"");
    require(schema.contains("additionalProperties") && schema["additionalProperties"] == false,
            "top level must say \"additionalProperties\": false");
    const auto props = schema.value("properties", nlohmann::json::object());
    for (const auto& [key, prop] : props.items()) {
        require(prop.contains("description"), "property '" + key + "' has no \"description\"");
        require(prop.contains("default"), "property '" + key + "' has no \"default\"");
    }
    return fmt::format("valid draft-07, {} properties, each with description and default", props.size());
}

std::string check_defaults_validate(const PluginUnderTest& plugin) {
    return "defaults: " + plugin.registry.resolve_params(plugin.ref, nlohmann::json::object(), "check-plugin").dump();
}

std::string check_unknown_key_refused(const std::function<void(const nlohmann::json& params)>& create) {
    expect_throw<ConfigError>([&] { create({{"no_such_key", 1}}); }, "params {\"no_such_key\": 1}", "ConfigError");
    return "{\"no_such_key\": 1} -> ConfigError";
}

}  // namespace ebnn::conformance

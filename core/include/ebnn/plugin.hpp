#pragma once
// The plugin contract. A plugin is a shared library `ebnn-<name>.so` that
// exports exactly one C symbol, `ebnn_plugin_entry`, returning a PluginEntry.
// Define it with EBNN_APPROXIMATOR_PLUGIN or EBNN_ENVIRONMENT_PLUGIN below.
//
// `api_version` is the first member and is read before anything else, so a
// host can refuse a plugin built against another API without touching the
// rest of the struct. Bump kPluginApiVersion on any change to the interfaces
// a plugin implements (model.hpp, approximator.hpp, environment.hpp, this file).
#include <cstdint>
#include <memory>

#include <nlohmann/json.hpp>

#include "ebnn/approximator.hpp"
#include "ebnn/environment.hpp"

namespace ebnn {

inline constexpr std::uint32_t kPluginApiVersion = 1;

enum class PluginKind : std::uint32_t { approximator = 1, environment = 2 };

const char* to_string(PluginKind kind);

/// What an approximator is built for: the dimensions come from the
/// experiment, `params` from the config (validated, defaults filled in).
struct ApproximatorSpec {
    Index input_dim = 0;
    Index output_dim = 0;
    nlohmann::json params = nlohmann::json::object();
    std::uint64_t seed = 0;  ///< initial weights, shuffling, validation split
};

using ApproximatorFactory = std::unique_ptr<Approximator> (*)(const ApproximatorSpec&);
using EnvironmentFactory = std::unique_ptr<Environment> (*)(const nlohmann::json& params);

struct PluginEntry {
    std::uint32_t api_version;    ///< must stay first
    PluginKind kind;
    const char* name;             ///< must match the file name ebnn-<name>.so
    const char* version;          ///< the plugin's own version
    const char* description;      ///< one line
    const char* parameter_schema; ///< JSON Schema (draft-07) of the params block, as text
    ApproximatorFactory create_approximator;  ///< set for kind == approximator
    EnvironmentFactory create_environment;    ///< set for kind == environment
};

}  // namespace ebnn

#define EBNN_PLUGIN_ENTRY_SYMBOL "ebnn_plugin_entry"

#define EBNN_DEFINE_PLUGIN_ENTRY_(KIND, NAME, VERSION, DESCRIPTION, SCHEMA, APPROX, ENV)      \
    extern "C" __attribute__((visibility("default"))) const ::ebnn::PluginEntry*              \
    ebnn_plugin_entry() {                                                                     \
        static const ::ebnn::PluginEntry entry{::ebnn::kPluginApiVersion, KIND, NAME, VERSION, \
                                               DESCRIPTION, SCHEMA, APPROX, ENV};             \
        return &entry;                                                                        \
    }

/// FACTORY: std::unique_ptr<ebnn::Approximator> (*)(const ebnn::ApproximatorSpec&)
#define EBNN_APPROXIMATOR_PLUGIN(NAME, VERSION, DESCRIPTION, SCHEMA, FACTORY)                  \
    EBNN_DEFINE_PLUGIN_ENTRY_(::ebnn::PluginKind::approximator, NAME, VERSION, DESCRIPTION,   \
                              SCHEMA, FACTORY, nullptr)

/// FACTORY: std::unique_ptr<ebnn::Environment> (*)(const nlohmann::json&)
#define EBNN_ENVIRONMENT_PLUGIN(NAME, VERSION, DESCRIPTION, SCHEMA, FACTORY)                   \
    EBNN_DEFINE_PLUGIN_ENTRY_(::ebnn::PluginKind::environment, NAME, VERSION, DESCRIPTION,    \
                              SCHEMA, nullptr, FACTORY)

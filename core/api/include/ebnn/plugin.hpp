#pragma once
// The plugin contract. A plugin is a shared library `ebnn-<name>.so` that
// exports exactly one C symbol, `ebnn_plugin_entry`, returning a PluginEntry.
// Define it with EBNN_APPROXIMATOR_PLUGIN or EBNN_ENVIRONMENT_PLUGIN below.
//
// `api_version` is the first member and is read before anything else, so a
// host can refuse a plugin built against another API without touching the
// rest of the struct. Bump kPluginApiVersion on any change to the interfaces
// a plugin implements (model.hpp, approximator.hpp, environment.hpp, this file).
//
// `abi` comes second: the same source API compiled against other headers or
// with other flags (another Eigen, another EIGEN_MAX_ALIGN_BYTES, another C++
// ABI) would corrupt memory at the first call, so the host compares the
// plugin's fingerprint with its own and refuses a mismatch, naming it.
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "ebnn/approximator.hpp"
#include "ebnn/environment.hpp"

namespace ebnn {

// Raised whenever a plugin-facing class changes its layout or vtable (3: the
// model interface gained vjp_batch and vjp_batch_exact; 4: jacobian_batch and
// jacobian_batch_exact).
inline constexpr std::uint32_t kPluginApiVersion = 4;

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

/// What both sides of the plugin boundary were compiled with: every struct
/// that crosses it, the versions of the header-only libraries whose types
/// cross it, and the compiler's C++ ABI. Filled in by abi_fingerprint() in
/// the plugin's translation unit and in the host's.
struct AbiFingerprint {
    std::uint32_t fingerprint_size;  ///< sizeof(AbiFingerprint), must stay first
    std::uint32_t entry_size, entry_align;
    std::uint32_t spec_size, spec_align;
    std::uint32_t json_size, string_size;
    std::uint32_t vector_size, matrix_size, step_result_size;
    std::uint32_t index_size;
    std::uint32_t eigen_version;           ///< world * 10000 + major * 100 + minor
    std::uint32_t eigen_max_align_bytes;   ///< EIGEN_MAX_ALIGN_BYTES
    std::uint32_t nlohmann_json_version;   ///< major * 10000 + minor * 100 + patch
    std::uint32_t cxx_abi_version;         ///< __GXX_ABI_VERSION
    std::uint32_t cxx11_string_abi;        ///< _GLIBCXX_USE_CXX11_ABI (1: std::string of C++11)
};

/// "" if the two match, else one line per field that differs, e.g.
/// "EIGEN_MAX_ALIGN_BYTES: plugin 64, host 16".
std::string abi_differences(const AbiFingerprint& plugin, const AbiFingerprint& host);

using ApproximatorFactory = std::unique_ptr<Approximator> (*)(const ApproximatorSpec&);
using EnvironmentFactory = std::unique_ptr<Environment> (*)(const nlohmann::json& params);

struct PluginEntry {
    std::uint32_t api_version;    ///< must stay first
    AbiFingerprint abi;           ///< checked before anything below is used
    PluginKind kind;
    const char* name;             ///< must match the file name ebnn-<name>.so
    const char* version;          ///< the plugin's own version
    const char* description;      ///< one line
    const char* parameter_schema; ///< JSON Schema (draft-07) of the params block, as text
    ApproximatorFactory create_approximator;  ///< set for kind == approximator
    EnvironmentFactory create_environment;    ///< set for kind == environment
};

constexpr AbiFingerprint abi_fingerprint() {
#if defined(_GLIBCXX_USE_CXX11_ABI)
    constexpr std::uint32_t cxx11_string_abi = _GLIBCXX_USE_CXX11_ABI;
#else
    constexpr std::uint32_t cxx11_string_abi = 0;
#endif
    return {sizeof(AbiFingerprint),
            sizeof(PluginEntry), alignof(PluginEntry),
            sizeof(ApproximatorSpec), alignof(ApproximatorSpec),
            sizeof(nlohmann::json), sizeof(std::string),
            sizeof(Vector), sizeof(Matrix), sizeof(StepResult),
            sizeof(Index),
            EIGEN_WORLD_VERSION * 10000 + EIGEN_MAJOR_VERSION * 100 + EIGEN_MINOR_VERSION,
            EIGEN_MAX_ALIGN_BYTES,
            NLOHMANN_JSON_VERSION_MAJOR * 10000 + NLOHMANN_JSON_VERSION_MINOR * 100 + NLOHMANN_JSON_VERSION_PATCH,
            __GXX_ABI_VERSION,
            cxx11_string_abi};
}

}  // namespace ebnn

#define EBNN_PLUGIN_ENTRY_SYMBOL "ebnn_plugin_entry"

#define EBNN_DEFINE_PLUGIN_ENTRY_(KIND, NAME, VERSION, DESCRIPTION, SCHEMA, APPROX, ENV)      \
    extern "C" __attribute__((visibility("default"))) const ::ebnn::PluginEntry*              \
    ebnn_plugin_entry() {                                                                     \
        static const ::ebnn::PluginEntry entry{::ebnn::kPluginApiVersion,                      \
                                               ::ebnn::abi_fingerprint(),                     \
                                               KIND, NAME, VERSION, DESCRIPTION, SCHEMA,      \
                                               APPROX, ENV};                                  \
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

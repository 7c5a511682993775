#pragma once
// Model files: a checked container around an approximator's saved state, with
// everything needed to recreate it (plugin name, dimensions, params).
//
//   "EBNNMODL" | u32 format | u64 header bytes | header JSON
//              | u64 payload bytes | payload | u64 FNV-1a of all before
//
// Reading verifies size and checksum before any object is touched, so a
// truncated or corrupt file is refused, never half-loaded. A file with a
// valid checksum is not trusted either: the header's fields are type-checked,
// its dimensions are checked against kMaxModelDim (and what the caller
// expects) before the plugin is asked to build the model, and its plugin
// must be a bare name found on the search path, so opening a model file
// never loads a library from a path the file names.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "ebnn/plugin.hpp"

namespace ebnn {

class PluginRegistry;

inline constexpr std::uint32_t kModelFileFormat = 1;

/// Largest input or output size a model file may declare (about a million:
/// far beyond any sensor vector here, far below what makes a plugin's
/// constructor allocate terabytes).
inline constexpr Index kMaxModelDim = Index{1} << 20;

/// True for the plugin names model files and domain theories may carry:
/// [a-z0-9][a-z0-9_-]* (no path, no ".so"), looked up on the search path.
bool is_bare_plugin_name(std::string_view name);

/// Saves atomically. `plugin_name` must be a bare name (is_bare_plugin_name):
/// throws ModelFileError otherwise, since such a file could not be loaded.
void save_model_file(const std::filesystem::path& path, const std::string& plugin_name,
                     const ApproximatorSpec& spec, const Approximator& model);

struct LoadedModel {
    std::string plugin_name;
    ApproximatorSpec spec;
    std::shared_ptr<Approximator> model;
};

/// A model file's container, checked (magic, format, sizes, checksum) but
/// not interpreted: the header as a JSON object and the plugin's payload.
struct ModelFileContents {
    nlohmann::json header;
    std::string payload;
};

/// Throws ModelFileError naming the file on any defect of the container.
ModelFileContents read_model_file_contents(const std::filesystem::path& path);

/// The bytes of a model file holding `header` and `payload`, checksum
/// included: what save_model_file writes (and what tools and tests use to
/// craft a file).
std::string model_file_bytes(const nlohmann::json& header, std::string_view payload);

/// What the caller knows about a model file before opening it.
struct ModelFileExpectation {
    Index input_dim = 0;   ///< 0: any size up to kMaxModelDim
    Index output_dim = 0;  ///< 0: any size up to kMaxModelDim
    /// Non-empty: build the model with this plugin reference (a name or a
    /// path the user gave, as `ebnn check-plugin PATH` does); the header must
    /// name the same plugin (this reference or its registered name). Empty:
    /// the header's bare name is looked up on the search path.
    std::string plugin;
};

/// The container and the header of a model file, checked as load_model_file
/// checks them (except `expected.plugin`), without building the model: the
/// result's `model` is empty. Throws ModelFileError as load_model_file does.
LoadedModel check_model_file(const std::filesystem::path& path, const ModelFileExpectation& expected = {});

/// Throws ModelFileError (naming the file, and the header key where there is
/// one) on any defect; dimensions other than `expected` ones are refused
/// before anything is allocated for the model.
LoadedModel load_model_file(const std::filesystem::path& path, PluginRegistry& registry,
                            const ModelFileExpectation& expected = {});

}  // namespace ebnn

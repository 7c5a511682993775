#pragma once
// Model files: a checked container around an approximator's saved state, with
// everything needed to recreate it (plugin name, dimensions, params).
//
//   "EBNNMODL" | u32 format | u64 header bytes | header JSON
//              | u64 payload bytes | payload | u64 FNV-1a of all before
//
// Reading verifies size and checksum before any object is touched, so a
// truncated or corrupt file is refused, never half-loaded.
#include <filesystem>
#include <memory>
#include <string>

#include "ebnn/plugin.hpp"

namespace ebnn {

class PluginRegistry;

inline constexpr std::uint32_t kModelFileFormat = 1;

/// Saves atomically.
void save_model_file(const std::filesystem::path& path, const std::string& plugin_name,
                     const ApproximatorSpec& spec, const Approximator& model);

struct LoadedModel {
    std::string plugin_name;
    ApproximatorSpec spec;
    std::shared_ptr<Approximator> model;
};

/// Throws ModelFileError (naming the file) on any defect.
LoadedModel load_model_file(const std::filesystem::path& path, PluginRegistry& registry);

}  // namespace ebnn

#pragma once
// Where the installed plugins and schemas are, found relative to the core
// library itself so that an install prefix can be moved.
#include <filesystem>

namespace ebnn::detail {

/// The folder holding libebnn_host.so (the build tree's or the install's).
std::filesystem::path host_library_dir();

/// True when this is the build tree's libebnn_host.so, not an installed copy:
/// only then is the build tree's plugin folder on the search path.
bool running_from_build_tree();

/// <libdir>/ebnn/plugins of an install.
std::filesystem::path installed_plugin_dir();

/// <datadir>/ebnn/schemas of an install.
std::filesystem::path installed_schema_dir();

}  // namespace ebnn::detail

#include "paths.hpp"

#include <boost/dll/runtime_symbol_info.hpp>

namespace ebnn::detail {

std::filesystem::path host_library_dir() {
    boost::system::error_code ec;
    const auto self = boost::dll::this_line_location(ec);
    if (ec) return {};
    return std::filesystem::path(self.parent_path().string());
}

bool running_from_build_tree() {
    std::error_code ec;
    return std::filesystem::equivalent(host_library_dir(), EBNN_BUILD_CORE_DIR, ec);
}

std::filesystem::path installed_plugin_dir() {
    return host_library_dir() / EBNN_INSTALL_LIB_TO_PLUGINS;
}

std::filesystem::path installed_schema_dir() {
    return (host_library_dir() / EBNN_INSTALL_LIB_TO_SCHEMAS).lexically_normal();
}

}  // namespace ebnn::detail

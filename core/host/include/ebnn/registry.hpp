#pragma once
// Finds plugins by name on a search path, loads them with Boost.DLL, checks
// their API version and ABI fingerprint, and creates their objects. A
// library once loaded stays loaded until the process exits (registry.cpp
// says why), so an object or an exception a plugin made never outlives its
// code.
//
// Search order: directories given explicitly (e.g. --plugin-path), then
// $EBNN_PLUGIN_PATH (colon-separated), then the build tree's plugin folder,
// then the install folder (<exe>/../lib/ebnn/plugins).
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ebnn/plugin.hpp"

namespace ebnn {

struct PluginInfo {
    std::string name;
    PluginKind kind;
    std::uint32_t api_version;
    std::string version;
    std::string description;
    nlohmann::json parameter_schema;
    std::filesystem::path file;
};

class PluginRegistry {
public:
    /// Uses default_search_path(extra_dirs).
    explicit PluginRegistry(std::vector<std::filesystem::path> extra_dirs = {});
    ~PluginRegistry();
    PluginRegistry(const PluginRegistry&) = delete;
    PluginRegistry& operator=(const PluginRegistry&) = delete;

    static std::vector<std::filesystem::path> default_search_path(
        const std::vector<std::filesystem::path>& extra_dirs = {});
    const std::vector<std::filesystem::path>& search_path() const { return search_path_; }

    /// Every loadable plugin on the path (first one wins per name).
    /// Libraries that fail to load are reported in `problems` if given.
    std::vector<PluginInfo> discover(std::vector<std::string>* problems = nullptr);

    /// Metadata of plugin `name`; loads it. Throws PluginError naming every
    /// folder searched and the loader's message.
    const PluginInfo& info(const std::string& name);

    /// Validate `spec.params` against the plugin's schema (filling defaults),
    /// then create. `context` prefixes error messages (e.g. "exp.json: /q"),
    /// including whatever the factory throws: an ebnn::Error keeps its
    /// class, anything else becomes a PluginError naming the plugin.
    std::shared_ptr<Approximator> create_approximator(const std::string& name,
                                                      ApproximatorSpec spec,
                                                      const std::string& context = "");
    std::shared_ptr<Environment> create_environment(const std::string& name,
                                                    const nlohmann::json& params,
                                                    const std::string& context = "");

    /// params with the schema's defaults filled in, validated; throws ConfigError.
    nlohmann::json resolve_params(const std::string& name, const nlohmann::json& params,
                                  const std::string& context = "");

    /// Plugin file name for a plugin name: "ebnn-<name>.so".
    static std::string file_name(const std::string& name);

private:
    struct Loaded;
    std::shared_ptr<Loaded> load(const std::string& name);
    std::shared_ptr<Loaded> load_file(const std::filesystem::path& file);

    std::vector<std::filesystem::path> search_path_;
    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<Loaded>> loaded_;
};

}  // namespace ebnn

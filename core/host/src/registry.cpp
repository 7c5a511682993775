#include "ebnn/registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include <boost/dll/shared_library.hpp>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "paths.hpp"

namespace ebnn {

namespace fs = std::filesystem;

const char* to_string(PluginKind kind) {
    switch (kind) {
        case PluginKind::approximator: return "approximator";
        case PluginKind::environment: return "environment";
    }
    return "unknown";
}

struct PluginRegistry::Loaded {
    const PluginEntry* entry = nullptr;  ///< in a library that keep_loaded() holds
    PluginInfo info;
};

namespace {

// A loaded plugin library stays loaded until the process exits. Objects and
// exceptions a plugin made point into its code (vtables, type_info, string
// literals); reference counts cannot see an exception in flight or an object
// whose owner is being destroyed while the stack unwinds, so unloading is
// never safe in general. The table is deliberately never destroyed: static
// destructors at exit must not unload either.
void keep_loaded(std::shared_ptr<boost::dll::shared_library> library) {
    static std::mutex mutex;
    static auto* kept = new std::vector<std::shared_ptr<boost::dll::shared_library>>;
    std::lock_guard lock(mutex);
    kept->push_back(std::move(library));
}

std::string prefixed(const std::string& context) { return context.empty() ? std::string() : context + ": "; }

// Calls a plugin's factory. Whatever it throws comes out as an ebnn::Error
// naming the plugin and `context`: a std::exception of the plugin's own
// becomes a PluginError, and a non-standard one (an int, say) no longer
// aborts the host.
template <class Factory>
auto call_factory(const std::string& name, const std::string& context, Factory&& factory) {
    const std::string where = prefixed(context) + "plugin '" + name + "': ";
    try {
        return factory();
    } catch (const Error& e) {
        rethrow_with_prefix(e, where);
    } catch (const std::exception& e) {
        throw PluginError(where + e.what());
    } catch (...) {
        throw PluginError(where + "its factory threw an exception that is not a std::exception");
    }
}

// Boost.DLL 1.74 swallows dlerror(); ask the loader again for its own words.
std::string loader_message(const fs::path& file) {
    ::dlerror();
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle) {
        ::dlclose(handle);
        return "loaded on retry";
    }
    const char* message = ::dlerror();
    return message ? message : "unknown loader error";
}

std::string list_dirs(const std::vector<fs::path>& dirs) {
    std::string text;
    for (const auto& d : dirs) text += "\n    " + d.string() + (fs::is_directory(d) ? "" : "  (does not exist)");
    return text.empty() ? "\n    (none)" : text;
}

bool looks_like_path(const std::string& name) {
    return name.find('/') != std::string::npos || name.ends_with(".so");
}

}  // namespace

PluginRegistry::PluginRegistry(std::vector<fs::path> extra_dirs)
    : search_path_(default_search_path(extra_dirs)) {}

PluginRegistry::~PluginRegistry() = default;

std::vector<fs::path> PluginRegistry::default_search_path(const std::vector<fs::path>& extra_dirs) {
    std::vector<fs::path> dirs = extra_dirs;
    if (const char* env = std::getenv("EBNN_PLUGIN_PATH"); env && *env) {
        std::stringstream ss(env);
        for (std::string part; std::getline(ss, part, ':');)
            if (!part.empty()) dirs.emplace_back(part);
    }
    // An installed copy must not pick up plugins from the tree it was built in.
    if (detail::running_from_build_tree()) dirs.emplace_back(EBNN_BUILD_PLUGIN_DIR);
    dirs.push_back(detail::installed_plugin_dir());
    std::vector<fs::path> unique;
    for (auto& d : dirs) {
        d = d.lexically_normal();
        if (std::find(unique.begin(), unique.end(), d) == unique.end()) unique.push_back(d);
    }
    return unique;
}

std::string PluginRegistry::file_name(const std::string& name) { return "ebnn-" + name + ".so"; }

std::shared_ptr<PluginRegistry::Loaded> PluginRegistry::load_file(const fs::path& file) {
    // dlopen of a FIFO blocks for ever, and of a folder says nothing useful.
    try {
        require_regular_file(file);
    } catch (const Error& e) {
        throw PluginError(std::string("cannot load plugin: ") + e.what());
    }
    auto loaded = std::make_shared<Loaded>();
    std::shared_ptr<boost::dll::shared_library> library;
    try {
        // rtld_now: a missing symbol fails here, not at the first call.
        library = std::make_shared<boost::dll::shared_library>(boost::dll::fs::path(file.string()),
                                                               boost::dll::load_mode::rtld_now);
    } catch (const std::exception&) {
        throw PluginError("cannot load plugin " + file.string() + ": " + loader_message(file));
    }
    keep_loaded(library);
    if (!library->has(EBNN_PLUGIN_ENTRY_SYMBOL))
        throw PluginError(file.string() + " is not an EBNN plugin: it does not export " +
                          EBNN_PLUGIN_ENTRY_SYMBOL);
    const auto entry_fn = library->get<const PluginEntry*()>(EBNN_PLUGIN_ENTRY_SYMBOL);
    const PluginEntry* entry = entry_fn();
    if (!entry) throw PluginError(file.string() + ": " + EBNN_PLUGIN_ENTRY_SYMBOL + " returned null");
    if (entry->api_version != kPluginApiVersion)
        throw PluginError("plugin " + file.string() + " was built for EBNN plugin API version " +
                          std::to_string(entry->api_version) + ", this host speaks version " +
                          std::to_string(kPluginApiVersion) + "; rebuild the plugin");
    // The fingerprint's own size first: its layout is part of API version 2.
    const AbiFingerprint host = abi_fingerprint();
    if (entry->abi.fingerprint_size != host.fingerprint_size)
        throw PluginError("plugin " + file.string() + " carries an ABI fingerprint of " +
                          std::to_string(entry->abi.fingerprint_size) + " bytes, this host expects " +
                          std::to_string(host.fingerprint_size) + "; rebuild the plugin against these headers");
    if (const auto differences = abi_differences(entry->abi, host); !differences.empty())
        throw PluginError("plugin " + file.string() +
                          " was built with another ABI than this host; rebuild it against these headers "
                          "and with the same compiler settings. Differences:" + differences);
    if (entry->kind != PluginKind::approximator && entry->kind != PluginKind::environment)
        throw PluginError(file.string() + ": malformed plugin entry: kind " +
                          std::to_string(static_cast<std::uint32_t>(entry->kind)) + " is neither 1 (" +
                          to_string(PluginKind::approximator) + ") nor 2 (" + to_string(PluginKind::environment) +
                          ")");
    if (!entry->name || !*entry->name) throw PluginError(file.string() + ": malformed plugin entry: no name");
    if (!entry->parameter_schema)
        throw PluginError(file.string() + ": malformed plugin entry: no parameter schema");
    const bool factory_ok = entry->kind == PluginKind::approximator ? entry->create_approximator != nullptr
                                                                    : entry->create_environment != nullptr;
    if (!factory_ok)
        throw PluginError(file.string() + ": malformed plugin entry: kind " + to_string(entry->kind) +
                          " but no " + to_string(entry->kind) + " factory");
    loaded->entry = entry;
    auto& info = loaded->info;
    info.name = entry->name;
    info.kind = entry->kind;
    info.api_version = entry->api_version;
    info.version = entry->version ? entry->version : "";
    info.description = entry->description ? entry->description : "";
    info.file = file;
    try {
        info.parameter_schema = nlohmann::json::parse(entry->parameter_schema);
    } catch (const std::exception& e) {
        throw PluginError("plugin " + file.string() + " exports a parameter schema that is not JSON: " + e.what());
    }
    return loaded;
}

std::shared_ptr<PluginRegistry::Loaded> PluginRegistry::load(const std::string& name) {
    std::lock_guard lock(mutex_);
    if (auto it = loaded_.find(name); it != loaded_.end()) return it->second;
    std::shared_ptr<Loaded> loaded;
    if (looks_like_path(name)) {
        if (!fs::exists(name)) throw PluginError("plugin file " + name + " does not exist");
        loaded = load_file(fs::absolute(name));
    } else {
        for (const auto& dir : search_path_) {
            const fs::path file = dir / file_name(name);
            if (!fs::exists(file)) continue;
            loaded = load_file(file);
            if (loaded->info.name != name)
                throw PluginError(file.string() + " calls itself '" + loaded->info.name +
                                  "', expected '" + name + "'");
            break;
        }
        if (!loaded)
            throw PluginError("no plugin named '" + name + "' (file " + file_name(name) +
                              "); searched:" + list_dirs(search_path_) +
                              "\n  add a folder with --plugin-path or EBNN_PLUGIN_PATH");
    }
    loaded_[name] = loaded;
    return loaded;
}

const PluginInfo& PluginRegistry::info(const std::string& name) { return load(name)->info; }

std::vector<PluginInfo> PluginRegistry::discover(std::vector<std::string>* problems) {
    std::vector<PluginInfo> found;
    for (const auto& dir : search_path_) {
        if (!fs::is_directory(dir)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir)) {
            const auto fname = e.path().filename().string();
            if (fname.starts_with("ebnn-") && fname.ends_with(".so")) files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const auto& file : files) {
            const auto fname = file.filename().string();
            const auto name = fname.substr(5, fname.size() - 8);
            if (std::any_of(found.begin(), found.end(), [&](auto& p) { return p.name == name; })) continue;
            try {
                found.push_back(load_file(file)->info);
            } catch (const Error& e) {
                if (problems) problems->push_back(e.what());
            }
        }
    }
    return found;
}

nlohmann::json PluginRegistry::resolve_params(const std::string& name, const nlohmann::json& params,
                                              const std::string& context) {
    const auto& schema = info(name).parameter_schema;
    const nlohmann::json resolved = with_defaults(params.is_null() ? nlohmann::json::object() : params, schema);
    validate_json(resolved, schema, prefixed(context) + "parameters of plugin '" + name + "'");
    return resolved;
}

namespace {

void require_kind(const PluginInfo& info, PluginKind wanted, const std::string& context) {
    if (info.kind != wanted)
        throw PluginError(prefixed(context) + "plugin '" + info.name +
                          "' is an " + to_string(info.kind) + ", but an " + to_string(wanted) +
                          " is needed here");
}

}  // namespace

std::shared_ptr<Approximator> PluginRegistry::create_approximator(const std::string& name,
                                                                  ApproximatorSpec spec,
                                                                  const std::string& context) {
    auto loaded = load(name);
    require_kind(loaded->info, PluginKind::approximator, context);
    if (spec.input_dim <= 0 || spec.output_dim <= 0)
        throw DimensionError("approximator '" + name + "' needs positive input and output sizes");
    spec.params = resolve_params(name, spec.params, context);
    std::unique_ptr<Approximator> made =
        call_factory(name, context, [&] { return loaded->entry->create_approximator(spec); });
    if (!made) throw PluginError(prefixed(context) + "plugin '" + name + "' returned no approximator");
    return made;
}

std::shared_ptr<Environment> PluginRegistry::create_environment(const std::string& name,
                                                                const nlohmann::json& params,
                                                                const std::string& context) {
    auto loaded = load(name);
    require_kind(loaded->info, PluginKind::environment, context);
    const auto resolved = resolve_params(name, params, context);
    std::unique_ptr<Environment> made =
        call_factory(name, context, [&] { return loaded->entry->create_environment(resolved); });
    if (!made) throw PluginError(prefixed(context) + "plugin '" + name + "' returned no environment");
    return made;
}

}  // namespace ebnn

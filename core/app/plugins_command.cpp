// `ebnn plugins`: every plugin on the search path.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"
#include "exit_codes.hpp"

namespace ebnn::app {
namespace {

const CommandRegistration registration{"plugins", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("plugins", "List every plugin found on the search path");
    auto show_path = std::make_shared<bool>(false);
    cmd->add_flag("--search-path", *show_path, "Also print the folders searched, in order");
    return std::function<int()>([show_path, &global] {
        PluginRegistry registry(global.plugin_path);
        std::vector<std::string> problems;
        const auto plugins = registry.discover(&problems);
        for (const auto& problem : problems) std::cerr << "ebnn: warning: " << problem << "\n";
        if (plugins.empty()) {
            // Nothing to list is a set-up the user must fix (a wrong
            // --plugin-path or $EBNN_PLUGIN_PATH), not an empty success.
            std::string searched;
            for (const auto& dir : registry.search_path()) searched += "\n  " + dir.string();
            throw PluginError("no plugins found; searched:" + searched);
        }
        if (*show_path) {
            std::cout << "search path:\n";
            for (const auto& dir : registry.search_path()) std::cout << "  " << dir.string() << "\n";
        }
        std::cout << fmt::format("{:<14} {:<13} {:>3}  {:<8} {}\n", "NAME", "KIND", "API", "VERSION", "FILE");
        for (const auto& p : plugins)
            std::cout << fmt::format("{:<14} {:<13} {:>3}  {:<8} {}\n", p.name, to_string(p.kind),
                                     p.api_version, p.version, p.file.string());
        return kExitSuccess;
    });
}};

}  // namespace
}  // namespace ebnn::app

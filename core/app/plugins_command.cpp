// `ebnn plugins`: every plugin on the search path.
#include <algorithm>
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
        // Versions carry git describe ("0.1.0+g8259cb1a2b3c.dirty"): size the column to fit.
        std::size_t version_width = 8;
        for (const auto& p : plugins) version_width = std::max(version_width, p.version.size());
        const auto row = [&](auto name, auto kind, auto api, const std::string& version, const std::string& file) {
            std::cout << fmt::format("{:<14} {:<13} {:>3}  {:<{}} {}\n", name, kind, api, version, version_width, file);
        };
        row("NAME", "KIND", "API", "VERSION", "FILE");
        for (const auto& p : plugins) row(p.name, to_string(p.kind), p.api_version, p.version, p.file.string());
        return kExitSuccess;
    });
}};

}  // namespace
}  // namespace ebnn::app

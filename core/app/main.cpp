// ebnn: the command-line host. Subcommands live one per file in this folder.
#include <algorithm>
#include <iostream>

#include <fmt/format.h>

#include "command.hpp"
#include "command_line.hpp"
#include "ebnn/error.hpp"
#include "exit_codes.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/version.hpp"

namespace ebnn::app {

std::vector<std::string>& command_line() {
    static std::vector<std::string> words;
    return words;
}

std::vector<RegisteredCommand>& registered_commands() {
    static std::vector<RegisteredCommand> commands;
    return commands;
}

CommandRegistration::CommandRegistration(std::string name, CommandSetup setup) {
    registered_commands().push_back({std::move(name), std::move(setup)});
}

namespace {

// The subcommand the command line got to, for the hint after a parse error.
std::string usage_hint(CLI::App& app) {
    const auto chosen = app.get_subcommands();
    return chosen.empty() ? "Run 'ebnn --help' for usage."
                          : "Run 'ebnn " + chosen.front()->get_name() + " --help' for its usage.";
}

}  // namespace
}  // namespace ebnn::app

int main(int argc, char** argv) {
    using namespace ebnn::app;
    command_line().assign(argv, argv + argc);
    CLI::App app{"ebnn - explanation-based neural network learning"};
    app.require_subcommand(1);
    // Set before the subcommands are added, which inherit them: the footer,
    // and global options (--plugin-path) accepted after the subcommand too.
    app.footer(kExitCodesHelp);
    app.fallthrough();
    app.set_version_flag("--version", fmt::format("ebnn {} (plugin API {})", ebnn::kVersion,
                                                  ebnn::kPluginApiVersion));
    GlobalOptions global;
    app.add_option("--plugin-path", global.plugin_path,
                   "Extra folder to search for plugins (before $EBNN_PLUGIN_PATH); repeatable")
        ->type_name("DIR");

    auto& commands = registered_commands();
    std::sort(commands.begin(), commands.end(), [](auto& a, auto& b) { return a.name < b.name; });
    std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
    for (auto& command : commands) {
        const auto before = app.get_subcommands({}).size();
        auto run = command.setup(app, global);
        auto subs = app.get_subcommands({});
        if (subs.size() != before + 1) continue;
        runners.emplace_back(subs.back(), std::move(run));
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
        std::cerr << "ebnn: error: " << e.what() << "\n" << usage_hint(app) << "\n";
        return ebnn::kExitUserError;
    }
    for (auto& [sub, run] : runners)
        if (sub->parsed()) return ebnn::run_reporting_errors("ebnn", run);
    return ebnn::kExitSuccess;
}

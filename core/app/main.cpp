// ebnn: the command-line host. Subcommands live one per file in this folder.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <new>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "exit_codes.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/version.hpp"

namespace ebnn::app {

std::vector<RegisteredCommand>& registered_commands() {
    static std::vector<RegisteredCommand> commands;
    return commands;
}

CommandRegistration::CommandRegistration(std::string name, CommandSetup setup) {
    registered_commands().push_back({std::move(name), std::move(setup)});
}

namespace {

// "out/runs: cannot create directories: Not a directory" from libstdc++'s
// "filesystem error: cannot create directories: Not a directory [out/runs]":
// the paths first, as in every other ebnn error.
std::string describe(const std::filesystem::filesystem_error& e) {
    std::string what = e.what();
    const std::string prefix = "filesystem error: ";
    if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
    std::string paths;
    for (const auto* path : {&e.path2(), &e.path1()}) {
        if (path->empty()) continue;
        const std::string suffix = " [" + path->string() + "]";
        if (what.size() > suffix.size() && what.compare(what.size() - suffix.size(), suffix.size(), suffix) == 0)
            what.erase(what.size() - suffix.size());
        paths = paths.empty() ? path->string() : path->string() + ", " + paths;
    }
    return paths.empty() ? what : paths + ": " + what;
}

// The subcommand the command line got to, for the hint after a parse error.
std::string usage_hint(CLI::App& app) {
    const auto chosen = app.get_subcommands();
    return chosen.empty() ? "Run 'ebnn --help' for usage."
                          : "Run 'ebnn " + chosen.front()->get_name() + " --help' for its usage.";
}

// Runs the chosen subcommand; maps every exception to the exit-code contract
// (exit_codes.hpp), so that nothing escapes main as an abort.
int run_guarded(const std::function<int()>& run) {
    try {
        return run();
    } catch (const ebnn::Error& e) {
        std::cerr << "ebnn: error: " << e.what() << "\n";
    } catch (const std::filesystem::filesystem_error& e) {
        // A path the user gave or chose (run folder, cache folder) that
        // cannot be created, written or read: not a bug in ebnn.
        std::cerr << "ebnn: error: " << describe(e) << "\n";
    } catch (const std::bad_alloc&) {
        std::cerr << "ebnn: internal error: out of memory (std::bad_alloc)\n";
        return kExitInternalError;
    } catch (const std::exception& e) {
        std::cerr << "ebnn: internal error: " << e.what() << "\n";
        return kExitInternalError;
    } catch (...) {
        std::cerr << "ebnn: internal error: unknown exception\n";
        return kExitInternalError;
    }
    return kExitUserError;
}

}  // namespace
}  // namespace ebnn::app

int main(int argc, char** argv) {
    using namespace ebnn::app;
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
        return kExitUserError;
    }
    int code = kExitSuccess;
    for (auto& [sub, run] : runners)
        if (sub->parsed()) {
            code = run_guarded(run);
            break;
        }
    // Output lost to a full disk or a closed pipe is an error, not a success.
    std::cout.flush();
    if (!std::cout && code != kExitInternalError) {
        std::cerr << "ebnn: error: cannot write the standard output\n";
        return kExitUserError;
    }
    return code;
}

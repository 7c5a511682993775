#pragma once
// Subcommands of the `ebnn` program register themselves: one file per
// command, no central list to edit.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ebnn::app {

/// Options shared by every subcommand.
struct GlobalOptions {
    std::vector<std::filesystem::path> plugin_path;
};

/// Adds a subcommand to `app`; returns the function that runs it. That
/// function returns an exit code of exit_codes.hpp (success, or a check that
/// found failures) and reports every other failure by throwing: ebnn::Error
/// for what the user can fix; main maps exceptions to exit codes.
using CommandSetup = std::function<std::function<int()>(CLI::App& app, const GlobalOptions& global)>;

struct CommandRegistration {
    CommandRegistration(std::string name, CommandSetup setup);
};

struct RegisteredCommand {
    std::string name;
    CommandSetup setup;
};
std::vector<RegisteredCommand>& registered_commands();

}  // namespace ebnn::app

#pragma once
// The exit codes of the `ebnn` program: the one place that defines them.
// Shown in `ebnn --help` and documented in README.md ("Exit codes").

namespace ebnn::app {

enum ExitCode : int {
    kExitSuccess = 0,
    /// A check that ran and found failures (`check-plugin` with FAILs).
    kExitCheckFailed = 1,
    /// Anything the user can fix: a bad command line, config, file, plugin
    /// or output folder. The message starts with "ebnn: error: " and names
    /// the file (and the JSON path where there is one).
    kExitUserError = 2,
    /// A bug in ebnn: "ebnn: internal error: ".
    kExitInternalError = 3,
};

/// The help text's footer.
inline constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0  success\n"
    "  1  a check ran and found failures (check-plugin)\n"
    "  2  a user error: bad command line, config, file, plugin or output folder\n"
    "     (\"ebnn: error: ...\", naming the file and JSON path)\n"
    "  3  an internal error, a bug in ebnn (\"ebnn: internal error: ...\")";

}  // namespace ebnn::app

#pragma once
// The exit codes of ebnn's programs (`ebnn`, `ebnn-cup`), and the one place
// that maps what a command throws to them. Documented in README.md ("Exit
// codes") and in each program's --help.
#include <functional>
#include <string>

namespace ebnn {

enum ExitCode : int {
    kExitSuccess = 0,
    /// A check that ran and found failures (`check-plugin` with FAILs).
    kExitCheckFailed = 1,
    /// Anything the user can fix: a bad command line, config, file, plugin
    /// or output folder. The message starts with "<program>: error: " and
    /// names the file (and the JSON path where there is one).
    kExitUserError = 2,
    /// A bug: "<program>: internal error: ".
    kExitInternalError = 3,
};

/// Runs `command` and returns its exit code; whatever it throws is printed
/// as "<program>: error: ..." (ebnn::Error, and filesystem errors on paths
/// the user chose: kExitUserError) or "<program>: internal error: ..."
/// (anything else: kExitInternalError), so nothing escapes as an abort.
/// Output lost on stdout (a full disk, a closed pipe) is a user error too.
int run_reporting_errors(const std::string& program, const std::function<int()>& command);

}  // namespace ebnn

#pragma once
// The `ebnn` program's exit codes (defined in ebnn/exit_codes.hpp, shared
// with ebnn-cup) as its --help shows them; documented in README.md.
#include "ebnn/exit_codes.hpp"

namespace ebnn::app {

/// The help text's footer.
inline constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0  success\n"
    "  1  a check ran and found failures (check-plugin; evaluate: a saved policy\n"
    "     that does not reproduce its run's results)\n"
    "  2  a user error: bad command line, config, file, plugin or output folder\n"
    "     (\"ebnn: error: ...\", naming the file and JSON path)\n"
    "  3  an internal error, a bug in ebnn (\"ebnn: internal error: ...\")";

}  // namespace ebnn::app

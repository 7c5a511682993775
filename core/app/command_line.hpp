#pragma once
// The command line the program was started with, as given (for the
// provenance of run folders).
#include <string>
#include <vector>

namespace ebnn::app {

/// argv of main, set before any command runs.
std::vector<std::string>& command_line();

}  // namespace ebnn::app

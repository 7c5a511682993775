#include "ebnn/exit_codes.hpp"

#include <filesystem>
#include <iostream>
#include <new>

#include "ebnn/error.hpp"

namespace ebnn {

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

int guarded(const std::string& program, const std::function<int()>& command) {
    try {
        return command();
    } catch (const Error& e) {
        std::cerr << program << ": error: " << e.what() << "\n";
    } catch (const std::filesystem::filesystem_error& e) {
        // A path the user gave or chose (run folder, cache folder) that
        // cannot be created, written or read: not a bug.
        std::cerr << program << ": error: " << describe(e) << "\n";
    } catch (const std::bad_alloc&) {
        std::cerr << program << ": internal error: out of memory (std::bad_alloc)\n";
        return kExitInternalError;
    } catch (const std::exception& e) {
        std::cerr << program << ": internal error: " << e.what() << "\n";
        return kExitInternalError;
    } catch (...) {
        std::cerr << program << ": internal error: unknown exception\n";
        return kExitInternalError;
    }
    return kExitUserError;
}

}  // namespace

int run_reporting_errors(const std::string& program, const std::function<int()>& command) {
    const int code = guarded(program, command);
    std::cout.flush();
    if (!std::cout && code != kExitInternalError) {
        std::cerr << program << ": error: cannot write the standard output\n";
        return kExitUserError;
    }
    return code;
}

}  // namespace ebnn

#pragma once
// Run a real program of the build on hostile input and look at what it did:
// exit code, stdout, stderr, and the files of a folder before and after.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ebnn::hostile {

struct Outcome {
    int exit_code = -1;  ///< 128 + signal if killed by a signal; -1 if it timed out
    std::string out;
    std::string err;
    bool timed_out = false;
};

/// Runs `program` with `args` in `cwd` (stdin from /dev/null), killing it
/// after `timeout_seconds`, so a hang fails the test instead of stalling it.
Outcome run(const std::filesystem::path& program, const std::vector<std::string>& args,
            const std::filesystem::path& cwd, int timeout_seconds = 60);

std::filesystem::path ebnn_program();      ///< <build>/bin/ebnn
std::filesystem::path cup_program();       ///< <build>/bin/ebnn-cup
std::filesystem::path source_dir();        ///< the repository root
std::filesystem::path test_plugin_dir();   ///< <build>/test-plugins

/// A fresh empty folder under the temp directory, removed on destruction.
struct ScratchDir {
    explicit ScratchDir(const std::string& name);
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::filesystem::path path;
    std::filesystem::path operator/(const std::string& name) const { return path / name; }
};

void write_file(const std::filesystem::path& file, const std::string& text);
std::string read_file(const std::filesystem::path& file);

/// examples/configs/quick.json cut to seconds: one seed, one thread, one
/// episode, a tiny mlp domain theory (both of quick's variants).
nlohmann::json small_experiment();

/// Every regular file under `dir` (relative path) with its contents, to
/// assert that a refused run wrote or changed nothing.
std::map<std::string, std::string> snapshot(const std::filesystem::path& dir);

}  // namespace ebnn::hostile

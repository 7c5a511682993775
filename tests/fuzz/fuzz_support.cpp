#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "ebnn/registry.hpp"

namespace fs = std::filesystem;

namespace ebnn::fuzz {

namespace {

void remove_scratch() {
    std::error_code ignored;
    fs::remove_all(scratch_dir(), ignored);
}

}  // namespace

const fs::path& scratch_dir() {
    static const fs::path dir = [] {
        std::string pattern = (fs::temp_directory_path() / "ebnn-fuzz.XXXXXX").string();
        if (!mkdtemp(pattern.data())) {
            std::perror("ebnn fuzz: mkdtemp");
            std::abort();
        }
        std::atexit(remove_scratch);
        return fs::path(pattern);
    }();
    return dir;
}

fs::path write_scratch(const std::string& name, std::string_view bytes) {
    const fs::path path = scratch_dir() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) {
        std::fprintf(stderr, "ebnn fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

PluginRegistry& registry() {
    // Never destroyed: the plugins' code must outlive every object they made.
    static PluginRegistry* const instance = new PluginRegistry();
    return *instance;
}

void abort_on_foreign_exception(const char* what_kind, const char* what) {
    std::fprintf(stderr, "\nebnn fuzz: hostile input raised %s, not an ebnn::Error: %s\n", what_kind, what);
    std::abort();
}

}  // namespace ebnn::fuzz

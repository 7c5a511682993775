#include "gnuplot.hpp"

#include <cstdlib>

#include <unistd.h>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"

namespace ebnn::app::gnuplot {

namespace fs = std::filesystem;

namespace {

fs::path find_gnuplot() {
    const char* path = std::getenv("PATH");
    const std::string dirs = path ? path : "";
    for (std::size_t start = 0; start <= dirs.size();) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path candidate = fs::path(dirs.substr(start, end - start)) / "gnuplot";
        if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
        start = end + 1;
    }
    throw Error("gnuplot not found in PATH (Debian: apt-get install gnuplot-nox)");
}

// A word for /bin/sh: in single quotes, a quote as '\''.
std::string shell_quoted(const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// From a script file, not a pipe: gnuplot stops reading at an error, and
// writing the rest into a closed pipe would end ebnn with SIGPIPE.
void run(const fs::path& gnuplot, const std::string& script, const fs::path& script_file) {
    write_file_atomically(script_file, script);
    const int status = std::system((shell_quoted(gnuplot.string()) + " " + shell_quoted(script_file.string())).c_str());
    std::error_code ec;
    fs::remove(script_file, ec);
    if (status != 0) throw Error("gnuplot failed (status " + std::to_string(status) + ")");
}

}  // namespace

std::string quoted(const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

std::string double_quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '\n') out += "\\n";
        else if (c == '"' || c == '\\') out += std::string("\\") + c;
        else out += c;
    }
    return out + "\"";
}

std::string terminal_for(const fs::path& out, int width, int height) {
    const std::string ext = out.extension().string();
    if (ext == ".png") return fmt::format("set terminal pngcairo size {},{} noenhanced font 'Sans,11'\n", width, height);
    if (ext == ".svg")
        return fmt::format("set terminal svg size {},{} noenhanced font 'Sans,11' background rgb 'white'\n", width,
                           height);
    throw Error(out.string() + ": --out must end in .png (pngcairo) or .svg");
}

void draw(const std::string& script, const fs::path& out, int width, int height) {
    const std::string terminal = terminal_for(out, width, height);  // a bad extension before gnuplot
    const fs::path gnuplot = find_gnuplot();
    // gnuplot writes a partial file beside the picture, renamed when complete.
    // (fmt, not string concatenation: GCC 12 warns falsely there, bug 105329.)
    const std::string name = out.filename().string();
    const fs::path partial = out.parent_path() / fmt::format(".{}.partial{}", name, out.extension().string());
    const fs::path script_file = out.parent_path() / fmt::format(".{}.partial.gp", name);
    std::error_code ec;
    try {
        run(gnuplot, terminal + "set output " + quoted(partial.string()) + "\n" + script, script_file);
        if (!fs::is_regular_file(partial) || fs::file_size(partial, ec) == 0)
            throw Error("gnuplot wrote no picture to " + partial.string());
    } catch (...) {
        fs::remove(partial, ec);
        throw;
    }
    fs::rename(partial, out);
}

}  // namespace ebnn::app::gnuplot

#pragma once
// Drawing with gnuplot for the commands that make pictures (plot,
// inspect-dt): string quoting, the terminal for an output file's
// extension, and running a script so that the picture appears complete or
// not at all.
#include <filesystem>
#include <string>

namespace ebnn::app::gnuplot {

/// A gnuplot string in single quotes (no escapes; a quote doubled).
std::string quoted(const std::string& text);
/// A gnuplot string in double quotes, where a line break becomes \n.
std::string double_quoted(const std::string& text);

/// "set terminal ..." for `out`: pngcairo for .png, svg for .svg; any other
/// extension throws Error naming the file.
std::string terminal_for(const std::filesystem::path& out, int width, int height);

/// Runs `script` (without terminal or output: they are prepended) with the
/// gnuplot found in PATH and puts the picture at `out`. Throws Error when
/// gnuplot is missing, fails or writes nothing.
void draw(const std::string& script, const std::filesystem::path& out, int width, int height);

}  // namespace ebnn::app::gnuplot

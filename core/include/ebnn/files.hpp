#pragma once
// Atomic file output: a reader sees the old file, the complete new one, or
// none; never a partial write.
#include <filesystem>
#include <string>
#include <string_view>

namespace ebnn {

/// Write to a temporary file beside `path`, flush to disk, then rename.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Whole file as bytes; throws Error naming the file.
std::string read_file(const std::filesystem::path& path);

}  // namespace ebnn

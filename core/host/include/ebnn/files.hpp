#pragma once
// Reading input files safely and writing output files atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace ebnn {

/// Largest file `read_file` reads unless the caller passes a smaller limit
/// (model files, rule files): 1 GiB. Config files have their own, smaller
/// limit (kMaxJsonFileBytes in json_schema.hpp).
inline constexpr std::uintmax_t kMaxReadFileBytes = std::uintmax_t{1} << 30;

/// Write to a temporary file beside `path`, flush to disk, then rename: a
/// reader sees the old file, the complete new one, or none; never a partial
/// write. Throws Error naming the file.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Whole file as bytes. Only regular files are read: a FIFO, a device, a
/// socket or a directory is refused without blocking on it, and so is a file
/// larger than `max_bytes`. Throws Error naming the file and the reason, e.g.
/// "x.json: not a regular file (a FIFO)".
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxReadFileBytes);

/// Throws Error, as read_file does, unless `path` is a regular file of at
/// most `max_bytes`; for code that hands the path to a library that would
/// open it blocking (dlopen of a FIFO never returns).
void require_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxReadFileBytes);

/// "64 MiB", "1 GiB", "1000 bytes": a byte count for messages.
std::string format_bytes(std::uintmax_t bytes);

}  // namespace ebnn

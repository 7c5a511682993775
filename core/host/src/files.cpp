#include "ebnn/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "ebnn/error.hpp"
#include "ebnn/random.hpp"

namespace ebnn {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
    namespace fs = std::filesystem;
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error("cannot write " + path.string() + ": cannot create " + dir.string() + ": " + ec.message());
    // Unique per process and call, so concurrent writers never share a temp file.
    static thread_local Rng rng(derive_seed(static_cast<std::uint64_t>(::getpid()), "tmpfile") ^
                                reinterpret_cast<std::uintptr_t>(&content));
    // At most 200 bytes of the name, so that the temporary's name stays within
    // NAME_MAX (255) whenever the final name does.
    std::string tmp_name = path.filename().string().substr(0, 200);  // (appending, not "." + name: GCC 12 -Wrestrict)
    tmp_name.insert(0, 1, '.');
    tmp_name += ".tmp" + std::to_string(rng.next());
    const fs::path tmp = dir / tmp_name;
    auto fail = [&](const char* what) {
        const std::string reason = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw Error("cannot write " + path.string() + ": " + what + ": " + reason);
    };
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("open");
    const char* data = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            ::close(fd);
            fail("write");
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
        ::close(fd);
        fail("fsync");
    }
    if (::close(fd) != 0) fail("close");
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
}

namespace {

// "a FIFO": what a file that is not a regular file is, for the message.
const char* file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

void require_regular(const std::filesystem::path& path, const struct stat& st, std::uintmax_t max_bytes) {
    if (!S_ISREG(st.st_mode))
        throw Error(path.string() + ": not a regular file (" + file_kind(st.st_mode) + ")");
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
        throw Error(path.string() + ": too large (" + std::to_string(st.st_size) + " bytes; the limit is " +
                    format_bytes(max_bytes) + ")");
}

struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
};

}  // namespace

std::string format_bytes(std::uintmax_t bytes) {
    constexpr std::uintmax_t kib = 1024;
    if (bytes >= kib * kib * kib && bytes % (kib * kib * kib) == 0) return std::to_string(bytes >> 30) + " GiB";
    if (bytes >= kib * kib && bytes % (kib * kib) == 0) return std::to_string(bytes >> 20) + " MiB";
    if (bytes >= kib && bytes % kib == 0) return std::to_string(bytes >> 10) + " KiB";
    return std::to_string(bytes) + " bytes";
}

void require_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw Error(path.string() + ": cannot open: " + std::strerror(errno));
    require_regular(path, st, max_bytes);
}

std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
    auto fail = [&](const char* what) {
        throw Error(path.string() + ": " + what + ": " + std::strerror(errno));
    };
    // stat first, so that a FIFO or a device is never opened at all (opening
    // a FIFO blocks until a writer appears; a device may act on open) ...
    require_regular_file(path, max_bytes);
    // ... and again on what was opened (without blocking), in case the path
    // was replaced in between.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) fail("cannot open");
    const FdCloser closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail("cannot read");
    require_regular(path, st, max_bytes);

    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(st.st_size));
    char buffer[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("cannot read");
        }
        if (n == 0) break;
        // The size can grow after fstat (or be 0, as in /proc): check as we go.
        if (bytes.size() + static_cast<std::size_t>(n) > max_bytes)
            throw Error(path.string() + ": too large (the limit is " + format_bytes(max_bytes) + ")");
        bytes.append(buffer, static_cast<std::size_t>(n));
    }
    return bytes;
}

}  // namespace ebnn

#include "ebnn/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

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
    std::string tmp_name = path.filename().string();  // (appending, not "." + name: GCC 12 -Wrestrict)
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

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot open " + path.string() + ": " + std::strerror(errno));
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) throw Error("cannot read " + path.string());
    return std::move(buffer).str();
}

}  // namespace ebnn

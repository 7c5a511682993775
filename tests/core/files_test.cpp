#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"

TEST_CASE("atomic writes replace the whole file and leave no temporaries") {
    const auto dir = std::filesystem::path(EBNN_BINARY_DIR) / "test-atomic";
    std::filesystem::remove_all(dir);
    const auto path = dir / "nested" / "result.json";
    ebnn::write_file_atomically(path, "first");
    CHECK(ebnn::read_file(path) == "first");
    ebnn::write_file_atomically(path, std::string(100000, 'x'));
    CHECK(ebnn::read_file(path).size() == 100000);
    int entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "nested")) ++entries;
    CHECK(entries == 1);
}

TEST_CASE("an unwritable destination is an error naming the file") {
    CHECK_THROWS_WITH(ebnn::write_file_atomically("/proc/ebnn-cannot/x.json", "data"),
                      Catch::Matchers::Contains("x.json"));
    CHECK_THROWS_AS(ebnn::read_file("/nonexistent/file"), ebnn::Error);
}

namespace {

// A fresh folder under the build tree for one test case.
std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(EBNN_BINARY_DIR) / ("test-files-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace

TEST_CASE("only regular files are read: a FIFO, a device or a folder is refused without blocking") {
    using Catch::Matchers::Contains;
    const auto dir = scratch("kinds");
    const auto fifo = dir / "config.json";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    // Opening a FIFO for reading would block until a writer comes: this must return at once.
    CHECK_THROWS_WITH(ebnn::read_file(fifo), Contains("config.json: not a regular file (a FIFO)"));
    CHECK_THROWS_WITH(ebnn::read_file("/dev/zero"), Contains("/dev/zero: not a regular file (a character device)"));
    CHECK_THROWS_WITH(ebnn::read_file(dir), Contains("not a regular file (a directory)"));
    CHECK_THROWS_WITH(ebnn::read_file(dir / "missing.json"),
                      Contains("missing.json: cannot open: No such file or directory"));
    CHECK_THROWS_AS(ebnn::read_file(fifo), ebnn::Error);
    CHECK_THROWS_WITH(ebnn::require_regular_file(fifo), Contains("config.json: not a regular file (a FIFO)"));
    ebnn::write_file_atomically(dir / "plain", "x");
    CHECK_NOTHROW(ebnn::require_regular_file(dir / "plain"));
}

TEST_CASE("a file larger than the limit is refused before it is read") {
    using Catch::Matchers::Contains;
    const auto dir = scratch("size");
    ebnn::write_file_atomically(dir / "small", "0123456789");
    CHECK(ebnn::read_file(dir / "small", 10) == "0123456789");
    CHECK_THROWS_WITH(ebnn::read_file(dir / "small", 9),
                      Contains("small: too large (10 bytes; the limit is 9 bytes)"));
    // A sparse file just over the default limit: refused from its size, not read.
    const auto big = dir / "big.ebnn";
    { std::ofstream touch(big); }
    std::filesystem::resize_file(big, ebnn::kMaxReadFileBytes + 1);
    CHECK_THROWS_WITH(ebnn::read_file(big), Contains("big.ebnn: too large") && Contains("the limit is 1 GiB"));
    CHECK(ebnn::format_bytes(std::uintmax_t{64} << 20) == "64 MiB");
    CHECK(ebnn::format_bytes(1000) == "1000 bytes");
}

TEST_CASE("an atomic write of a long file name works: the temporary's name stays within NAME_MAX") {
    const auto dir = scratch("long-name");
    const std::string name(250, 'n');
    ebnn::write_file_atomically(dir / name, "data");
    CHECK(ebnn::read_file(dir / name) == "data");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
    CHECK(entries == 1);
    // A name that is itself too long is an error naming it.
    CHECK_THROWS_WITH(ebnn::write_file_atomically(dir / std::string(300, 'x'), "data"),
                      Catch::Matchers::Contains("xxxx") && Catch::Matchers::Contains("File name too long"));
}

#include <catch2/catch.hpp>

#include <filesystem>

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

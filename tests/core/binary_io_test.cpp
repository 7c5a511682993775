#include <catch2/catch.hpp>

#include <cstdint>
#include <sstream>

#include "ebnn/binary_io.hpp"
#include "ebnn/error.hpp"

using Catch::Matchers::Contains;

namespace {

std::istringstream matrix_header(std::int64_t rows, std::int64_t cols) {
    std::ostringstream out;
    ebnn::binary::write<std::int64_t>(out, rows);
    ebnn::binary::write<std::int64_t>(out, cols);
    return std::istringstream(out.str());
}

}  // namespace

TEST_CASE("binary matrices round-trip exactly") {
    const ebnn::Matrix m = (ebnn::Matrix(2, 3) << 1.0, -2.5, 3e-300, 0.1, 1e300, -0.0).finished();
    std::stringstream io;
    ebnn::binary::write_matrix(io, m);
    const ebnn::Matrix back = ebnn::binary::read_matrix(io);
    CHECK(back == m);
    CHECK_NOTHROW(ebnn::binary::expect_end(io));
}

// An empty matrix of 0 x 2^40 holds no doubles, so a product bound alone lets
// it through; every loop over its columns (allFinite, a shape check) then runs
// 2^40 times. The fuzzer found this as a hang in the nearest plugin's loader.
TEST_CASE("a matrix header is refused when either dimension exceeds the limit, even with no elements") {
    const std::int64_t huge = std::int64_t{1} << 40;
    for (auto [rows, cols] : {std::pair{std::int64_t{0}, huge}, std::pair{huge, std::int64_t{0}},
                              std::pair{std::int64_t{-1}, std::int64_t{2}}, std::pair{huge, huge}}) {
        auto in = matrix_header(rows, cols);
        CHECK_THROWS_MATCHES(ebnn::binary::read_matrix(in, 1000), ebnn::ModelFileError,
                             Catch::Matchers::Message("model payload holds a matrix of implausible size " +
                                                      std::to_string(rows) + " x " + std::to_string(cols)));
    }
    auto empty = matrix_header(0, 1000);
    CHECK(ebnn::binary::read_matrix(empty, 1000).cols() == 1000);
}

TEST_CASE("a matrix cut short is refused") {
    auto in = matrix_header(2, 2);
    CHECK_THROWS_WITH(ebnn::binary::read_matrix(in), Contains("ends inside a matrix"));
}

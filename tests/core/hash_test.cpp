#include <catch2/catch.hpp>

#include <string_view>

#include "ebnn/hash.hpp"

using namespace std::string_view_literals;

// The published 64-bit FNV-1a test vectors (Fowler, Noll, Vo: "FNV test
// vectors", isthe.com/chongo/tech/comp/fnv). Model-file checksums and every
// seeded stream depend on these values.
TEST_CASE("fnv1a gives the published 64-bit FNV-1a values") {
    CHECK(ebnn::fnv1a("") == 0xcbf29ce484222325ull);
    CHECK(ebnn::fnv1a("a") == 0xaf63dc4c8601ec8cull);
    CHECK(ebnn::fnv1a("b") == 0xaf63df4c8601f1a5ull);
    CHECK(ebnn::fnv1a("fo") == 0x08985907b541d342ull);
    CHECK(ebnn::fnv1a("foo") == 0xdcb27518fed9d577ull);
    CHECK(ebnn::fnv1a("foobar") == 0x85944171f73967e8ull);
    CHECK(ebnn::fnv1a("\0"sv) == 0xaf63bd4c8601b7dfull);
}

TEST_CASE("fnv1a hashes bytes, not signed chars") {
    CHECK(ebnn::fnv1a("\xff") == 0xaf64724c8602eb6eull);
}

TEST_CASE("fnv1a continues from a seed as if the bytes were joined") {
    CHECK(ebnn::fnv1a("bar", ebnn::fnv1a("foo")) == ebnn::fnv1a("foobar"));
    CHECK(ebnn::fnv1a("", 12345) == 12345);
}

static_assert(ebnn::fnv1a("a") == 0xaf63dc4c8601ec8cull, "fnv1a is usable at compile time");

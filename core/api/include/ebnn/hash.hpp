#pragma once
// The one non-cryptographic hash of the framework: 64-bit FNV-1a (Fowler,
// Noll, Vo; draft-eastlake-fnv). It names random streams (random.cpp),
// checksums model files and keys the domain-theory store, so its output is
// part of the file formats and of every seeded result: never change it.
#include <cstdint>
#include <string_view>

namespace ebnn {

inline constexpr std::uint64_t kFnvOffsetBasis = 0xCBF29CE484222325ull;
inline constexpr std::uint64_t kFnvPrime = 0x100000001B3ull;

/// FNV-1a of `bytes`; `seed` continues a hash computed over earlier bytes.
constexpr std::uint64_t fnv1a(std::string_view bytes, std::uint64_t seed = kFnvOffsetBasis) noexcept {
    std::uint64_t h = seed;
    for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * kFnvPrime;
    return h;
}

}  // namespace ebnn

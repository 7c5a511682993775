#pragma once
// Deterministic random numbers, identical on every platform and standard
// library (std::*_distribution is not). One seed per run, split into named
// streams: derive_seed(run_seed, "exploration").
#include <array>
#include <cstdint>
#include <string_view>
#include <utility>

#include "ebnn/types.hpp"

namespace ebnn {

/// Seed of the stream `name` of the run seeded with `root`.
std::uint64_t derive_seed(std::uint64_t root, std::string_view name);

/// xoshiro256** seeded by SplitMix64.
class Rng {
public:
    explicit Rng(std::uint64_t seed);
    std::uint64_t next();
    double uniform();                       ///< [0, 1)
    double uniform(double lo, double hi);   ///< [lo, hi)
    double normal();                        ///< standard normal (Box-Muller)
    std::uint64_t below(std::uint64_t n);   ///< uniform in [0, n), unbiased; n = 0 throws
    /// Fisher-Yates shuffle of [first, last).
    template <class It>
    void shuffle(It first, It last) {
        for (auto n = last - first; n > 1; --n)
            std::swap(first[n - 1], first[static_cast<decltype(n)>(below(static_cast<std::uint64_t>(n)))]);
    }

    /// The generator's whole state, so that a stream can be saved and resumed
    /// exactly (a model file that refits like the original). An all-zero
    /// state is not a xoshiro state and is refused (std::invalid_argument).
    using State = std::array<std::uint64_t, 4>;
    State state() const { return s_; }
    static Rng from_state(const State& state);

private:
    Rng() = default;
    State s_{};
};

}  // namespace ebnn

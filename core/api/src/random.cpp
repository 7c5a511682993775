#include "ebnn/random.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ebnn/hash.hpp"

namespace ebnn {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

__extension__ typedef unsigned __int128 uint128;

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

std::uint64_t derive_seed(std::uint64_t root, std::string_view name) {
    std::uint64_t state = root ^ fnv1a(name);
    splitmix64(state);
    return splitmix64(state);
}

Rng::Rng(std::uint64_t seed) {
    for (auto& word : s_) word = splitmix64(seed);
}

Rng Rng::from_state(const State& state) {
    if (state == State{}) throw std::invalid_argument("Rng::from_state: the all-zero state is not a valid state");
    Rng rng;
    rng.s_ = state;
    return rng;
}

std::uint64_t Rng::next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double Rng::normal() {
    double u = uniform();
    while (u <= 0.0) u = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * uniform());
}

std::uint64_t Rng::below(std::uint64_t n) {
    // An empty range has no value to return (and (0 - n) % n would divide
    // by zero: SIGFPE): the caller's bug, reported as such.
    if (n == 0) throw std::invalid_argument("Rng::below(0): no value in an empty range");
    // Lemire's rejection: unbiased for every n.
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
        const uint128 m = static_cast<uint128>(next()) * n;
        if (static_cast<std::uint64_t>(m) >= threshold) return static_cast<std::uint64_t>(m >> 64);
    }
}

}  // namespace ebnn

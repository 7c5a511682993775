#pragma once
// Hand-made run results for the claims tests.
#include <cstdint>
#include <string>
#include <vector>

#include "ebnn/experiment/results.hpp"

namespace ebnn::test {

/// A run with these test successes, `steps` training steps in every episode.
inline experiment::RunResult run(const std::string& variant, std::uint64_t seed, std::vector<double> success, int steps = 10) {
    experiment::RunResult r;
    r.variant = variant;
    r.seed = seed;
    for (std::size_t i = 0; i < success.size(); ++i) {
        experiment::EpisodeRecord e;
        e.episode = static_cast<int>(i + 1);
        e.steps = steps;
        e.test_success = success[i];
        r.episodes.push_back(e);
    }
    return r;
}

}  // namespace ebnn::test

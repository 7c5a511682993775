#pragma once
// The benchmark's cells (nets x batch sizes x operations), read from
// bench/cases.json, the file torch_peer.py reads too.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "measure.hpp"

namespace ebnn::bench {

struct NetCase {
    std::string name;
    long input = 0, hidden = 0, output = 0;
};

struct FitCase {
    long batch_size = 32;
    std::string optimizer = "adam";
    double learning_rate = 0.01;
    double slope_weight = 1.0;
};

struct Cases {
    std::vector<NetCase> nets;
    std::vector<long> batches;
    std::vector<std::string> ops;
    FitCase fit;
    Budget budget;        ///< the full run's
    double quick_seconds = 0.03;
    std::uint64_t seed = 0;
};

/// Throws ebnn::ConfigError naming the file and the JSON path on bad input.
Cases load_cases(const std::filesystem::path& file);

}  // namespace ebnn::bench

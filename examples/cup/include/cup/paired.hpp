#pragma once
// EBNN against backprop repeat by repeat: the paired difference of a measure
// with its 95 % bootstrap interval and the Wilcoxon signed-rank p-value
// (ebnn::experiment statistics, docs/statistics.md), and the protocol's
// verdict (examples/paper/README.md, "Protocol for the 30-seed results").
#include <cstddef>
#include <string>
#include <vector>

#include "cup/experiment.hpp"
#include "ebnn/experiment/claims.hpp"
#include "ebnn/experiment/statistics.hpp"

namespace ebnn::cup {

enum class Measure { accuracy, rms };
const char* to_string(Measure measure);

struct PairedDifference {
    int pairs = 0;                   ///< repeats both rows ran
    double mean = 0.0;               ///< mean of (variant - baseline) over the pairs
    experiment::Interval ci95;       ///< percentile bootstrap of that mean, pairs resampled
    experiment::WilcoxonResult wilcoxon;  ///< two-sided signed-rank test of the differences
};

/// `variant` minus `baseline` over the repeats both hold, matched by repeat
/// number (not by position); a repeat only one of them holds is left out.
/// Throws Error when no repeat matches, when a row holds a repeat twice, or
/// when a matched pair was not trained on the same objects from the same
/// initial weights (RepeatResult::training_data, init_seed): then it is no pair.
PairedDifference paired_difference(const ResultRow& variant, const ResultRow& baseline, Measure measure);

/// One scenario against backprop at one n.
struct PairedRow {
    std::string method;
    std::size_t n = 0;
    PairedDifference accuracy, rms;
    /// The protocol's verdict on "more accurate than backprop" from the
    /// accuracy difference's interval (experiment::claim_verdict, greater, margin 0.05).
    experiment::ClaimVerdict more_accurate = experiment::ClaimVerdict::inconclusive;
};

/// Every scenario of `results` against "backprop", in the order of its rows.
std::vector<PairedRow> paired_vs_backprop(const ExperimentResults& results);

}  // namespace ebnn::cup

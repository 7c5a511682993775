#pragma once
// EBNN against backprop repeat by repeat: the paired difference of a measure
// with its 95 % bootstrap interval and the Wilcoxon signed-rank p-value
// (ebnn::experiment statistics, docs/statistics.md), and the protocol's
// verdict (examples/paper/README.md, "Protocol for the 30-seed results").
#include <cstddef>
#include <string>
#include <vector>

#include "cup/experiment.hpp"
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

/// The protocol's verdict on "variant > baseline" from the paired interval:
/// holds when it lies above 0; does not hold when it lies below 0 or within
/// ±margin of 0; inconclusive otherwise (tested in this order).
enum class Verdict { holds, does_not_hold, inconclusive };
Verdict verdict_greater(const experiment::Interval& ci95, double margin = 0.05);
const char* to_string(Verdict verdict);  ///< "holds", "does not hold", "inconclusive"

/// One scenario against backprop at one n.
struct PairedRow {
    std::string method;
    std::size_t n = 0;
    PairedDifference accuracy, rms;
    Verdict more_accurate = Verdict::inconclusive;  ///< verdict_greater on the accuracy difference
};

/// Every scenario of `results` against "backprop", in the order of its rows.
std::vector<PairedRow> paired_vs_backprop(const ExperimentResults& results);

}  // namespace ebnn::cup

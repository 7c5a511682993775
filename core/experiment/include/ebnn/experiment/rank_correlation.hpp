#pragma once
// Spearman's rank correlation: Pearson's correlation of the ranks, ties
// given their mean rank (Spearman 1904; the tie rule of scipy.stats.spearmanr).
#include <span>
#include <vector>

namespace ebnn::experiment {

/// Ranks 1..n of `values`, ties their mean rank.
std::vector<double> mean_ranks(std::span<const double> values);

/// rho in [-1, 1]; NaN for fewer than 2 pairs or when either side is constant.
/// Throws std::invalid_argument if the spans differ in size.
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace ebnn::experiment

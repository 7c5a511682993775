#pragma once
// Statistics over runs for the summary: the mean with a seeded percentile
// bootstrap interval, the median, and the Wilcoxon signed-rank test of
// paired differences. Outcomes of RL runs are often bimodal (a run takes off
// or stays near zero), so the summary reports intervals over runs rather
// than point means (Agarwal et al. 2021, "Deep RL at the Edge of the
// Statistical Precipice"). Every function is deterministic: the bootstrap
// draws from a fixed seed with ebnn::Rng, identical on every platform.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace ebnn::experiment {

/// A closed interval [lo, hi].
struct Interval {
    double lo = 0.0;
    double hi = 0.0;
};

/// The percentile bootstrap of the mean: `resamples` resamples of the values
/// with replacement (each of the same size), the mean of each, and the
/// (1 - confidence)/2 and (1 + confidence)/2 quantiles of those means
/// (linear interpolation between order statistics, "type 7").
struct BootstrapSettings {
    int resamples = 10000;
    double confidence = 0.95;
    /// Fixed, so that the same runs always give the same summary.
    std::uint64_t seed = 0x45424e4e53554d4dULL;  // "EBNNSUMM"
};

double mean(std::span<const double> values);    ///< 0 values: throws std::invalid_argument
double median(std::span<const double> values);  ///< 0 values: throws std::invalid_argument

/// The bootstrap interval of the mean of `values` (at least one value; one
/// value, or all equal: the interval is that value).
Interval bootstrap_mean_interval(std::span<const double> values, const BootstrapSettings& settings = {});

/// The percentile bootstrap of any statistic of `n` items (n >= 1): each
/// resample is n indices drawn with replacement, in the same order of draws
/// as bootstrap_mean_interval (so the mean gives the same interval). For
/// statistics that are not a mean of per-item values, e.g. a ratio of means
/// over paired runs.
Interval bootstrap_interval(std::size_t n, const std::function<double(std::span<const std::size_t>)>& statistic,
                            const BootstrapSettings& settings = {});

/// The two-sided Wilcoxon signed-rank test of "the differences are
/// symmetric about 0". Zero differences are dropped (Wilcoxon's method);
/// the others are ranked by magnitude (ties get their mean rank).
struct WilcoxonResult {
    enum class Method {
        none,    ///< no nonzero difference: p = 1
        exact,   ///< the exact null distribution of W+ (n <= 50, no zeros, no ties)
        normal,  ///< normal approximation with the tie correction of the variance, no continuity correction
    } method = Method::none;
    int n = 0;           ///< nonzero differences
    double w_plus = 0;   ///< sum of the ranks of the positive differences
    double p_value = 1;  ///< two-sided
};
WilcoxonResult wilcoxon_signed_rank(std::span<const double> differences);

/// "exact", "normal" or "none".
const char* to_string(WilcoxonResult::Method method);

}  // namespace ebnn::experiment

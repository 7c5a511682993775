#include "ebnn/experiment/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <boost/math/distributions/normal.hpp>

#include "ebnn/random.hpp"

namespace ebnn::experiment {

namespace {

void require_values(std::span<const double> values, const char* what) {
    if (values.empty()) throw std::invalid_argument(std::string(what) + " of no values");
}

// Quantile of sorted values with linear interpolation between order
// statistics (Hyndman and Fan 1996, type 7; R's and numpy's default).
double quantile_of_sorted(const std::vector<double>& sorted, double p) {
    const double h = p * static_cast<double>(sorted.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(h));
    if (below + 1 >= sorted.size()) return sorted.back();
    return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

// Ranks 1..n of the magnitudes, ties given their mean rank; also the tie
// term sum(t^3 - t) over groups of t equal magnitudes.
std::vector<double> magnitude_ranks(const std::vector<double>& d, double& tie_term) {
    std::vector<std::size_t> order(d.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(d[a]) < std::abs(d[b]); });
    std::vector<double> ranks(d.size());
    tie_term = 0;
    for (std::size_t first = 0; first < order.size();) {
        std::size_t last = first;
        while (last + 1 < order.size() && std::abs(d[order[last + 1]]) == std::abs(d[order[first]])) ++last;
        const double mean_rank = (static_cast<double>(first + last) + 2.0) / 2.0;
        for (std::size_t k = first; k <= last; ++k) ranks[order[k]] = mean_rank;
        const double t = static_cast<double>(last - first + 1);
        tie_term += t * t * t - t;
        first = last + 1;
    }
    return ranks;
}

// Two-sided exact p-value of W+ = w with n untied nonzero differences:
// under the null each rank is positive with probability 1/2 independently,
// so P(W+ = k) = (number of subsets of {1..n} summing to k) / 2^n.
double exact_p(int n, int w) {
    const int max_sum = n * (n + 1) / 2;
    std::vector<double> count(static_cast<std::size_t>(max_sum) + 1, 0.0);  // exact: counts < 2^50
    count[0] = 1;
    for (int rank = 1; rank <= n; ++rank)
        for (int k = rank * (rank + 1) / 2; k >= rank; --k) count[k] += count[k - rank];
    const double total = std::ldexp(1.0, n);
    double at_most = 0, at_least = 0;
    for (int k = 0; k <= max_sum; ++k) (k <= w ? at_most : at_least) += count[k];
    at_least += count[w];
    return std::min(1.0, 2.0 * std::min(at_most, at_least) / total);
}

}  // namespace

double mean(std::span<const double> values) {
    require_values(values, "mean");
    double sum = 0;
    for (double v : values) sum += v;
    return sum / static_cast<double>(values.size());
}

double median(std::span<const double> values) {
    require_values(values, "median");
    std::vector<double> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end());
    return quantile_of_sorted(sorted, 0.5);
}

Interval bootstrap_mean_interval(std::span<const double> values, const BootstrapSettings& settings) {
    require_values(values, "bootstrap interval");
    if (settings.resamples < 1 || !(settings.confidence > 0 && settings.confidence < 1))
        throw std::invalid_argument("bootstrap: resamples must be positive and confidence in (0, 1)");
    Rng rng(settings.seed);
    std::vector<double> means(static_cast<std::size_t>(settings.resamples));
    std::vector<double> resample(values.size());
    for (auto& m : means) {
        for (auto& v : resample) v = values[rng.below(values.size())];
        m = mean(resample);
    }
    std::sort(means.begin(), means.end());
    const double tail = (1.0 - settings.confidence) / 2.0;
    return {quantile_of_sorted(means, tail), quantile_of_sorted(means, 1.0 - tail)};
}

Interval bootstrap_interval(std::size_t n, const std::function<double(std::span<const std::size_t>)>& statistic,
                            const BootstrapSettings& settings) {
    if (n == 0) throw std::invalid_argument("bootstrap interval of no values");
    if (settings.resamples < 1 || !(settings.confidence > 0 && settings.confidence < 1))
        throw std::invalid_argument("bootstrap: resamples must be positive and confidence in (0, 1)");
    Rng rng(settings.seed);
    std::vector<double> values(static_cast<std::size_t>(settings.resamples));
    std::vector<std::size_t> resample(n);
    for (auto& v : values) {
        for (auto& i : resample) i = static_cast<std::size_t>(rng.below(n));
        v = statistic(resample);
    }
    std::sort(values.begin(), values.end());
    const double tail = (1.0 - settings.confidence) / 2.0;
    return {quantile_of_sorted(values, tail), quantile_of_sorted(values, 1.0 - tail)};
}

WilcoxonResult wilcoxon_signed_rank(std::span<const double> differences) {
    std::vector<double> nonzero;
    for (double d : differences)
        if (d != 0) nonzero.push_back(d);
    WilcoxonResult out;
    out.n = static_cast<int>(nonzero.size());
    if (nonzero.empty()) return out;
    double tie_term = 0;
    const auto ranks = magnitude_ranks(nonzero, tie_term);
    for (std::size_t i = 0; i < nonzero.size(); ++i)
        if (nonzero[i] > 0) out.w_plus += ranks[i];
    const double n = out.n;
    const bool had_zeros = nonzero.size() < differences.size();
    if (out.n <= 50 && !had_zeros && tie_term == 0) {
        out.method = WilcoxonResult::Method::exact;
        out.p_value = exact_p(out.n, static_cast<int>(out.w_plus));
        return out;
    }
    out.method = WilcoxonResult::Method::normal;
    const double variance = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0;
    if (variance <= 0) return out;  // cannot happen with a nonzero difference; p = 1
    const double z = std::abs(out.w_plus - n * (n + 1) / 4.0) / std::sqrt(variance);
    out.p_value = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), z)));
    return out;
}

const char* to_string(WilcoxonResult::Method method) {
    switch (method) {
        case WilcoxonResult::Method::exact: return "exact";
        case WilcoxonResult::Method::normal: return "normal";
        case WilcoxonResult::Method::none: break;
    }
    return "none";
}

}  // namespace ebnn::experiment

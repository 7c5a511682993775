// statistics.hpp: the Wilcoxon signed-rank test against SciPy's values
// (scipy.stats.wilcoxon, SciPy 1.10, computed once offline; the exact case
// is also worked by hand below), and properties of the bootstrap interval.
#include <catch2/catch.hpp>

#include <vector>

#include "ebnn/experiment/statistics.hpp"

using namespace ebnn::experiment;
using Method = WilcoxonResult::Method;

TEST_CASE("Wilcoxon exact p-value for small untied samples matches SciPy") {
    // Ranks of |d|: 0.02:1 0.05:2 0.08:3 0.12:4 0.19:5 0.27:6 0.31:7 0.44:8;
    // the negatives have ranks 2 and 3, so W- = 5, W+ = 31. Of the 2^8 = 256
    // sign patterns, 10 have a rank sum <= 5 (sums 0,1,2: one each; 3, 4: two
    // each; 5: three), so p = 2 * 10 / 256 = 0.078125
    // (scipy.stats.wilcoxon(d) -> statistic 5.0, pvalue 0.078125).
    const std::vector<double> d{0.12, -0.05, 0.31, 0.27, -0.08, 0.44, 0.19, 0.02};
    const auto w = wilcoxon_signed_rank(d);
    CHECK(w.method == Method::exact);
    CHECK(w.n == 8);
    CHECK(w.w_plus == 31.0);
    CHECK(w.p_value == Approx(0.078125).epsilon(1e-12));
    // wilcoxon([1, 2, 3]) -> pvalue 0.25: all of 8 patterns but one is as extreme
    CHECK(wilcoxon_signed_rank(std::vector<double>{1.0, 2.0, 3.0}).p_value == Approx(0.25));
    // wilcoxon([-1.5, 2.5]) -> pvalue 1.0 (clipped)
    CHECK(wilcoxon_signed_rank(std::vector<double>{-1.5, 2.5}).p_value == 1.0);
}

TEST_CASE("Wilcoxon normal approximation with zeros and ties matches SciPy") {
    // wilcoxon(d, method='approx') -> statistic 6.0, pvalue 0.02759779825444099:
    // two zeros dropped, ties among 0.1 (three) and 0.3 (three) correct the variance.
    const std::vector<double> d{0, 0.1, 0.1, -0.2, 0.3, 0.3, 0.3, -0.1, 0.4, 0.5, 0, 0.6};
    const auto w = wilcoxon_signed_rank(d);
    CHECK(w.method == Method::normal);
    CHECK(w.n == 10);
    CHECK(w.p_value == Approx(0.02759779825444099).epsilon(1e-9));
}

TEST_CASE("Wilcoxon with more than 50 differences uses the normal approximation, as SciPy") {
    // d = [(i*7 % 61 - 20) + 0.5 for i in range(1, 61)]: 60 values, 41 distinct
    // magnitudes; wilcoxon(d) -> statistic 370.5, pvalue 6.10666336943469e-05.
    std::vector<double> d;
    for (int i = 1; i <= 60; ++i) d.push_back((i * 7 % 61 - 20) + 0.5);
    const auto w = wilcoxon_signed_rank(d);
    CHECK(w.method == Method::normal);
    CHECK(w.p_value == Approx(6.10666336943469e-05).epsilon(1e-9));
}

TEST_CASE("Wilcoxon of identical samples has p = 1 and no method") {
    const auto w = wilcoxon_signed_rank(std::vector<double>{0, 0, 0, 0});
    CHECK(w.method == Method::none);
    CHECK(w.n == 0);
    CHECK(w.p_value == 1.0);
}

TEST_CASE("mean and median") {
    CHECK(mean(std::vector<double>{1, 2, 6}) == 3.0);
    CHECK(median(std::vector<double>{5, 1, 3}) == 3.0);
    CHECK(median(std::vector<double>{4, 1, 3, 2}) == 2.5);
    CHECK_THROWS_AS(mean(std::vector<double>{}), std::invalid_argument);
    CHECK_THROWS_AS(bootstrap_mean_interval(std::vector<double>{}), std::invalid_argument);
}

namespace {

// A bimodal sample like RL outcomes: runs take off (near 0.8) or stay at 0.
std::vector<double> bimodal(int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(i % 3 == 0 ? 0.0 : 0.7 + 0.01 * (i % 7));
    return v;
}

}  // namespace

TEST_CASE("the bootstrap interval contains the mean, is deterministic and widens with fewer runs") {
    for (int n : {2, 3, 5, 12, 40}) {
        const auto v = bimodal(n);
        const auto ci = bootstrap_mean_interval(v);
        INFO("n = " << n);
        CHECK(ci.lo <= mean(v));
        CHECK(mean(v) <= ci.hi);
        CHECK(ci.lo >= 0.0);
        CHECK(ci.hi <= 0.76);
        const auto again = bootstrap_mean_interval(v);
        CHECK(again.lo == ci.lo);
        CHECK(again.hi == ci.hi);
    }
    const auto wide = bootstrap_mean_interval(bimodal(6));
    const auto narrow = bootstrap_mean_interval(bimodal(60));
    CHECK(wide.hi - wide.lo > 2 * (narrow.hi - narrow.lo));
}

TEST_CASE("the bootstrap interval of equal values is that value") {
    const auto zero = bootstrap_mean_interval(std::vector<double>{0, 0, 0, 0, 0});
    CHECK(zero.lo == 0.0);
    CHECK(zero.hi == 0.0);
    const auto one = bootstrap_mean_interval(std::vector<double>{0.35});
    CHECK(one.lo == 0.35);
    CHECK(one.hi == 0.35);
}

TEST_CASE("a higher confidence gives a wider bootstrap interval") {
    const auto v = bimodal(10);
    BootstrapSettings narrow;
    narrow.confidence = 0.5;
    const auto ci50 = bootstrap_mean_interval(v, narrow);
    const auto ci95 = bootstrap_mean_interval(v);
    CHECK(ci95.lo < ci50.lo);
    CHECK(ci50.hi < ci95.hi);
}

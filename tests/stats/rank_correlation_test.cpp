// Spearman's rank correlation against hand-computed values (scipy.stats.spearmanr agrees).
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "ebnn/experiment/rank_correlation.hpp"

using ebnn::experiment::mean_ranks;
using ebnn::experiment::spearman;

TEST_CASE("mean ranks: ties get the mean of their ranks") {
    const std::vector<double> v{5, 6, 7, 8, 7};
    CHECK(mean_ranks(v) == std::vector<double>{1, 2, 3.5, 5, 3.5});
}

TEST_CASE("spearman: monotone, reversed, tied and degenerate samples") {
    const std::vector<double> x{1, 2, 3, 4, 5};
    CHECK(spearman(x, std::vector<double>{1, 4, 9, 16, 25}) == Approx(1.0));
    CHECK(spearman(x, std::vector<double>{9, 7, 3, 2, -1}) == Approx(-1.0));
    // ranks of y: 1, 2, 3.5, 5, 3.5: rho = 8 / sqrt(10 * 9.5)
    CHECK(spearman(x, std::vector<double>{5, 6, 7, 8, 7}) == Approx(8.0 / std::sqrt(95.0)));
    CHECK(std::isnan(spearman(x, std::vector<double>{2, 2, 2, 2, 2})));
    CHECK(std::isnan(spearman(std::vector<double>{1}, std::vector<double>{2})));
    CHECK_THROWS_AS(spearman(x, std::vector<double>{1, 2}), std::invalid_argument);
}

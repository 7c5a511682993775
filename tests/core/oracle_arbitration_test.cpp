// The oracle arbitration: LOB*'s formula with the true slope error in place of delta.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/oracle_arbitration.hpp"

using namespace ebnn;

TEST_CASE("oracle arbitration: alpha = max(0, 1 - e/e_max) from the true slope error") {
    const OracleArbitration oracle(2.0);
    CHECK(oracle.needs_true_slope_error());
    CHECK(oracle.alpha_given_slope_error(0.7, 0.0) == 1.0);  // a perfect slope, whatever delta
    CHECK(oracle.alpha_given_slope_error(0.0, 1.0) == Approx(0.5));
    CHECK(oracle.alpha_given_slope_error(0.0, 2.0) == 0.0);
    CHECK(oracle.alpha_given_slope_error(0.0, 5.0) == 0.0);
    CHECK_THROWS_AS(oracle.alpha(0.1), Error);  // delta alone is not enough
    CHECK(oracle.describe() == "oracle(slope_error_max=2)");
}

TEST_CASE("oracle arbitration: made from its settings, its parameter range-checked") {
    ArbitrationSettings s;
    s.policy = ArbitrationSettings::Policy::oracle;
    s.slope_error_max = 0.5;
    const auto policy = make_arbitration(s);
    CHECK(policy->needs_true_slope_error());
    CHECK(policy->alpha_given_slope_error(1.0, 0.25) == Approx(0.5));
    s.slope_error_max = 0.0;
    CHECK_THROWS_AS(make_arbitration(s), ConfigError);
}

TEST_CASE("the other policies ignore the true slope error") {
    const LobStar lob(0.5);
    CHECK_FALSE(lob.needs_true_slope_error());
    CHECK(lob.alpha_given_slope_error(0.25, 100.0) == lob.alpha(0.25));
}

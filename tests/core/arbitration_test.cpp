#include <catch2/catch.hpp>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"

using Catch::Matchers::Contains;

TEST_CASE("LOB* follows paper Eq. 1 on hand-computed cases") {
    const ebnn::LobStar lob(0.5);
    CHECK(lob.alpha(0.0) == Approx(1.0));
    CHECK(lob.alpha(0.125) == Approx(0.75));
    CHECK(lob.alpha(0.25) == Approx(0.5));
    CHECK(lob.alpha(0.5) == Approx(0.0));
    CHECK(lob.alpha(2.0) == 0.0);  // clipped at zero, never negative
    CHECK_THROWS_AS(ebnn::LobStar(0.0), ebnn::ConfigError);
    CHECK_THROWS_AS(ebnn::LobStar(-1.0), ebnn::ConfigError);
}

TEST_CASE("static alpha ignores the error, induction is always zero") {
    const ebnn::StaticAlpha fixed(0.3);
    CHECK(fixed.alpha(0.0) == Approx(0.3));
    CHECK(fixed.alpha(100.0) == Approx(0.3));
    const ebnn::PureInduction induction;
    CHECK(induction.alpha(0.0) == 0.0);
    CHECK_THROWS_AS(ebnn::StaticAlpha(-0.1), ebnn::ConfigError);
}

TEST_CASE("arbitration policies are built from typed settings, range errors naming the context") {
    using Policy = ebnn::ArbitrationSettings::Policy;
    const auto lob = ebnn::make_arbitration(ebnn::ArbitrationSettings{Policy::lob_star, 0.2, 0.0});
    CHECK(lob->alpha(0.1) == Approx(0.5));
    CHECK(lob->describe() == "LOB*(delta_max=0.2)");
    CHECK(ebnn::make_arbitration(ebnn::ArbitrationSettings{Policy::static_alpha, 0.0, 0.3})->alpha(9.0) == Approx(0.3));
    CHECK(ebnn::make_arbitration(ebnn::ArbitrationSettings{Policy::induction, 0.0, 0.0})->alpha(0.0) == 0.0);
    CHECK_THROWS_WITH(ebnn::make_arbitration(ebnn::ArbitrationSettings{Policy::lob_star, 0.0, 0.0}, "exp.json: /arbitration"),
                      Contains("exp.json: /arbitration") && Contains("delta_max"));
    CHECK_THROWS_AS(ebnn::make_arbitration(ebnn::ArbitrationSettings{Policy::static_alpha, 0.0, -1.0}),
                    ebnn::ConfigError);
}

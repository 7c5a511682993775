// Networks trained from a rule file (scenario theory "rules"): they learn
// the rule file's concepts, defects included (the missing Styrofoam rule,
// the wrong holds_liquid rule), so EBNN meets the same imperfect theories as
// symbolic EBL; a rule file that makes a head true of no object and a
// scenario that mixes up "theory" and "rules" are refused; adding such
// scenarios leaves every other result of the experiment as it was.
#include <catch2/catch.hpp>

#include "cup/domain_theory.hpp"
#include "cup/experiment.hpp"
#include "cup_test_support.hpp"

using namespace ebnn;
using namespace ebnn::cup;
using Catch::Matchers::Contains;

namespace {

TheoryConcepts concepts_of(const std::string& file) {
    const auto path = std::filesystem::path(EBNN_CUP_SOURCE_DIR) / file;
    return rule_concepts(std::make_shared<const HornTheory>(HornTheory::load(path, feature_list())), file);
}

CupObject styrofoam_cup() { return {false, false, true, true, Color::green, true, true, false}; }
CupObject open_without_flat_bottom() { return {true, true, false, false, Color::red, true, false, false}; }

}  // namespace

TEST_CASE("rule concepts are what the rule file proves, defects included") {
    const auto right = concepts_of("cup.rules");
    const auto missing = concepts_of("cup-missing.rules");
    const auto wrong = concepts_of("cup-wrong.rules");
    CHECK(right.is_cup(styrofoam_cup()));
    CHECK_FALSE(missing.is_liftable(styrofoam_cup()));  // no Styrofoam rule
    CHECK_FALSE(missing.is_cup(styrofoam_cup()));
    CHECK(wrong.holds_liquid(open_without_flat_bottom()));  // flat_bottom forgotten
    CHECK(wrong.is_cup(open_without_flat_bottom()));
    CHECK_FALSE(is_cup(open_without_flat_bottom()));
    // On the objects the correct rules agree with the true concept of Fig. 1(b).
    CupGenerator uniform(3, std::nullopt);
    for (const auto& o : uniform.draw(300)) {
        CHECK(right.is_liftable(o) == is_liftable(o));
        CHECK(right.holds_liquid(o) == holds_liquid(o));
        CHECK(right.is_cup(o) == is_cup(o));
    }
}

TEST_CASE("a rule file whose head holds for no object cannot train a network") {
    const auto theory = std::make_shared<const HornTheory>(HornTheory::parse(
        "is_liftable :- color_red, color_blue.\nholds_liquid :- open_vessel.\nis_cup :- is_liftable, holds_liquid.\n",
        "never.rules", feature_list()));
    try {
        rule_concepts(theory, "scenario x: never.rules");
        FAIL("accepted");
    } catch (const ConfigError& e) {
        CHECK_THAT(e.what(), Contains("scenario x: never.rules") && Contains("'is_liftable' true of no object"));
    }
}

TEST_CASE("a scenario takes a rule file exactly when its theory is \"rules\"") {
    auto config = test::small_config();
    auto& scenarios = config["experiment"]["scenarios"];
    SECTION("rules without a file") {
        scenarios.push_back({{"name", "r"}, {"theory", "rules"}, {"arbitration", {{"policy", "lob*"}, {"delta_max", 0.1}}}});
        CHECK_THROWS_WITH(test::parse(config), Contains("/experiment/scenarios/2: theory \"rules\" needs \"rules\""));
    }
    SECTION("a file for another theory") {
        scenarios[0]["rules"] = "cup-missing.rules";
        CHECK_THROWS_WITH(test::parse(config), Contains("/experiment/scenarios/0/rules: only a scenario with theory"));
    }
    SECTION("a file, resolved against the config's folder") {
        scenarios.push_back({{"name", "r"}, {"theory", "rules"}, {"rules", "cup-missing.rules"},
                             {"arbitration", {{"policy", "lob*"}, {"delta_max", 0.1}}}});
        const auto parsed = test::parse(config);
        CHECK(parsed.scenarios.back().rules == std::filesystem::path(EBNN_CUP_SOURCE_DIR) / "cup-missing.rules");
    }
}

TEST_CASE("theories from rule files join the experiment without changing any other result") {
    auto config = test::small_config();
    config["experiment"]["repeats"] = 1;
    config["experiment"]["n_values"] = {4};
    PluginRegistry registry;
    const auto before = run_experiment(test::parse(config), registry, nullptr);
    for (const char* file : {"cup-missing.rules", "cup-wrong.rules"})
        config["experiment"]["scenarios"].push_back({{"name", std::string(file).substr(0, 8)},
                                                     {"theory", "rules"},
                                                     {"rules", file},
                                                     {"arbitration", {{"policy", "lob*"}, {"delta_max", 0.1}}}});
    const auto after = run_experiment(test::parse(config), registry, nullptr);
    for (const auto& row : before.rows) {
        const auto& again = after.at(row.method, row.n);
        CHECK(again.accuracy.mean == row.accuracy.mean);
        CHECK(again.rms.mean == row.rms.mean);
        CHECK(again.alpha.mean == row.alpha.mean);
    }
    REQUIRE(after.theories.size() == 4);
    CHECK(after.theories[2].theory == "cup-missing.rules");
    CHECK(after.theories[3].theory == "cup-wrong.rules");
    // Trained well on a defective concept: the chain is wrong where the rules are.
    // (the missing rule errs on every Styrofoam cup, the wrong one on open
    // liftable objects without a flat bottom, a smaller share of the test set).
    INFO("chain alone acc: " << after.theories[2].accuracy.mean << " (missing), " << after.theories[3].accuracy.mean
                             << " (wrong)");
    CHECK(after.theories[2].accuracy.mean < 0.9);
    CHECK(after.theories[3].accuracy.mean < 0.97);
    CHECK(after.theories[2].accuracy.mean > 0.6);
    CHECK(after.theories[3].accuracy.mean > 0.6);
    CHECK(after.theories[0].accuracy.mean > 0.97);  // the strong theory, for contrast
}

// Symbolic EBL on the paper's Fig. 1(a) examples.
#include <catch2/catch.hpp>

#include <sstream>

#include "cup/ebl_demo.hpp"
#include "cup/features.hpp"

using namespace ebnn::cup;

namespace {
HornTheory load_theory(const char* file) { return HornTheory::load(std::string(EBNN_CUP_SOURCE_DIR "/") + file, feature_list()); }
std::vector<std::string> learned(const EblOutcome& o) {
    std::vector<std::string> out;
    for (const auto& r : o.memory.rules()) out.push_back(to_string(r));
    return out;
}
}  // namespace

TEST_CASE("Fig. 1(a) holds the four examples exactly as printed in the paper") {
    const auto ex = figure1_examples();
    REQUIRE(ex.size() == 4);
    CHECK(describe(ex[0].object) == "yes yes no no blue yes yes yes");
    CHECK(describe(ex[1].object) == "no no yes yes red no yes no");
    CHECK(describe(ex[2].object) == "yes no yes yes red yes no no");
    CHECK(describe(ex[3].object) == "no no yes yes green yes yes no");
    CHECK(ex[0].is_cup);
    CHECK_FALSE(ex[1].is_cup);
    CHECK_FALSE(ex[2].is_cup);
    CHECK(ex[3].is_cup);
    for (const auto& e : ex) CHECK(is_cup(e.object) == e.is_cup);  // Fig. 1(b) agrees with Fig. 1(a)
}

TEST_CASE("EBL with the correct theory learns exactly the paper's two rules") {
    std::ostringstream log;
    const auto outcome = run_ebl(load_theory("cup.rules"), figure1_examples(), log);
    CHECK(outcome.positives == 2);
    CHECK(outcome.explained == 2);
    CHECK(outcome.negatives_proved == 0);
    CHECK(learned(outcome) == std::vector<std::string>{
                                  "is_cup :- is_light, has_handle, open_vessel, flat_bottom.",
                                  "is_cup :- made_of_Styrofoam, upward_concave, open_vessel, flat_bottom."});
    // Together they describe the target concept (paper §2.2).
    const auto check = check_rules(outcome.memory, 3, 2000);
    CHECK(check.false_positives + check.false_negatives == 0);
    // The proof tree names the rules it used with their line in the file.
    CHECK(log.str().find("is_liftable :- is_light, has_handle.  [cup.rules:7]") != std::string::npos);
    CHECK(log.str().find("dropped: color_blue, is_expensive") != std::string::npos);
}

TEST_CASE("explain builds a proof tree whose leaves are the weakest precondition") {
    const auto t = load_theory("cup.rules");
    const auto proof = explain(t, "is_cup", facts(figure1_examples()[3].object));
    REQUIRE(proof);
    REQUIRE(proof->rule);
    CHECK(proof->rule->line == 10);
    REQUIRE(proof->children.size() == 2);
    CHECK(proof->children[0]->predicate == "is_liftable");
    CHECK(proof->children[0]->rule->body == std::vector<std::string>{"made_of_Styrofoam", "upward_concave"});
    CHECK(analyze(*proof).body ==
          std::vector<std::string>{"made_of_Styrofoam", "upward_concave", "open_vessel", "flat_bottom"});
    CHECK_FALSE(explain(t, "is_cup", facts(figure1_examples()[1].object)));  // no open vessel
}

TEST_CASE("refine keeps no duplicates, whatever the body order") {
    RuleMemory memory;
    CHECK(memory.refine({"is_cup", {"a", "b"}, 0}));
    CHECK_FALSE(memory.refine({"is_cup", {"b", "a"}, 0}));
    CHECK(memory.refine({"is_cup", {"a"}, 0}));
    CHECK(memory.refine({"other", {"a"}, 0}));
    CHECK(memory.rules().size() == 3);
    // Re-running EBL on the same examples learns nothing new.
    std::ostringstream log;
    auto outcome = run_ebl(load_theory("cup.rules"), figure1_examples(), log);
    const auto twice = outcome.memory.rules();
    for (const auto& r : twice) CHECK_FALSE(outcome.memory.refine(r));
    CHECK(outcome.memory.rules().size() == 2);
}

TEST_CASE("a missing rule: EBL cannot explain the Styrofoam cup and misses such cups") {
    std::ostringstream log;
    const auto outcome = run_ebl(load_theory("cup-missing.rules"), figure1_examples(), log);
    CHECK(outcome.explained == 1);
    CHECK(learned(outcome) == std::vector<std::string>{"is_cup :- is_light, has_handle, open_vessel, flat_bottom."});
    CHECK(log.str().find("CANNOT explain") != std::string::npos);
    const auto check = check_rules(outcome.memory, 3, 2000);
    CHECK(check.false_positives == 0);
    CHECK(check.false_negatives > 0);
}

TEST_CASE("a wrong rule: EBL learns over-general rules and 'proves' a negative example") {
    std::ostringstream log;
    const auto outcome = run_ebl(load_theory("cup-wrong.rules"), figure1_examples(), log);
    CHECK(outcome.explained == 2);
    CHECK(outcome.negatives_proved == 1);  // Fig. 1(a) example 3: open, but no flat bottom
    CHECK(learned(outcome) == std::vector<std::string>{"is_cup :- is_light, has_handle, open_vessel.",
                                                       "is_cup :- made_of_Styrofoam, upward_concave, open_vessel."});
    const auto check = check_rules(outcome.memory, 3, 2000);
    CHECK(check.false_positives > 0);
    CHECK(check.false_negatives == 0);
}

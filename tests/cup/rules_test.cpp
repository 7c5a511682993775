// Rule files: what is accepted, and refusals that name file, line and reason.
#include <catch2/catch.hpp>

#include "cup/features.hpp"
#include "cup/horn.hpp"

using namespace ebnn::cup;

namespace {

RuleFileError refusal(const std::string& text) {
    try {
        HornTheory::parse(text, "bad.rules", feature_list());
    } catch (const RuleFileError& e) {
        return e;
    }
    FAIL("accepted: " << text);
    throw;
}
}  // namespace

TEST_CASE("the shipped rule file holds the four rules of Section 2.2") {
    const auto t = HornTheory::load(EBNN_CUP_SOURCE_DIR "/cup.rules", feature_list());
    REQUIRE(t.rules().size() == 4);
    CHECK(to_string(t.rules()[0]) == "is_liftable :- is_light, has_handle.");
    CHECK(to_string(t.rules()[1]) == "is_liftable :- made_of_Styrofoam, upward_concave.");
    CHECK(to_string(t.rules()[2]) == "holds_liquid :- open_vessel, flat_bottom.");
    CHECK(to_string(t.rules()[3]) == "is_cup :- is_liftable, holds_liquid.");
    CHECK(t.rules()[0].line == 7);
}

TEST_CASE("comments, blank lines and clauses over several lines are accepted") {
    const auto t = HornTheory::parse("% a comment\n\nx :- is_light, % trailing\n     has_handle.\ny :- x.\n",
                                     "ok.rules", feature_list());
    REQUIRE(t.rules().size() == 2);
    CHECK(t.rules()[0].line == 3);
    CHECK(t.rules()[0].body == std::vector<std::string>{"is_light", "has_handle"});
    CHECK(t.rules()[1].line == 5);
}

TEST_CASE("syntax errors name file, line and what was expected") {
    auto e = refusal("a :- is_light.\nb :- is_light\nc :- has_handle.\n");  // missing '.'
    CHECK(e.file == "bad.rules");
    CHECK(e.line == 3);
    CHECK(e.reason.find("syntax error") == 0);
    CHECK(e.reason.find("expected ',' or '.' after 'is_light'") != std::string::npos);
    CHECK(std::string(e.what()).find("bad.rules:3: syntax error") == 0);

    e = refusal("% facts are not rules\nis_cup.\n");
    CHECK(e.line == 2);
    CHECK(e.reason.find("expected ':-' after the head 'is_cup'") != std::string::npos);

    e = refusal("a :- is_light.\n\nb :- is_light & has_handle.\n");
    CHECK(e.line == 3);
    CHECK(e.reason == "syntax error: unexpected character '&'");

    e = refusal("a :- .\n");
    CHECK(e.line == 1);
    CHECK(e.reason.find("expected a predicate name in the body of 'a'") != std::string::npos);
}

TEST_CASE("an undefined predicate is refused at the line that uses it") {
    const auto e = refusal("is_cup :- is_liftable,\n  holds_liquid.\nis_liftable :- is_light.\n");
    CHECK(e.file == "bad.rules");
    CHECK(e.line == 2);
    CHECK(e.reason.find("undefined predicate 'holds_liquid'") == 0);
    CHECK(e.reason.find("neither a feature nor the head of any rule") != std::string::npos);
}

TEST_CASE("a cycle is refused, naming the rules on it") {
    const auto e = refusal("is_cup :- a.\na :- b, is_light.\nb :- has_handle.\nb :- a.\n");
    CHECK(e.line == 2);
    CHECK(e.reason.find("cycle in the rules: a (line 2) -> b (line 4) -> a") == 0);
    const auto self = refusal("a :- is_light.\nz :- z.\n");
    CHECK(self.line == 2);
    CHECK(self.reason.find("cycle in the rules: z (line 2) -> z") == 0);
}

TEST_CASE("a feature cannot be a rule head") {
    const auto e = refusal("x :- has_handle.\nis_light :- has_handle.\n");
    CHECK(e.line == 2);
    CHECK(e.reason.find("'is_light' is a feature") == 0);
}

TEST_CASE("a missing rule file is refused with its name") {
    CHECK_THROWS_WITH(HornTheory::load("/nonexistent/cup.rules", feature_list()),
                      Catch::Matchers::Contains("/nonexistent/cup.rules"));
}

TEST_CASE("load reads regular files only, refusing one past the size limit before reading it") {
    RuleLimits limits;
    limits.max_file_bytes = 100;  // cup.rules is larger
    CHECK_THROWS_WITH(HornTheory::load(EBNN_CUP_SOURCE_DIR "/cup.rules", feature_list(), limits),
                      Catch::Matchers::Contains("cup.rules: too large") && Catch::Matchers::Contains("100 bytes"));
    CHECK_THROWS_WITH(HornTheory::load(EBNN_CUP_SOURCE_DIR, feature_list()),
                      Catch::Matchers::Contains("not a regular file (a directory)"));
}

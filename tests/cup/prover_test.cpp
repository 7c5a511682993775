// The tabled prover and the bounds of a rule file: shapes that made plain
// backward chaining exponential (shared and failing subgoals) prove with one
// application per rule, and files past a limit are refused with file and line.
#include <catch2/catch.hpp>

#include <sstream>

#include "cup/ebl_demo.hpp"
#include "cup/features.hpp"

using namespace ebnn::cup;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {
HornTheory parse_theory(const std::string& text, const RuleLimits& limits = {}) {
    return HornTheory::parse(text, "t.rules", feature_list(), limits);
}
// Fig. 1(a) example 1: light, with a handle, open, flat bottom, blue, expensive.
// "p7" (by appending: `"p" + std::to_string(i)` trips GCC 12's -Wrestrict).
std::string p(int i) {
    std::string s = "p";
    return s.append(std::to_string(i));
}
Facts example1() { return facts(figure1_examples()[0].object); }

// is_cup :- p0.  p_i :- p_{i+1}, p_{i+1}.  p_levels :- is_light.
// As a tree the proof has 2^levels leaves.
std::string diamond(int levels) {
    std::string text = "is_cup :- p0.\n";
    for (int i = 0; i < levels; ++i)
        text += p(i) + " :- " + p(i + 1) + ", " + p(i + 1) + ".\n";
    return text + p(levels) + " :- is_light.\n";
}

// A chain of `rules` rules from is_cup down to is_light, written top-down or bottom-up.
std::string chain(int rules, bool bottom_up = false) {
    std::vector<std::string> lines{"is_cup :- p1.\n"};
    for (int i = 1; i < rules - 1; ++i) lines.push_back(p(i) + " :- " + p(i + 1) + ".\n");
    lines.push_back(p(rules - 1) + " :- is_light.\n");
    std::string text;
    if (bottom_up)
        for (auto it = lines.rbegin(); it != lines.rend(); ++it) text += *it;
    else
        for (const auto& l : lines) text += l;
    return text;
}

RuleFileError theory_refusal(const std::string& text, const RuleLimits& limits = {}) {
    try {
        parse_theory(text, limits);
    } catch (const RuleFileError& e) {
        return e;
    }
    FAIL("accepted: " << text.substr(0, 200));
    throw;
}
}  // namespace

TEST_CASE("a diamond of 40 levels proves with one application per rule, and prints in linear size") {
    const auto t = parse_theory(diamond(40));
    const Facts f = example1();
    Prover prover(t, f);
    const auto proof = prover.prove("is_cup");
    REQUIRE(proof);
    CHECK(prover.rule_applications() == 42);  // is_cup, p0..p39, p40: each once
    CHECK(analyze(*proof).body == std::vector<std::string>{"is_light"});
    // Both children of p0 are the same subproof, not two copies.
    REQUIRE(proof->children.size() == 1);
    const auto& p0 = *proof->children[0];
    REQUIRE(p0.children.size() == 2);
    CHECK(p0.children[0] == p0.children[1]);
    // Root, is_cup's child, two lines per p_i, p40's feature: 83, not 2^40.
    CHECK(proof_lines(*proof) == 83);
    std::ostringstream printed;
    print_proof(printed, *proof, "t.rules");
    const std::string text = printed.str();
    CHECK(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) == proof_lines(*proof));
    CHECK(text.find("proved above  [t.rules:41]") != std::string::npos);
}

TEST_CASE("a subproof used twice is printed in full once, then as 'proved above'") {
    const auto t = parse_theory("is_cup :- a, a, is_light.\na :- is_light.\n");
    const auto proof = explain(t, "is_cup", example1());
    REQUIRE(proof);
    std::ostringstream printed;
    print_proof(printed, *proof, "t.rules");
    CHECK(printed.str() ==
          "is_cup                                by is_cup :- a, a, is_light.  [t.rules:1]\n"
          "|-- a                                 by a :- is_light.  [t.rules:2]\n"
          "|   `-- is_light                      feature: true\n"
          "|-- a                                 proved above  [t.rules:2]\n"
          "`-- is_light                          feature: true\n");
    CHECK(proof_lines(*proof) == 5);
}

TEST_CASE("failing alternatives: a subgoal that failed once is not tried again") {
    // Two rules per level; the last level is false for every example.
    std::string text = "is_cup :- p0.\n";
    for (int i = 0; i < 40; ++i)
        for (int k = 0; k < 2; ++k) text += p(i) + " :- " + p(i + 1) + ".\n";
    text += "p40 :- color_blue, color_red.\n";
    const auto t = parse_theory(text);
    for (const auto& ex : figure1_examples()) {
        const Facts f = facts(ex.object);
        Prover prover(t, f);
        CHECK_FALSE(prover.prove("is_cup"));
        CHECK(prover.rule_applications() == 82);  // is_cup, 2 x 40, p40: each once, not 2^40
    }
}

TEST_CASE("the first rule that succeeds wins, as without tabling") {
    // b's first rule fails (no Styrofoam in example 1); its second succeeds and is reused.
    const auto t = parse_theory("is_cup :- b, c.\nb :- made_of_Styrofoam.\nb :- has_handle.\nc :- b, open_vessel.\n");
    const Facts f = example1();
    Prover prover(t, f);
    const auto proof = prover.prove("is_cup");
    REQUIRE(proof);
    CHECK(proof->children[0]->rule->line == 3);
    CHECK(proof->children[1]->children[0] == proof->children[0]);
    CHECK(prover.rule_applications() == 4);
    CHECK(analyze(*proof).body == std::vector<std::string>{"has_handle", "open_vessel"});
}

TEST_CASE("a chain as deep as the limit proves, one rule deeper is refused, however it is written") {
    const auto t = parse_theory(chain(kMaxRuleDepth));
    const Facts f = example1();
    Prover prover(t, f);
    REQUIRE(prover.prove("is_cup"));
    CHECK(prover.rule_applications() == static_cast<std::size_t>(kMaxRuleDepth));

    // Top-down, the search path itself grows too long; bottom-up, every
    // predicate is already checked when its user is, and the depth adds up.
    for (const bool bottom_up : {false, true}) {
        const auto e = theory_refusal(chain(kMaxRuleDepth + 1, bottom_up));
        CHECK(e.file == "t.rules");
        CHECK_THAT(e.reason, StartsWith("the rules under 'is_cup' nest more than 100 deep"));
        CHECK_THAT(e.reason, Contains("kMaxRuleDepth"));
        CHECK(e.line == (bottom_up ? kMaxRuleDepth + 1 : 1));  // the line of the is_cup rule
    }
    // Far too deep is refused just as well, without deep recursion.
    CHECK_THAT(theory_refusal(chain(9000)).reason, Contains("nest more than 100 deep"));
}

TEST_CASE("a theory at the rule limit is checked and proved quickly") {
    // 100 levels of 100 predicates, each using 3 of the next level: 3^100 as a tree.
    constexpr int levels = 100, width = 100;
    auto name = [](int level, int k) { return p(level).append("_").append(std::to_string(k)); };
    std::string text;
    for (int level = 0; level < levels; ++level)
        for (int k = 0; k < width; ++k) {
            text += (level == 0 && k == 0 ? std::string("is_cup") : name(level, k)) + " :- ";
            if (level + 1 == levels) text += "is_light.\n";
            else
                text += name(level + 1, k) + ", " + name(level + 1, (k + 1) % width) + ", " +
                        name(level + 1, (k + 2) % width) + ".\n";
        }
    const auto t = parse_theory(text);
    REQUIRE(t.rules().size() == kMaxRules);
    const Facts f = example1();
    Prover prover(t, f);
    const auto proof = prover.prove("is_cup");
    REQUIRE(proof);
    CHECK(prover.rule_applications() <= kMaxRules);
    CHECK(proof_lines(*proof) < 30000);
}

TEST_CASE("too many rules are refused at the first rule past the limit") {
    RuleLimits limits;
    limits.max_rules = 3;
    CHECK_NOTHROW(parse_theory("is_cup :- a.\na :- is_light.\na :- has_handle.\n", limits));
    const auto e = theory_refusal("is_cup :- a.\na :- is_light.\n\na :- has_handle.\na :- open_vessel.\n", limits);
    CHECK(e.line == 5);
    CHECK(e.reason == "more than 3 rules, the limit of a rule file (kMaxRules)");
    CHECK(std::string(e.what()) == "t.rules:5: more than 3 rules, the limit of a rule file (kMaxRules)");
}

TEST_CASE("a rule file larger than the limit is refused as a whole, naming the file") {
    RuleLimits limits;
    limits.max_file_bytes = 20;
    const std::string text = "is_cup :- is_light.\n% a comment\n";
    const auto e = theory_refusal(text, limits);
    CHECK(e.line == 0);
    CHECK(std::string(e.what()) == "t.rules: the rule file is 32 bytes, more than the limit of 20 (kMaxRuleFileBytes)");
}

TEST_CASE("a proof longer than kMaxProofLines is refused before anything of it is printed") {
    std::string text = "is_cup :- p0";
    for (int i = 1; i < 1500; ++i) text += ", " + p(i);
    text += ".\n";
    for (int i = 0; i < 1500; ++i) text += p(i) + " :- is_light.\n";
    const auto t = parse_theory(text);
    std::ostringstream out;
    try {
        run_ebl(t, figure1_examples(), out);
        FAIL("accepted");
    } catch (const RuleFileError& e) {
        CHECK(std::string(e.what()) ==
              "t.rules:1: the proof of 'is_cup' for example 1 is 3001 lines long, more than the limit of 2000 "
              "(kMaxProofLines)");
    }
    CHECK(out.str().find("by is_cup") == std::string::npos);  // no line of the tree
}

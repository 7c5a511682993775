// ebnn-cup on hostile rule files: shapes that made symbolic EBL exponential
// finish in seconds with the tabled prover; files past a limit, and paths
// that are not regular files, are refused with file, line and reason (exit
// 2) without writing anything.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// A hostile case gets this long; today's cases take well under a second.
constexpr int kSeconds = 10;

// "p7" (by appending: `"p" + std::to_string(i)` trips GCC 12's -Wrestrict).
std::string p(int i) {
    std::string s = "p";
    return s.append(std::to_string(i));
}

// is_cup :- p0, then `levels` levels; `level(i)` gives the rules of level i.
template <class Level>
std::string layered(int levels, Level level, const std::string& last) {
    std::string text = "is_cup :- p0.\n";
    for (int i = 0; i < levels; ++i) text += level(i);
    return text + p(levels) + " :- " + last + ".\n";
}

// A chain of `rules` rules from is_cup down to is_light.
std::string chain(int rules) {
    return layered(rules - 2, [](int i) { return p(i) + " :- " + p(i + 1) + ".\n"; }, "is_light");
}

Outcome ebl(const ScratchDir& dir, const std::string& rules) {
    return run(cup_program(), {"ebl", "--rules", rules}, dir.path, kSeconds);
}

// A refusal: exit 2, the error line naming the file, nothing written.
void check_cup_refused(const ScratchDir& dir, const Outcome& outcome, const std::string& located,
                   const std::string& reason, const std::map<std::string, std::string>& before) {
    INFO(outcome.err.substr(0, 500));
    CHECK_FALSE(outcome.timed_out);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn-cup: error: " + located));
    CHECK_THAT(outcome.err, Contains(reason));
    CHECK(snapshot(dir.path) == before);
}

}  // namespace

TEST_CASE("cup: a diamond of 40 levels is proved at once, its shared subproofs printed once") {
    ScratchDir dir("cup-diamond");
    write_file(dir / "diamond.rules",
               layered(40, [](int i) { return p(i) + " :- " + p(i + 1) + ", " + p(i + 1) + ".\n"; }, "is_light"));
    const auto before = snapshot(dir.path);
    const auto outcome = ebl(dir, "diamond.rules");
    INFO(outcome.err);
    CHECK_FALSE(outcome.timed_out);
    REQUIRE(outcome.exit_code == 0);
    CHECK_THAT(outcome.out, Contains("`-- p40  proved above  [diamond.rules:42]\n"));
    CHECK_THAT(outcome.out, Contains("learned 1 rule(s):\n  is_cup :- is_light.\n"));
    CHECK(outcome.out.size() < 100000);  // 2^40 lines as a tree
    CHECK(snapshot(dir.path) == before);
}

TEST_CASE("cup: failing alternatives (two rules per level, the last level false) fail at once") {
    ScratchDir dir("cup-failing");
    write_file(dir / "failing.rules",
               layered(40, [](int i) { return p(i) + " :- " + p(i + 1) + ".\n" + p(i) + " :- " + p(i + 1) + ".\n"; },
                       "color_blue, color_red"));
    const auto outcome = ebl(dir, "failing.rules");
    INFO(outcome.err);
    CHECK_FALSE(outcome.timed_out);
    REQUIRE(outcome.exit_code == 0);
    CHECK_THAT(outcome.out, Contains("explained 0 of 2 positive examples; learned 0 rule(s)"));
}

TEST_CASE("cup: rule files past a limit are refused at once, naming the file (and the line)") {
    struct Case {
        const char* what;
        std::string text, located, reason;
    };
    const std::string long_chain = chain(200000);
    std::string extra = read_file(source_dir() / "examples/cup/cup.rules");
    for (int i = 0; i < 100000; ++i) extra += p(i) + " :- is_light.\n";
    const std::vector<Case> cases{
        {"a chain of 200,000 rules, by its size", long_chain, "big.rules: ",
         std::to_string(long_chain.size()) + " bytes"},
        {"a chain of 20,000 rules, by the rule count at the first rule too many", chain(20000), "big.rules:10001: ",
         "more than 10000 rules, the limit of a rule file (kMaxRules)"},
        {"100,000 extra rules beside the cup theory, by its size", extra, "big.rules: ",
         std::to_string(extra.size()) + " bytes"},
        {"a chain of 5,000 rules, by kMaxRuleDepth at the rule that is too deep", chain(5000), "big.rules:1: ",
         "the rules under 'is_cup' nest more than 100 deep"},
    };
    for (const auto& c : cases) {
        INFO(c.what);
        ScratchDir dir("cup-limits");
        write_file(dir / "big.rules", c.text);
        const auto before = snapshot(dir.path);
        check_cup_refused(dir, ebl(dir, "big.rules"), c.located, c.reason, before);
    }
}

TEST_CASE("cup: a proof longer than kMaxProofLines is refused, and `all` writes nothing") {
    ScratchDir dir("cup-wide");
    std::string text = "is_cup :- p0";
    for (int i = 1; i < 3000; ++i) text += ", " + p(i);
    text += ".\n";
    for (int i = 0; i < 3000; ++i) text += p(i) + " :- is_light.\n";
    write_file(dir / "wide.rules", text);
    auto config = nlohmann::json::parse(read_file(source_dir() / "examples/cup/cup-quick.json"));
    config["ebl"]["rules"] = "wide.rules";
    config["ebl"]["faulty_rules"] = nlohmann::json::array();
    config["output_dir"] = "out";
    write_file(dir / "cup.json", config.dump(2));
    const auto before = snapshot(dir.path);
    const std::string reason = "the proof of 'is_cup' for example 1 is 6001 lines long, more than the limit of 2000";
    check_cup_refused(dir, ebl(dir, "wide.rules"), "wide.rules:1: ", reason, before);
    check_cup_refused(dir, run(cup_program(), {"all", "--config", "cup.json"}, dir.path, kSeconds),
                  "wide.rules:1: ", reason, before);
}

TEST_CASE("cup: a rule file that is a directory, a FIFO or /dev/zero is refused") {
    ScratchDir dir("cup-not-a-file");
    std::filesystem::create_directory(dir / "rules.d");
    REQUIRE(::mkfifo((dir / "fifo.rules").c_str(), 0644) == 0);
    const auto before = snapshot(dir.path);
    check_cup_refused(dir, ebl(dir, "rules.d"), "rules.d: ", "not a regular file (a directory)", before);
    check_cup_refused(dir, ebl(dir, "fifo.rules"), "fifo.rules: ", "not a regular file (a FIFO)", before);
    check_cup_refused(dir, ebl(dir, "/dev/zero"), "/dev/zero: ", "not a regular file (a character device)", before);
}

TEST_CASE("cup: a count too large for the config is refused with its JSON path, not run for days") {
    ScratchDir dir("cup-count");
    auto config = nlohmann::json::parse(read_file(source_dir() / "examples/cup/cup-quick.json"));
    config["ebl"]["check_objects"] = 4294967297;  // 2^32 + 1
    config["ebl"]["faulty_rules"] = nlohmann::json::array();
    config["ebl"]["rules"] = (source_dir() / "examples/cup/cup.rules").string();
    write_file(dir / "cup.json", config.dump(2));
    const auto before = snapshot(dir.path);
    check_cup_refused(dir, run(cup_program(), {"ebl", "--config", "cup.json"}, dir.path, kSeconds), "cup.json: ",
                  "at /ebl/check_objects", before);
}

TEST_CASE("cup: a bad command line and an unwritable results folder exit 2 with 'ebnn-cup: error:'") {
    ScratchDir dir("cup-cli");
    const auto unknown = run(cup_program(), {"ebl", "--bogus"}, dir.path, kSeconds);
    CHECK(unknown.exit_code == 2);  // was CLI11's 109
    CHECK_THAT(unknown.err, StartsWith("ebnn-cup: error: ") && Contains("--bogus"));
    const auto none = run(cup_program(), {}, dir.path, kSeconds);
    CHECK(none.exit_code == 2);  // was 106
    CHECK_THAT(none.err, StartsWith("ebnn-cup: error: A subcommand is required"));

    // `all` with --output naming a regular file: ebl runs, then writing ebl.txt fails.
    auto config = nlohmann::json::parse(read_file(source_dir() / "examples/cup/cup-quick.json"));
    config["ebl"]["rules"] = (source_dir() / "examples/cup/cup.rules").string();
    config["ebl"]["faulty_rules"] = nlohmann::json::array();
    write_file(dir / "cup.json", config.dump(2));
    write_file(dir / "results", "a file, not a folder\n");
    const auto before = snapshot(dir.path);
    check_cup_refused(dir, run(cup_program(), {"all", "--config", "cup.json", "--output", "results"}, dir.path, kSeconds),
                  "", "results", before);
}

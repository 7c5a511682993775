// `ebnn run` and its run folder as a user meets them: kill -9 mid-run, then
// --resume, gives the files of an uninterrupted run, byte for byte, without
// running a finished unit again; an existing folder is refused (exit 2,
// nothing changed); --set errors name --set; progress goes to stderr and
// follows -q and -v, results to stdout.
#include <cstdlib>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using nlohmann::json;

namespace {

// Four units (two variants x two seeds) of a few episodes each.
std::string four_units() {
    json config = small_experiment();
    config["seeds"] = {1, 2};
    config["learner"]["episodes"] = 3;
    return config.dump(2);
}

// Sets an environment variable for the programs this test starts.
struct ScopedEnv {
    std::string name;
    ScopedEnv(std::string n, const std::string& value) : name(std::move(n)) { ::setenv(name.c_str(), value.c_str(), 1); }
    ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

// The files of a run folder that do not hold wall-clock times (those are
// timings.csv, runs/*.time.json, summary.json's "seconds", status.json
// and provenance.json).
std::map<std::string, std::string> result_files(const std::filesystem::path& dir) {
    auto files = snapshot(dir);
    for (auto it = files.begin(); it != files.end();) {
        const std::string& name = it->first;
        const bool timed = name == "timings.csv" || name == "status.json" || name == "provenance.json" ||
                           name == "summary.json" || name.ends_with(".time.json");
        it = timed ? files.erase(it) : std::next(it);
    }
    return files;
}

}  // namespace

TEST_CASE("kill -9 during a run, then --resume: finished units are kept and the results are byte-identical",
          "[run-folder]") {
    ScratchDir dir("kill-resume");
    write_file(dir / "exp.json", four_units());
    const std::vector<std::string> args{"run", "exp.json", "--threads", "1", "--quiet"};
    auto with_out = [&](const std::string& out, std::vector<std::string> more = {}) {
        auto a = args;
        a.insert(a.end(), {"--out", out});
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    REQUIRE(run(ebnn_program(), with_out("whole"), dir.path).exit_code == 0);
    {
        ScopedEnv kill("EBNN_TEST_KILL_AFTER_UNITS", "2");
        const auto killed = run(ebnn_program(), with_out("cut"), dir.path);
        CHECK(killed.exit_code == 128 + 9);
    }
    const json status = json::parse(read_file(dir / "cut" / "status.json"));
    CHECK(status["state"] == "running");  // a killed run says it is incomplete
    CHECK(status["done"] == 2);
    CHECK_FALSE(std::filesystem::exists(dir / "cut" / "summary.json"));
    const auto before = snapshot(dir / "cut" / "runs");

    const auto refused = run(ebnn_program(), with_out("cut"), dir.path);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.err, Contains("cut: the run folder exists; pass --resume"));

    const auto resumed = run(ebnn_program(), with_out("cut", {"--resume"}), dir.path);
    INFO("stderr: " << resumed.err);
    REQUIRE(resumed.exit_code == 0);
    // The two finished units were not run again: their files, wall-clock times included, are untouched.
    const auto after = snapshot(dir / "cut" / "runs");
    std::size_t untouched = 0;
    for (const auto& [name, text] : before) untouched += after.at(name) == text;
    CHECK(untouched == before.size());
    CHECK(before.size() == 2 * 4);  // per unit: episodes, record, times, exploration diagnostics
    CHECK(result_files(dir / "cut") == result_files(dir / "whole"));
    CHECK(json::parse(read_file(dir / "cut" / "status.json"))["state"] == "complete");
}

TEST_CASE("ebnn run --overwrite replaces a run folder, a bad --set names --set and the path and writes nothing",
          "[run-folder]") {
    ScratchDir dir("overwrite-set");
    write_file(dir / "exp.json", four_units());
    REQUIRE(run(ebnn_program(), {"run", "exp.json", "--quiet", "--out", "out", "--seeds", "1,2"}, dir.path).exit_code == 0);
    const auto overwritten =
        run(ebnn_program(), {"run", "exp.json", "--quiet", "--out", "out", "--overwrite", "--seeds", "1"}, dir.path);
    REQUIRE(overwritten.exit_code == 0);
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "runs" / "induction-seed2.csv"));
    const auto before = snapshot(dir.path);
    const auto bad = run(ebnn_program(), {"run", "exp.json", "--out", "x", "--set", "learner.episodes=0"}, dir.path);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, StartsWith("ebnn: error: exp.json (with --set learner.episodes=0): ") &&
                            Contains("/learner/episodes"));
    CHECK(snapshot(dir.path) == before);
    const auto exclusive = run(ebnn_program(), {"run", "exp.json", "--resume", "--overwrite"}, dir.path);
    CHECK(exclusive.exit_code == 2);
}

TEST_CASE("progress goes to stderr (a line per unit, domain theories announced), results to stdout, -q and -v",
          "[run-folder]") {
    ScratchDir dir("progress");
    write_file(dir / "exp.json", four_units());
    const auto normal = run(ebnn_program(), {"run", "exp.json", "--out", "a", "--threads", "1"}, dir.path);
    REQUIRE(normal.exit_code == 0);
    CHECK_THAT(normal.err, Contains("units 4/4") && Contains("domain theory for EBNN (LOB*) seed 1"));
    CHECK_THAT(normal.err, !Contains("episode    1/"));
    CHECK_THAT(normal.out, Contains("results: a") && Contains("experiment"));
    CHECK_THAT(normal.out, !Contains("units "));

    const auto quiet = run(ebnn_program(), {"run", "exp.json", "--out", "b", "-q"}, dir.path);
    REQUIRE(quiet.exit_code == 0);
    CHECK(quiet.err.empty());
    CHECK_THAT(quiet.out, Contains("results: b"));

    const auto verbose = run(ebnn_program(), {"run", "exp.json", "--out", "c", "-v"}, dir.path);
    REQUIRE(verbose.exit_code == 0);
    CHECK_THAT(verbose.err, Contains("episode    3/3") && Contains("units 4/4"));
    CHECK_THAT(verbose.out, !Contains("episode "));
}

TEST_CASE("ebnn run --sweep and --episodes on the command line run what config.resolved.json records", "[run-folder]") {
    ScratchDir dir("sweep");
    write_file(dir / "exp.json", four_units());
    const auto swept = run(ebnn_program(),
                           {"run", "exp.json", "-q", "--out", "s", "--seeds", "1", "--episodes", "2", "--sweep",
                            "learner.max_steps=5,10"},
                           dir.path);
    INFO("stderr: " << swept.err);
    REQUIRE(swept.exit_code == 0);
    CHECK(std::filesystem::exists(dir / "s" / "runs" / "induction-learner-max-steps-10-seed1.csv"));
    const json resolved = json::parse(read_file(dir / "s" / "config.resolved.json"));
    REQUIRE(resolved["variants"].size() == 4);
    CHECK(resolved["variants"][3]["learner"]["max_steps"] == 10);
    CHECK(resolved["variants"][3]["learner"]["episodes"] == 2);
    const auto again = run(ebnn_program(), {"run", "s/config.resolved.json", "-q", "--out", "t"}, dir.path);
    REQUIRE(again.exit_code == 0);
    CHECK(result_files(dir / "t") == result_files(dir / "s"));
}

// The ebnn-cup subcommands: what they print and write.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "cup/commands.hpp"
#include "cup_test_support.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"

using namespace ebnn::cup;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("ebnn-cup-test-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir);
    return dir;
}
CupConfig tiny_config(const fs::path& out) {
    auto j = test::small_config();
    j["experiment"]["n_values"] = {2};
    j["experiment"]["repeats"] = 1;
    j["output_dir"] = out.string();
    return test::parse(j);
}
}  // namespace

TEST_CASE("ebl runs the correct theory and both faulty ones") {
    std::ostringstream out;
    const auto text = run_ebl_command(test::parse(nlohmann::json::object()), std::nullopt, out);
    CHECK(text == out.str());
    CHECK(text.find("=== symbolic EBL with the domain theory cup.rules ===") != std::string::npos);
    CHECK(text.find("cup-missing.rules") != std::string::npos);
    CHECK(text.find("cup-wrong.rules") != std::string::npos);
    CHECK(text.find("learned 2 rule(s):\n  is_cup :- is_light, has_handle, open_vessel, flat_bottom.\n"
                    "  is_cup :- made_of_Styrofoam, upward_concave, open_vessel, flat_bottom.\n") != std::string::npos);
}

TEST_CASE("ebl refuses a rule file without a rule for is_cup") {
    const fs::path dir = fresh_dir("rules");
    ebnn::write_file_atomically(dir / "no-goal.rules", "holds_liquid :- open_vessel, flat_bottom.\n");
    std::ostringstream out;
    CHECK_THROWS_WITH(run_ebl_command(test::parse(nlohmann::json::object()), dir / "no-goal.rules", out),
                      Catch::Matchers::Contains("no-goal.rules:1: the rule file has no rule for the goal 'is_cup'"));
    fs::remove_all(dir);
}

TEST_CASE("ebnn writes the resolved config, the chain, the table and the CSV") {
    const fs::path dir = fresh_dir("ebnn");
    std::ostringstream out;
    run_ebnn_command(tiny_config(dir), out);
    for (const char* f : {"config.json", "chain.txt", "results.txt", "results.csv", "paired.csv", "repeats.csv",
                          "claims.csv", "results.gp"})
        CHECK(fs::exists(dir / f));
    const auto config = ebnn::load_json_file(dir / "config.json");
    CHECK(config.at("experiment").at("repeats") == 1);
    // The plugin's own defaults are recorded too.
    CHECK(config.at("target").at("network").at("params").contains("patience"));
    const std::string csv = ebnn::read_file(dir / "results.csv");
    CHECK(csv.find("method,n,repeats,accuracy_mean,accuracy_sd,accuracy_ci95_lo,accuracy_ci95_hi,") == 0);
    CHECK(csv.find("\nbackprop,2,") != std::string::npos);
    CHECK(csv.find("\nstrong-lob,2,") != std::string::npos);
    const std::string paired = ebnn::read_file(dir / "paired.csv");
    CHECK(paired.find("method,baseline,n,pairs,accuracy_difference,") == 0);
    CHECK(paired.find("\nweak-lob,backprop,2,1,") != std::string::npos);
    CHECK(ebnn::read_file(dir / "claims.csv").find("\ncup-small-n,") != std::string::npos);
    CHECK(ebnn::read_file(dir / "results.txt").find("strong-lob - backprop (1 pairs)") != std::string::npos);
    CHECK(ebnn::read_file(dir / "chain.txt").find("largest |slope - central finite difference") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("without gnuplot the plot is skipped with a warning") {
    const fs::path dir = fresh_dir("nognuplot");
    const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
    ::setenv("PATH", "/nonexistent", 1);
    std::ostringstream out;
    const auto text = run_ebnn_command(tiny_config(dir), out);
    ::setenv("PATH", saved.c_str(), 1);
    CHECK(text.find("warning: gnuplot is not on the PATH") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "results.png"));
    CHECK(fs::exists(dir / "results.gp"));
    fs::remove_all(dir);
}

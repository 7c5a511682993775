// The command line, input files and output folders: every failure the user
// caused exits 2 with "ebnn: error: " naming the file (exit_codes.hpp), a
// file that is not a regular file is refused without blocking or reading it,
// and nothing is written.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
namespace fs = std::filesystem;

namespace {

// quick.json, made small enough to train its domain theory in a moment.
std::string small_config() { return small_experiment().dump(2); }

// Runs `ebnn args...` in `dir`, expecting a user error: exit 2, one
// "ebnn: error: " message naming `named`, and no file under `dir` written
// or changed.
Outcome expect_user_error(const ScratchDir& dir, const std::vector<std::string>& args, const std::string& named,
                          int timeout_seconds = 60) {
    const auto before = snapshot(dir.path);
    auto outcome = run(ebnn_program(), args, dir.path, timeout_seconds);
    INFO("stderr: " << outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
    CHECK_THAT(outcome.err, Contains(named));
    CHECK(snapshot(dir.path) == before);
    return outcome;
}

// `ebnn args...` under /bin/sh with `shell_prefix` (a ulimit) and
// `shell_suffix` (a redirection), expecting exit 2 and "ebnn: error: <message>".
void expect_user_error_in_shell(const ScratchDir& dir, const std::string& shell_prefix,
                                const std::string& shell_suffix, const std::vector<std::string>& args,
                                const std::string& message) {
    std::vector<std::string> sh_args{"-c", shell_prefix + " exec \"$0\" \"$@\" " + shell_suffix,
                                     ebnn_program().string()};
    sh_args.insert(sh_args.end(), args.begin(), args.end());
    const auto outcome = run("/bin/sh", sh_args, dir.path, 30);
    INFO("stderr: " << outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: " + message));
}

}  // namespace

// ---- inputs that are not regular files ------------------------------------

TEST_CASE("a FIFO as the config is refused at once, not read forever", "[files]") {
    ScratchDir dir("fifo-config");
    REQUIRE(::mkfifo((dir / "exp.json").c_str(), 0600) == 0);
    expect_user_error(dir, {"run", "exp.json", "--check"}, "exp.json: not a regular file (a FIFO)", 10);
    expect_user_error(dir, {"train-domain-theory", "exp.json", "--out", "dt"}, "exp.json: not a regular file", 10);
    expect_user_error(dir, {"check-plugin", "mlp", "--params", "@exp.json"}, "exp.json: not a regular file", 10);
}

TEST_CASE("/dev/zero as the config is refused, not read until memory runs out", "[files]") {
    ScratchDir dir("dev-zero");
    // The memory cap keeps the machine safe should the file be read after all
    // (as the old build did). Not under AddressSanitizer, which reserves
    // terabytes of address space for its shadow memory and cannot start
    // under a cap.
#if defined(__SANITIZE_ADDRESS__)
    const std::string cap;
#elif defined(__has_feature)
    const std::string cap = __has_feature(address_sanitizer) ? "" : "ulimit -v 4000000;";
#else
    const std::string cap = "ulimit -v 4000000;";
#endif
    expect_user_error_in_shell(dir, cap, "", {"run", "/dev/zero", "--check"},
                               "/dev/zero: not a regular file (a character device)");
}

TEST_CASE("a folder where a file is expected is refused as a folder, not read as an empty file", "[files]") {
    ScratchDir dir("folder-as-file");
    fs::create_directories(dir / "exp.json");
    expect_user_error(dir, {"run", "exp.json", "--check"}, "exp.json");
    // A saved domain theory whose manifest.json is a folder.
    fs::create_directories(dir / "theory" / "manifest.json");
    auto config = nlohmann::json::parse(small_config());
    config["domain_theory"] = {{"path", "theory"}};
    write_file(dir / "dt.json", config.dump(2));
    expect_user_error(dir, {"run", "dt.json", "--check"}, "manifest.json: not a regular file (a directory)");
    // A cup rule file that is a folder.
    const auto before = snapshot(dir.path);
    const auto cup = run(cup_program(), {"ebl", "--rules", (dir / "theory").string()}, dir.path);
    INFO(cup.err);
    CHECK(cup.exit_code == 2);
    CHECK_THAT(cup.err, Contains("theory: not a regular file (a directory)"));
    CHECK(snapshot(dir.path) == before);
}

TEST_CASE("a config larger than the JSON size limit is refused from its size", "[files]") {
    ScratchDir dir("oversize");
    write_file(dir / "exp.json", small_config());
    fs::resize_file(dir / "exp.json", (std::uintmax_t{64} << 20) + 1);  // sparse, padded with NULs
    expect_user_error(dir, {"run", "exp.json", "--check"}, "exp.json: too large (67108865 bytes; the limit is 64 MiB)");
    // Below the limit, the NULs are not taken for the end of the file.
    write_file(dir / "padded.json", small_config() + std::string(3, '\0') + "garbage");
    expect_user_error(dir, {"run", "padded.json", "--check"}, "not valid JSON: a NUL byte");
}

// ---- JSON that nlohmann's parser accepts or reports badly ------------------

TEST_CASE("a key given twice in a config is refused, naming the key, the JSON path and the line", "[json]") {
    ScratchDir dir("duplicate-key");
    std::string text = small_config();
    text.insert(text.find('{') + 1, "\n  \"learner\": {\"episodes\": 3},");  // line 2; the real one comes later
    write_file(dir / "exp.json", text);
    expect_user_error(dir, {"run", "exp.json", "--check"}, "exp.json: /: duplicate key \"learner\" at line ");

    std::string nested = small_config();
    nested.insert(nested.find("\"neighbors\""), "\"neighbors\": 5, ");
    write_file(dir / "nested.json", nested);
    expect_user_error(dir, {"run", "nested.json", "--check"},
                      "nested.json: /q_function/params: duplicate key \"neighbors\"");
}

TEST_CASE("1e999 in a config is a user error naming the file and the line, not an internal error", "[json]") {
    ScratchDir dir("huge-number");
    std::string text = small_config();
    const auto at = text.find("\"episodes\": 1");
    text.replace(at, std::string("\"episodes\": 1").size(), "\"episodes\": 1e999");
    write_file(dir / "exp.json", text);
    const auto outcome = expect_user_error(dir, {"run", "exp.json", "--check"}, "exp.json: line ");
    CHECK_THAT(outcome.err, Contains("number out of range: 1e999"));
}

// ---- the command line -------------------------------------------------------

TEST_CASE("command-line errors exit 2 with 'ebnn: error:' and a hint to --help", "[cli]") {
    ScratchDir dir("command-line");
    write_file(dir / "exp.json", small_config());
    auto outcome = expect_user_error(dir, {"run", "missing.json"}, "missing.json");
    CHECK_THAT(outcome.err, Contains("Run 'ebnn run --help'"));
    expect_user_error(dir, {"run", "--no-such-option", "exp.json"}, "--no-such-option");
    outcome = expect_user_error(dir, {"plugins", "--bogus"}, "--bogus");
    CHECK_THAT(outcome.err, Contains("--help"));
    outcome = expect_user_error(dir, {}, "subcommand");
    CHECK_THAT(outcome.err, Contains("Run 'ebnn --help'"));
    expect_user_error(dir, {"run", "exp.json", "--threads", "0"}, "--threads");
    expect_user_error(dir, {"run", std::string(300, 'c') + ".json"}, "cccc");
    expect_user_error(dir, {"check-plugin"}, "plugin");
    // A global option after the subcommand is the global option, not an error.
    const auto after = run(ebnn_program(), {"plugins", "--plugin-path", dir.path.string()}, dir.path);
    INFO(after.err);
    CHECK(after.exit_code == 0);
}

TEST_CASE("the help documents the exit codes, --help and --version exit 0", "[cli]") {
    ScratchDir dir("help");
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--help"}, std::vector<std::string>{"run", "--help"}}) {
        const auto outcome = run(ebnn_program(), args, dir.path);
        CHECK(outcome.exit_code == 0);
        CHECK_THAT(outcome.out, Contains("Exit codes:") && Contains("2  a user error") &&
                                    Contains("3  an internal error"));
    }
    CHECK(run(ebnn_program(), {"--version"}, dir.path).exit_code == 0);
}

TEST_CASE("output that cannot be written to the standard output is an error, not a success", "[cli]") {
    ScratchDir dir("stdout-full");
    write_file(dir / "exp.json", small_config());
    expect_user_error_in_shell(dir, "", ">/dev/full", {"run", "exp.json", "--check"},
                               "cannot write the standard output");
}

TEST_CASE("`ebnn plugins` finding no plugin at all is a user error, not an empty table", "[cli]") {
    ScratchDir dir("no-plugins");
    // The host library (which finds the plugins) away from the build tree (found through
    // LD_LIBRARY_PATH before the program's RUNPATH): no plugin folder exists
    // beside it, and EBNN_PLUGIN_PATH is empty.
    fs::create_directories(dir / "lib");
    fs::copy_file(ebnn_program().parent_path().parent_path() / "lib" / "libebnn_host.so.0",
                  dir / "lib" / "libebnn_host.so.0");
    expect_user_error_in_shell(dir, "export LD_LIBRARY_PATH=lib EBNN_PLUGIN_PATH=;", "", {"plugins"},
                               "no plugins found; searched:");
}

// ---- output folders ---------------------------------------------------------

TEST_CASE("an --out that cannot be created is a user error naming it", "[out]") {
    ScratchDir dir("bad-out");
    write_file(dir / "exp.json", small_config());
    write_file(dir / "a-file", "not a folder");
    // A file where the run folder should be, a folder under a file, a name
    // longer than NAME_MAX, a place no one can create folders (even root).
    for (const std::string& out : {std::string("a-file"), std::string("a-file/run"), std::string(300, 'o'),
                                  std::string("/proc/ebnn-no-such/run")}) {
        INFO("--out " << out);
        expect_user_error(dir, {"run", "exp.json", "--quiet", "--out", out}, out.substr(0, 40));
    }
}

TEST_CASE("train-domain-theory: an --out that cannot be created is a user error naming it", "[out]") {
    ScratchDir dir("bad-dt-out");
    write_file(dir / "exp.json", small_config());
    write_file(dir / "a-file", "not a folder");
    expect_user_error(dir, {"train-domain-theory", "exp.json", "--out", "a-file"}, "a-file");
    expect_user_error(dir, {"train-domain-theory", "exp.json", "--out", std::string(300, 'd')}, "dddd");
}

TEST_CASE("a domain-theory cache folder that is a file is a user error naming it", "[out]") {
    ScratchDir dir("cache-is-file");
    auto config = nlohmann::json::parse(small_config());
    config["domain_theory"]["cache_dir"] = "cache";
    write_file(dir / "exp.json", config.dump(2));
    write_file(dir / "cache", "not a folder");
    const auto outcome = run(ebnn_program(), {"run", "exp.json", "--quiet", "--out", "out"}, dir.path);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: ") && Contains("cache"));
    CHECK(read_file(dir / "cache") == "not a folder");
    CHECK_FALSE(std::filesystem::exists(dir / "out"));  // refused before the run folder is written
}

// ebnn-cup: the cup example of paper Section 2 as a runnable tutorial.
//   ebnn-cup ebl  [--config FILE] [--rules FILE]
//   ebnn-cup ebnn [--config FILE] [--output DIR]
//   ebnn-cup all  [--config FILE] [--output DIR]
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "cup/commands.hpp"
#include "cup/config.hpp"
#include "ebnn/error.hpp"
#include "ebnn/exit_codes.hpp"
#include "ebnn/files.hpp"

namespace {

constexpr const char* kExitCodesHelp =
    "Exit codes (README.md):\n"
    "  0  success\n"
    "  2  a user error: bad command line, config, rule file or output folder\n"
    "     (\"ebnn-cup: error: <file>[:<line>]: ...\")\n"
    "  3  an internal error, a bug (\"ebnn-cup: internal error: ...\")";

}  // namespace

int main(int argc, char** argv) {
    using namespace ebnn::cup;
    namespace fs = std::filesystem;
    CLI::App app{"ebnn-cup - the cup example (Thrun 1995, Section 2): symbolic EBL and EBNN side by side"};
    app.require_subcommand(1);
    app.footer(kExitCodesHelp);
    std::string config_file = EBNN_CUP_SOURCE_DIR "/cup.json";
    std::string output;
    std::string rules;
    auto add_common = [&](CLI::App* cmd, bool with_output) {
        cmd->add_option("--config", config_file, "JSON config (examples/cup/cup.schema.json)")->capture_default_str();
        if (with_output) cmd->add_option("--output", output, "Results folder (overrides output_dir)");
    };
    auto* ebl = app.add_subcommand("ebl", "Symbolic EBL on the Fig. 1(a) examples: explain, analyze, refine");
    add_common(ebl, false);
    ebl->add_option("--rules", rules, "Run only this rule file instead of the config's theories");
    auto* ebnn_cmd = app.add_subcommand("ebnn", "EBNN: the neural explanation chain, then EBNN vs backprop");
    add_common(ebnn_cmd, true);
    auto* all = app.add_subcommand("all", "ebl, then ebnn; everything is also written to the results folder");
    add_common(all, true);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
        std::cerr << "ebnn-cup: error: " << e.what() << "\nRun 'ebnn-cup --help' for usage.\n";
        return ebnn::kExitUserError;
    }

    return ebnn::run_reporting_errors("ebnn-cup", [&] {
        CupConfig config = load_config(config_file);
        if (!output.empty()) {
            config.output_dir = output;
            config.resolved["output_dir"] = output;
        }
        if (ebl->parsed()) {
            run_ebl_command(config, rules.empty() ? std::nullopt : std::optional<fs::path>(rules), std::cout);
        } else if (ebnn_cmd->parsed()) {
            run_ebnn_command(config, std::cout);
        } else {
            const std::string text = run_ebl_command(config, std::nullopt, std::cout);
            ebnn::write_file_atomically(config.output_dir / "ebl.txt", text);
            run_ebnn_command(config, std::cout);
        }
        return ebnn::kExitSuccess;
    });
}

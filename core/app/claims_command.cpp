// `ebnn claims CLAIMS.json --runs RUNS_DIR --out claims.csv [--markdown claims.md]`:
// every claim of CLAIMS.json (schemas/claims.schema.json) measured on the
// finished run folders under RUNS_DIR, each variant against each baseline
// paired by seed, with intervals, a Wilcoxon test and the protocol's
// verdict (docs/statistics.md, "Claims").
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/claims_file.hpp"
#include "ebnn/experiment/claims_table.hpp"
#include "ebnn/experiment/complete_run.hpp"
#include "ebnn/files.hpp"
#include "ebnn/registry.hpp"
#include "exit_codes.hpp"

namespace ebnn::app {
namespace {

namespace fs = std::filesystem;

struct ClaimsArgs {
    std::string claims;
    std::string runs;
    std::string out;
    std::string markdown;
};

int claims(const ClaimsArgs& args, const GlobalOptions& global) {
    const auto claims = experiment::read_claims(args.claims);
    PluginRegistry registry(global.plugin_path);
    // Each run folder is read once, however many claims measure it.
    std::map<std::string, std::vector<experiment::RunResult>> runs;
    std::vector<experiment::ClaimRow> rows;
    for (const auto& claim : claims) {
        const fs::path folder = fs::path(args.runs) / claim.run;
        if (!runs.contains(claim.run)) {
            try {
                runs[claim.run] = experiment::read_complete_run(folder, registry);
            } catch (const Error& e) {
                rethrow_with_prefix(e, claim.at + "/run: ");
            }
        }
        auto claim_rows = experiment::evaluate_claim(claim, runs[claim.run], folder.string());
        rows.insert(rows.end(), claim_rows.begin(), claim_rows.end());
    }
    write_file_atomically(args.out, experiment::claims_csv(rows));
    if (!args.markdown.empty()) write_file_atomically(args.markdown, experiment::claims_markdown(rows));
    std::cout << fmt::format("{}: {} claim(s), {} comparison(s) on the runs under {}\n", args.claims, claims.size(),
                             rows.size(), args.runs)
              << experiment::claims_text(rows) << args.out << "\n";
    if (!args.markdown.empty()) std::cout << args.markdown << "\n";
    return kExitSuccess;
}

const CommandRegistration registration{"claims", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "claims", "Measure every claim of a claims file on finished run folders: paired differences (or speed-up "
                  "ratios) with 95% bootstrap intervals, Wilcoxon p and a verdict (docs/statistics.md)");
    auto args = std::make_shared<ClaimsArgs>();
    cmd->add_option("claims", args->claims, "Claims file (schemas/claims.schema.json)")
        ->required()
        ->type_name("CLAIMS.json");
    cmd->add_option("--runs", args->runs, "Folder holding the run folders the claims name")
        ->required()
        ->type_name("RUNS_DIR");
    cmd->add_option("--out", args->out, "CSV to write: one row per variant x baseline")->required()->type_name("FILE");
    cmd->add_option("--markdown", args->markdown, "Also write the rows as one Markdown table")->type_name("FILE");
    return std::function<int()>([args, &global] { return claims(*args, global); });
}};

}  // namespace
}  // namespace ebnn::app

// `ebnn claims CLAIMS.json --runs RUNS_DIR --out claims.csv [--markdown claims.md] [--verdicts verdicts.md]
//   [--rows FILE.csv]...`:
// every claim of CLAIMS.json (schemas/claims.schema.json) measured on the
// finished run folders under RUNS_DIR, each variant against each baseline
// paired by seed, with intervals, a Wilcoxon test and the protocol's
// verdict (docs/statistics.md, "Claims"); then the rows of other programs'
// claims.csv files (the cup example's), in the same table.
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
    std::string verdicts;
    std::vector<std::string> rows;  ///< claims.csv files whose rows follow
};

// The run folder `name` under RUNS_DIR, read once however many claims use it.
const std::vector<experiment::RunResult>& run_folder(std::map<std::string, std::vector<experiment::RunResult>>& runs,
                                                     const fs::path& runs_dir, const std::string& name,
                                                     PluginRegistry& registry, const std::string& at) {
    auto it = runs.find(name);
    if (it != runs.end()) return it->second;
    try {
        return runs[name] = experiment::read_complete_run(runs_dir / name, registry);
    } catch (const Error& e) {
        rethrow_with_prefix(e, at);
    }
}

int claims(const ClaimsArgs& args, const GlobalOptions& global) {
    const auto claims = experiment::read_claims(args.claims);
    // Read before any measuring: a bad file fails at once.
    std::vector<experiment::ClaimRow> extra;
    for (const auto& file : args.rows) {
        auto file_rows = experiment::read_claims_csv(file);
        extra.insert(extra.end(), file_rows.begin(), file_rows.end());
    }
    PluginRegistry registry(global.plugin_path);
    std::map<std::string, std::vector<experiment::RunResult>> runs;
    std::vector<experiment::ClaimRow> rows;
    for (const auto& claim : claims) {
        const auto& variant_runs = run_folder(runs, args.runs, claim.run, registry, claim.at + "/run: ");
        const std::string baseline_run = claim.baseline_run.empty() ? claim.run : claim.baseline_run;
        const auto& baseline_runs = run_folder(runs, args.runs, baseline_run, registry, claim.at + "/baseline_run: ");
        auto claim_rows =
            experiment::evaluate_claim(claim, variant_runs, (fs::path(args.runs) / claim.run).string(), baseline_runs,
                                       (fs::path(args.runs) / baseline_run).string());
        rows.insert(rows.end(), claim_rows.begin(), claim_rows.end());
    }
    const std::size_t measured = rows.size();
    rows.insert(rows.end(), extra.begin(), extra.end());
    write_file_atomically(args.out, experiment::claims_csv(rows));
    if (!args.markdown.empty()) write_file_atomically(args.markdown, experiment::claims_markdown(rows));
    if (!args.verdicts.empty()) write_file_atomically(args.verdicts, experiment::claims_verdicts_markdown(rows));
    std::cout << fmt::format("{}: {} claim(s), {} comparison(s) on the runs under {}{}\n", args.claims, claims.size(),
                             measured, args.runs,
                             args.rows.empty() ? std::string()
                                               : fmt::format("; {} row(s) from {}", extra.size(),
                                                             fmt::join(args.rows, ", ")))
              << experiment::claims_text(rows) << args.out << "\n";
    if (!args.markdown.empty()) std::cout << args.markdown << "\n";
    if (!args.verdicts.empty()) std::cout << args.verdicts << "\n";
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
    cmd->add_option("--verdicts", args->verdicts,
                    "Also write one Markdown line per claim and baseline: the result and the verdict")
        ->type_name("FILE");
    cmd->add_option("--rows", args->rows,
                    "A claims.csv of rows measured elsewhere (e.g. ebnn-cup's) to append to both outputs; repeatable")
        ->type_name("FILE.csv");
    return std::function<int()>([args, &global] { return claims(*args, global); });
}};

}  // namespace
}  // namespace ebnn::app

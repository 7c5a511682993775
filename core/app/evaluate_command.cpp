// `ebnn evaluate RUN_DIR [--conditions FILE] [--starts N] [--variant V] [--seed S]`:
// the saved Qs of a run (`ebnn run --save-q`) evaluated greedily again, in
// the training world and each test world, from the run's own test starts.
// With the run's starts and worlds it gives the run's final test success
// exactly, and says so per unit; a difference exits with code 1.
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/saved_run.hpp"
#include "ebnn/files.hpp"
#include "ebnn/registry.hpp"
#include "exit_codes.hpp"

namespace ebnn::app {
namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
    std::string dir;
    std::string conditions;
    int starts = 0;
    std::string variant;
    std::string seed;
    std::string csv;
};

std::string csv_text(const std::string& text) {
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

int evaluate(const EvaluateArgs& args, const GlobalOptions& global) {
    PluginRegistry registry(global.plugin_path);
    const auto run = experiment::open_saved_run(args.dir, registry);
    const std::optional<std::uint64_t> seed =
        args.seed.empty() ? std::nullopt : std::optional<std::uint64_t>(std::stoull(args.seed));
    const auto units = experiment::select_units(run, args.variant, seed);
    std::vector<experiment::TestWorld> extra;
    if (!args.conditions.empty()) extra = experiment::read_conditions_file(args.conditions, run.plan, registry);

    std::cout << fmt::format("{}: experiment '{}', {} unit(s); greedy policy of each saved Q{}\n", run.dir.string(),
                             run.plan.name, units.size(),
                             args.starts > 0 ? fmt::format(" from the first {} test starts", args.starts)
                                             : std::string(" from the run's test starts"));
    std::cout << fmt::format("  {:<28} {:>6}  {:<20} {:>6} {:>8} {:>8}  {}\n", "variant", "seed", "world", "starts",
                             "success", "steps", "the run's (success, steps)");
    std::string csv = "variant,seed,world,starts,test_success,test_mean_steps,run_test_success,run_test_mean_steps\n";
    int compared = 0, same = 0;
    for (const auto* unit : units) {
        const auto saved = experiment::load_unit_q(run, *unit, registry);
        auto worlds = args.conditions.empty() ? experiment::worlds_of(run.plan, *unit->variant)
                                              : std::vector<experiment::TestWorld>{{"training", run.plan.environment}};
        worlds.insert(worlds.end(), extra.begin(), extra.end());
        const int starts = args.starts > 0 ? args.starts : unit->variant->evaluation.test_starts;
        for (std::size_t k = 0; k < worlds.size(); ++k) {
            const auto& world = worlds[k];
            const auto eval = experiment::evaluate_saved_q(saved.q, *unit->variant, unit->seed, world, starts, registry);
            // The run tested the config's worlds from its own starts: those numbers must come out again.
            const bool from_file = !args.conditions.empty() && k > 0;
            std::optional<rl::Evaluation> recorded;
            if (!from_file && starts == unit->variant->evaluation.test_starts)
                recorded = experiment::recorded_result(run, *unit, world.name);
            std::string verdict;
            if (recorded) {
                const bool equal = recorded->success_rate == eval.success_rate && recorded->mean_steps == eval.mean_steps;
                ++compared;
                same += equal ? 1 : 0;
                verdict = fmt::format("{:.3f} {:.2f} {}", recorded->success_rate, recorded->mean_steps,
                                      equal ? "same" : "DIFFERS");
            }
            std::cout << fmt::format("  {:<28} {:>6}  {:<20} {:>6} {:>8.3f} {:>8.2f}  {}\n", unit->variant->name,
                                     unit->seed, world.name, starts, eval.success_rate, eval.mean_steps, verdict);
            csv += fmt::format("{},{},{},{},{},{},{},{}\n", csv_text(unit->variant->name), unit->seed,
                               csv_text(world.name), starts, eval.success_rate, eval.mean_steps,
                               recorded ? fmt::format("{}", recorded->success_rate) : "",
                               recorded ? fmt::format("{}", recorded->mean_steps) : "");
        }
    }
    if (!args.csv.empty()) {
        write_file_atomically(args.csv, csv);
        std::cout << args.csv << "\n";
    }
    if (compared > 0)
        std::cout << fmt::format("reproduced the run's own test results in {} of {} comparison(s){}\n", same, compared,
                                 same == compared ? "" : ": the saved policies do not act as the run's did");
    return same == compared ? kExitSuccess : kExitCheckFailed;
}

const CommandRegistration registration{"evaluate", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "evaluate", "Evaluate the saved Qs of a run folder (ebnn run --save-q) greedily again, in the training "
                    "world and test worlds; compares with the run's own results (exit 1 if they differ)");
    auto args = std::make_shared<EvaluateArgs>();
    cmd->add_option("run_dir", args->dir, "Run folder written by `ebnn run --save-q`")->required()->type_name("RUN_DIR");
    cmd->add_option("--conditions", args->conditions,
                    "Test worlds to use instead of the config's: JSON {\"conditions\": [{\"name\", \"params\"}]} "
                    "(schemas/conditions.schema.json); the training world is always evaluated")
        ->type_name("FILE")
        ->check(CLI::ExistingFile);
    cmd->add_option("--starts", args->starts, "Test starts per world: the first N of the run's (default: as many as "
                                              "the run used)")
        ->check(CLI::Range(1, 1000000));
    cmd->add_option("--variant", args->variant, "Only this variant (its name in the config)")->type_name("NAME");
    cmd->add_option("--seed", args->seed, "Only this run seed")
        ->type_name("SEED")
        ->check(CLI::Validator(experiment::seed_text_error, "SEED", "seed"));
    cmd->add_option("--csv", args->csv, "Also write the results as CSV")->type_name("FILE");
    return std::function<int()>([args, &global] { return evaluate(*args, global); });
}};

}  // namespace
}  // namespace ebnn::app

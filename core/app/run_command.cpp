// `ebnn run CONFIG.json`: read the config (with the command line's --set,
// --episodes, --seeds and --sweep applied) into a validated plan, then run
// it into its run folder (experiment/run_folder.hpp). `--check` stops after
// the plan. Progress goes to stderr, the summary to stdout.
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "command_line.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"
#include "mpi_run.hpp"
#include "run_progress.hpp"

namespace ebnn::app {
namespace {

struct RunArgs {
    std::string config;
    std::string out;
    int threads = 0;
    experiment::ConfigOverrides overrides;
    int episodes = 0;
    bool quiet = false;
    bool verbose = false;
    bool check = false;
    bool resume = false;
    bool overwrite = false;
    bool save_q = false;
};

// Test hook (tests/experiment): the process kills itself with SIGKILL after
// this many units of this invocation, as `kill -9` would, so that a test can
// resume a run cut at a known point.
std::size_t kill_after_units() {
    const char* text = std::getenv("EBNN_TEST_KILL_AFTER_UNITS");
    return text ? static_cast<std::size_t>(std::strtoull(text, nullptr, 10)) : 0;
}

void add_options(CLI::App* cmd, RunArgs& args) {
    cmd->add_option("config", args.config, "Experiment config (JSON, schemas/experiment.schema.json)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", args.out, "Run folder to write (default: runs/<experiment name>); an existing one is "
                                       "refused unless --resume or --overwrite")
        ->type_name("DIR");
    auto* resume = cmd->add_flag("--resume", args.resume,
                                 "Continue the run in --out: keep its finished units, run the others (the config "
                                 "must be the same)");
    cmd->add_flag("--overwrite", args.overwrite,
                  "Replace the run in --out (the new run is built beside it and replaces it when complete)")
        ->excludes(resume);
    cmd->add_option("--threads", args.threads, "Runs in parallel (default: the config's 'threads')")
        ->check(CLI::Range(1, 256));
    cmd->add_option("--set", args.overrides.sets,
                    "Set a config key: PATH=VALUE, PATH dotted (learner.episodes, variants.1.learner.epsilon) or a "
                    "JSON pointer, VALUE JSON (a bare word is a string); repeatable")
        ->type_name("PATH=VALUE");
    cmd->add_option("--episodes", args.episodes, "Episodes of every variant (sets learner.episodes)")
        ->check(CLI::Range(1, 1000000));
    // Checked as text: CLI11 reads a uint64 with strtoull, which takes "-1" as 2^64 - 1.
    cmd->add_option("--seeds", args.overrides.seeds, "Run seeds, replacing the config's 'seeds'")
        ->delimiter(',')
        ->check(CLI::Validator(experiment::seed_text_error, "SEED", "seed"));
    cmd->add_option("--sweep", args.overrides.sweeps,
                    "Run every variant once per value: PATH=V1,V2,... (PATH in a variant's blocks); several "
                    "--sweep form a grid")
        ->type_name("PATH=V1,V2");
    cmd->add_flag("--save-q", args.save_q,
                  "Save each run's final Q in the run folder (runs/<variant>-seed<seed>.q/), for `ebnn evaluate` "
                  "and `ebnn trajectory`");
    auto* quiet = cmd->add_flag("--quiet,-q", args.quiet, "No progress; only the summary");
    cmd->add_flag("--verbose,-v", args.verbose, "Also one progress line per episode")->excludes(quiet);
    cmd->add_flag("--check", args.check, "Only validate the config (and its plugins) and print it resolved");
}

int run(const RunArgs& args, const GlobalOptions& global) {
    PluginRegistry registry(global.plugin_path);
    experiment::ConfigOverrides overrides = args.overrides;
    if (args.episodes > 0) overrides.episodes = args.episodes;
    const auto plan = experiment::load_experiment(args.config, registry, overrides);
    if (args.check) {
        std::cout << plan.resolved.dump(2) << "\n"
                  << fmt::format("{}: valid; {} variant(s), environment with {} observations and {} actions\n",
                                 args.config, plan.variants.size(), plan.observation_dim, plan.action_count);
        return 0;
    }
    experiment::RunOptions options;
    options.out_dir = args.out.empty() ? std::filesystem::path("runs") / plan.name : std::filesystem::path(args.out);
    options.threads = args.threads;
    options.existing = args.resume      ? experiment::ExistingRun::resume
                       : args.overwrite ? experiment::ExistingRun::overwrite
                                        : experiment::ExistingRun::refuse;
    options.save_q = args.save_q;
    options.command_line = command_line();
    const int threads = options.threads > 0 ? options.threads : plan.threads;
    auto launched = launched_scheduler(threads);
    if (launched) options.scheduler = launched.get();
    const bool leader = !launched || launched->leader();
    const int processes = launched ? launched->processes() : 1;

    const Verbosity verbosity = args.quiet ? Verbosity::quiet : args.verbose ? Verbosity::verbose : Verbosity::normal;
    // Under MPI every process reports, each line naming its process.
    const std::string prefix = processes > 1 ? fmt::format("process {}{}: ", ::getpid(), leader ? " (leader)" : "") : "";
    RunProgress progress(std::cerr, verbosity, ::isatty(STDERR_FILENO) != 0, prefix);
    const std::size_t kill_after = kill_after_units();
    std::size_t finished = 0;
    options.on_start = [&](std::size_t units, std::size_t kept, long long episodes) {
        progress.start(units, kept, episodes);
    };
    options.progress = [&](const experiment::RunResult& r, const experiment::EpisodeRecord& e, int total) {
        progress.episode(r, e, total);
    };
    options.on_unit = [&](const experiment::RunResult& r, std::size_t done, std::size_t units) {
        progress.unit_done(r, done, units);
        if (kill_after > 0 && ++finished >= kill_after) std::raise(SIGKILL);
    };
    options.on_message = [&](const std::string& text) { progress.message(text); };
    if (leader && verbosity != Verbosity::quiet)
        std::cerr << fmt::format("{}: {} variant(s) x {} seed(s), {} thread(s){}; writing {}\n", plan.name,
                                 plan.variants.size(), plan.seeds.size(), threads,
                                 processes > 1 ? fmt::format(" on each of {} processes", processes) : "",
                                 options.out_dir.string());
    const auto result = experiment::run_experiment(plan, registry, options);
    progress.finish();
    if (!leader) return 0;
    std::cout << experiment::format_summary(result.summary);
    std::cout << "results: " << options.out_dir.string() << "\n";
    return 0;
}

const CommandRegistration registration{"run", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("run", "Run an experiment config (EBNN Q-learning; see examples/configs)");
    auto args = std::make_shared<RunArgs>();
    add_options(cmd, *args);
    return std::function<int()>([args, &global] {
        return run_on_every_rank("ebnn", [&]() -> int { return run(*args, global); });
    });
}};

}  // namespace
}  // namespace ebnn::app

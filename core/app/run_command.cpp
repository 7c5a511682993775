// `ebnn run CONFIG.json`: read the config into a validated plan
// (environment, domain theory, Q approximator, arbitration, learner, seeds,
// variants), then run it and write its run folder. `--check` stops after the plan.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::app {
namespace {

struct RunArgs {
    std::string config;
    std::string out;
    int threads = 0;
    std::vector<std::uint64_t> seeds;
    bool quiet = false;
    bool check = false;
};

const CommandRegistration registration{"run", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("run", "Run an experiment config (EBNN Q-learning; see examples/configs)");
    auto args = std::make_shared<RunArgs>();
    cmd->add_option("config", args->config, "Experiment config (JSON, schemas/experiment.schema.json)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", args->out, "Run folder to write (default: runs/<experiment name>)")->type_name("DIR");
    cmd->add_option("--threads", args->threads, "Runs in parallel (default: the config's 'threads')")
        ->check(CLI::Range(1, 256));
    // Checked as text: CLI11 reads a uint64 with strtoull, which takes "-1" as 2^64 - 1.
    cmd->add_option("--seeds", args->seeds, "Run seeds, replacing the config's 'seeds'")
        ->delimiter(',')
        ->check(CLI::Validator(experiment::seed_text_error, "SEED", "seed"));
    cmd->add_flag("--quiet,-q", args->quiet, "No per-episode progress; only the final summary");
    cmd->add_flag("--check", args->check, "Only validate the config (and its plugins) and print it resolved");
    return std::function<int()>([args, &global] {
        PluginRegistry registry(global.plugin_path);
        const auto plan = experiment::load_experiment(args->config, registry);
        if (args->check) {
            std::cout << plan.resolved.dump(2) << "\n"
                      << fmt::format("{}: valid; {} variant(s), environment with {} observations and {} actions\n",
                                     args->config, plan.variants.size(), plan.observation_dim,
                                     plan.action_count);
            return 0;
        }
        experiment::RunOptions options;
        options.out_dir = args->out.empty() ? std::filesystem::path("runs") / plan.name : std::filesystem::path(args->out);
        options.threads = args->threads;
        options.seeds = args->seeds;
        if (!args->quiet)
            options.progress = [](const experiment::RunResult& run, const experiment::EpisodeRecord& e, int total) {
                std::cout << fmt::format(
                                 "{:<24} seed {:<4} episode {:>4}/{:<4} steps {:>4} return {:>6.1f} | test success "
                                 "{:.2f} steps {:>5.1f} | alpha {:.2f} | {:.2f} s\n",
                                 run.variant, run.seed, e.episode, total, e.steps, e.total_reward, e.test_success,
                                 e.test_mean_steps, e.mean_alpha, e.seconds)
                          << std::flush;
            };
        const auto seeds = options.seeds.empty() ? plan.seeds : options.seeds;
        if (!args->quiet)
            std::cout << fmt::format("{}: {} variant(s) x {} seed(s), {} thread(s); writing {}\n", plan.name,
                                     plan.variants.size(), seeds.size(),
                                     options.threads > 0 ? options.threads : plan.threads,
                                     options.out_dir.string());
        const auto result = experiment::run_experiment(plan, registry, options);
        std::cout << experiment::format_summary(result.summary);
        std::cout << "results: " << options.out_dir.string() << "\n";
        return 0;
    });
}};

}  // namespace
}  // namespace ebnn::app

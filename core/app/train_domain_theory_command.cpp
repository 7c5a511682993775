// `ebnn train-domain-theory CONFIG.json --out DIR`: train (once) the action
// models a config's domain_theory block describes, save them as a domain
// theory folder that configs can name in "domain_theory": {"path": ...}, and
// print their test RMS error (paper Fig. 14).
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::app {
namespace {

struct TrainArgs {
    std::string config;
    std::string out;
    std::string variant;
    std::uint64_t seed = 1;
};

const CommandRegistration registration{"train-domain-theory", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand("train-domain-theory",
                                   "Train and save the action models of an experiment config's domain theory");
    auto args = std::make_shared<TrainArgs>();
    cmd->add_option("config", args->config, "Experiment config (JSON)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out", args->out, "Folder to write (manifest.json + one model file per action)")
        ->required()
        ->type_name("DIR");
    cmd->add_option("--seed", args->seed,
                    "Run seed; the domain theory uses its 'domain_theory' stream, as `ebnn run` does (default 1)")
        ->check(CLI::Validator(experiment::seed_text_error, "SEED", "seed"));
    cmd->add_option("--variant", args->variant, "Variant whose domain_theory block to use (default: the first)");
    return std::function<int()>([args, &global] {
        PluginRegistry registry(global.plugin_path);
        const auto plan = experiment::load_experiment(args->config, registry);
        const experiment::VariantPlan* variant = &plan.variants.front();
        if (!args->variant.empty()) {
            variant = nullptr;
            for (const auto& v : plan.variants)
                if (v.name == args->variant) variant = &v;
            if (!variant) throw ebnn::ConfigError(args->config + ": no variant named '" + args->variant + "'");
        }
        const auto& dt = variant->domain_theory;
        if (dt.source == experiment::DomainTheoryPlan::Source::saved)
            throw ebnn::ConfigError(args->config + ": " + variant->origin.at("domain_theory") +
                                    "/path: this domain theory is loaded, not trained");
        if (dt.source == experiment::DomainTheoryPlan::Source::none)
            throw ebnn::ConfigError(args->config + ": " + variant->origin.at("arbitration") +
                                    "/policy: variant '" + variant->name +
                                    "' learns by induction alone; it has no domain theory to train");
        const auto s = dt.for_run(args->seed);
        const auto trained = experiment::train_domain_theory(s, registry, args->out);
        std::cout << fmt::format("trained {} action models ({} '{}', {} examples each): test RMS {:.5f}\n",
                                 plan.action_count, "approximator", s.plugin, s.examples_per_action,
                                 trained.test_rms);
        std::cout << "saved to " << args->out << "\n";
        return 0;
    });
}};

}  // namespace
}  // namespace ebnn::app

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
#include "ebnn/random.hpp"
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
        const auto config = experiment::load_experiment(args->config, registry);
        const experiment::Variant* variant = &config.variants.front();
        if (!args->variant.empty()) {
            variant = nullptr;
            for (const auto& v : config.variants)
                if (v.name == args->variant) variant = &v;
            if (!variant) throw ebnn::ConfigError(args->config + ": no variant named '" + args->variant + "'");
        }
        const auto& c = variant->config;
        const auto& dt = c["domain_theory"];
        if (!dt["path"].get<std::string>().empty())
            throw ebnn::ConfigError(args->config + ": " + variant->origin.at("domain_theory") +
                              "/path: this domain theory is loaded, not trained");
        const auto s = experiment::DomainTheorySettings::from_config(c, args->seed);
        const auto trained = experiment::train_domain_theory(s, registry, args->out);
        std::cout << fmt::format("trained {} action models ({} '{}', {} examples each): test RMS {:.5f}\n",
                                 config.action_count, "approximator", s.plugin, s.examples_per_action,
                                 trained.test_rms);
        std::cout << "saved to " << args->out << "\n";
        return 0;
    });
}};

}  // namespace
}  // namespace ebnn::app

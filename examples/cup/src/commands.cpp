#include "cup/commands.hpp"

#include <chrono>
#include <sstream>

#include <fmt/format.h>

#include "cup/claims.hpp"
#include "cup/domain_theory.hpp"
#include "cup/ebl_demo.hpp"
#include "cup/experiment.hpp"
#include "cup/report.hpp"
#include "ebnn/experiment/claims_table.hpp"
#include "ebnn/files.hpp"
#include "ebnn/random.hpp"

namespace ebnn::cup {

namespace fs = std::filesystem;

namespace {

/// Prints to `out` and keeps a copy for the results folder.
class Tee {
public:
    explicit Tee(std::ostream& out) : out_(out) {}
    template <class T>
    Tee& operator<<(const T& value) {
        std::ostringstream s;
        s << value;
        out_ << s.str() << std::flush;
        text_ += s.str();
        return *this;
    }
    const std::string& text() const { return text_; }

private:
    std::ostream& out_;
    std::string text_;
};

}  // namespace

std::string run_ebl_command(const CupConfig& config, const std::optional<fs::path>& rules_override, std::ostream& out) {
    Tee tee(out);
    std::vector<fs::path> files;
    if (rules_override) files.push_back(*rules_override);
    else {
        files.push_back(config.rules);
        files.insert(files.end(), config.faulty_rules.begin(), config.faulty_rules.end());
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
        const auto theory = HornTheory::load(files[i], feature_list());
        tee << fmt::format("=== symbolic EBL with the domain theory {} ===\n", files[i].filename().string());
        for (const auto& r : theory.rules()) tee << fmt::format("  {:<50} % line {}\n", to_string(r), r.line);
        if (!theory.has_rules_for("is_cup"))
            throw RuleFileError(files[i].string(), 1, "the rule file has no rule for the goal 'is_cup'");
        tee << "\n";
        std::ostringstream steps;
        const auto outcome = run_ebl(theory, figure1_examples(), steps);
        tee << steps.str();
        std::ostringstream check;
        print_rule_check(check, check_rules(outcome.memory, derive_seed(config.seed, "ebl-check"), config.check_objects));
        tee << check.str() << "\n";
    }
    return tee.text();
}

std::string run_ebnn_command(const CupConfig& config, std::ostream& out) {
    Tee tee(out);
    const auto start = std::chrono::steady_clock::now();
    PluginRegistry registry(config.plugin_path);
    // Refuse bad network parameters before any training; record the plugin's defaults too.
    nlohmann::json resolved = config.resolved;
    resolved["domain_theory"]["network"]["params"] = registry.resolve_params(
        config.domain_theory.network.approximator, config.domain_theory.network.params,
        "config: at /domain_theory/network/params");
    resolved["target"]["network"]["params"] = registry.resolve_params(
        config.target_net.approximator, config.target_net.params, "config: at /target/network/params");
    write_file_atomically(config.output_dir / "config.json", resolved.dump(2) + "\n");

    // One well-trained theory, explained on one example of Fig. 1(a).
    const NeuralDomainTheory theory = train_domain_theory(registry, config.domain_theory, config.strong_examples,
                                                          derive_seed(config.seed, "demo-theory"), "domain_theory");
    std::ostringstream chain;
    chain << fmt::format("=== EBNN: the neural domain theory (f1, f2, f3 trained on {} examples each) ===\n",
                         config.strong_examples);
    const auto examples = figure1_examples();
    const int index = config.chain_example;
    print_chain_explanation(chain, theory, examples[static_cast<std::size_t>(index - 1)], index);
    tee << chain.str() << "\n";
    write_file_atomically(config.output_dir / "chain.txt", chain.str());

    tee << fmt::format("=== EBNN vs backprop: n = {}, {} ===\n", nlohmann::json(config.n_values).dump(),
                       repeat_range(config));
    const ExperimentResults results = run_experiment(config, registry, &out);
    const std::string table = results_table(results, config);
    tee << table;
    write_file_atomically(config.output_dir / "results.txt", table);
    write_file_atomically(config.output_dir / "results.csv", results_csv(results));
    const auto paired = paired_vs_backprop(results);
    write_file_atomically(config.output_dir / "paired.csv", paired_csv(paired));
    write_file_atomically(config.output_dir / "repeats.csv", repeats_csv(results));
    write_file_atomically(config.output_dir / "claims.csv", experiment::claims_csv(claim_rows(results, paired, config)));
    std::ostringstream log;
    const bool plotted = write_plot(config.output_dir, results, config, log);
    tee << log.str();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    tee << fmt::format("wrote {}/{{config.json, chain.txt, results.txt, results.csv, paired.csv, repeats.csv, "
                       "claims.csv, results.gp{}}} ({:.1f} s)\n",
                       config.output_dir.string(), plotted ? ", results.png" : "", seconds);
    return tee.text();
}

}  // namespace ebnn::cup

#include "cup/ebl_demo.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

namespace ebnn::cup {

namespace {
void print_indented_proof(std::ostream& out, const ProofNode& proof, const HornTheory& theory, std::size_t example) {
    // Checked before printing, so that a refused proof prints nothing.
    if (const std::size_t lines = proof_lines(proof); lines > kMaxProofLines)
        throw RuleFileError(theory.file(), proof.rule ? proof.rule->line : 0,
                            fmt::format("the proof of '{}' for example {} is {} lines long, more than the limit of "
                                        "{} (kMaxProofLines)",
                                        proof.predicate, example, lines, kMaxProofLines));
    std::ostringstream tree;
    print_proof(tree, proof, std::filesystem::path(theory.file()).filename().string());
    std::istringstream lines(tree.str());
    for (std::string line; std::getline(lines, line);) out << "    " << line << "\n";
}
}  // namespace

EblOutcome run_ebl(const HornTheory& theory, const std::vector<LabelledObject>& examples, std::ostream& out) {
    EblOutcome outcome;
    for (std::size_t i = 0; i < examples.size(); ++i) {
        const auto& ex = examples[i];
        out << fmt::format("example {}: {}  ->  is_cup? {}\n", i + 1, describe(ex.object), ex.is_cup ? "yes" : "no");
        const auto proof = explain(theory, "is_cup", facts(ex.object));
        if (!ex.is_cup) {
            if (proof) {
                ++outcome.negatives_proved;
                out << "  the theory proves is_cup for this NEGATIVE example: it contradicts the data\n";
                print_indented_proof(out, *proof, theory, i + 1);
            } else {
                out << "  negative example: not explained (nothing to learn)\n";
            }
            out << "\n";
            continue;
        }
        ++outcome.positives;
        if (!proof) {
            out << "  explain: the theory CANNOT explain this positive example; nothing is learned\n\n";
            continue;
        }
        ++outcome.explained;
        out << "  explain (proof tree):\n";
        print_indented_proof(out, *proof, theory, i + 1);
        Rule rule = analyze(*proof);
        out << "  analyze (weakest precondition = the proof's leaves): " << to_string(rule) << "\n";
        std::string dropped;
        const Facts example_facts = facts(ex.object);
        for (const auto& name : feature_names())
            if (example_facts.at(name) && std::find(rule.body.begin(), rule.body.end(), name) == rule.body.end())
                dropped += (dropped.empty() ? "" : ", ") + name;
        out << "           true in the example but not in the proof, so dropped: " << dropped << "\n";
        const bool added = outcome.memory.refine(rule);
        out << "  refine: " << (added ? "added to the rule memory" : "already in the rule memory") << "\n\n";
    }
    out << fmt::format("explained {} of {} positive examples; learned {} rule(s):\n", outcome.explained,
                       outcome.positives, outcome.memory.rules().size());
    for (const auto& r : outcome.memory.rules()) out << "  " << to_string(r) << "\n";
    return outcome;
}

RuleCheck check_rules(const RuleMemory& memory, std::uint64_t seed, std::size_t n) {
    RuleCheck check;
    CupGenerator generator(seed, std::nullopt);
    for (std::size_t i = 0; i < n; ++i) {
        const CupObject o = generator.next();
        const bool truth = is_cup(o);
        const bool said = memory.classify("is_cup", facts(o));
        ++check.tested;
        if (said && !truth) ++check.false_positives;
        if (!said && truth) ++check.false_negatives;
        if (said != truth && !check.first_error) check.first_error = LabelledObject{o, truth};
    }
    return check;
}

void print_rule_check(std::ostream& out, const RuleCheck& check) {
    out << fmt::format("learned rules vs. the true concept (Fig. 1b) on {} random objects: {} errors "
                       "({} false positives, {} false negatives)\n",
                       check.tested, check.false_positives + check.false_negatives, check.false_positives,
                       check.false_negatives);
    if (check.first_error)
        out << fmt::format("  e.g. {}  is_cup? {}, but the learned rules say {}\n", describe(check.first_error->object),
                           check.first_error->is_cup ? "yes" : "no", check.first_error->is_cup ? "no" : "yes");
}

}  // namespace ebnn::cup

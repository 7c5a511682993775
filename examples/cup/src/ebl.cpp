#include "cup/ebl.hpp"

#include <algorithm>
#include <set>

namespace ebnn::cup {

ProofPtr Prover::prove(const std::string& goal) {
    if (const auto it = table_.find(goal); it != table_.end()) return it->second;
    ProofPtr result;
    if (theory_.is_feature(goal)) {
        const auto it = facts_.find(goal);
        if (it != facts_.end() && it->second) result = std::make_shared<const ProofNode>(ProofNode{goal, nullptr, {}});
    } else {
        // The theory is acyclic and its depth bounded (checked when parsed),
        // so this recursion ends and stays shallow.
        for (const std::size_t index : theory_.rules_for(goal)) {
            const Rule& rule = theory_.rules()[index];
            ++rule_applications_;
            ProofNode node{goal, &rule, {}};
            bool ok = true;
            for (const auto& b : rule.body) {
                auto child = prove(b);
                if (!child) {
                    ok = false;
                    break;
                }
                node.children.push_back(std::move(child));
            }
            if (ok) {
                result = std::make_shared<const ProofNode>(std::move(node));
                break;
            }
        }
    }
    table_.emplace(goal, result);
    return result;
}

namespace {

struct ProofPrinter {
    std::ostream& out;
    const std::string& file;
    std::set<const ProofNode*> printed;  // rule nodes printed in full

    void print(const ProofNode& node, const std::string& prefix, bool last, bool root) {
        std::string line = root ? "" : prefix + (last ? "`-- " : "|-- ");
        line += node.predicate;
        const std::size_t width = 36;
        if (line.size() < width) line.append(width - line.size(), ' ');
        if (!node.rule) {
            out << line << "  feature: true\n";
            return;
        }
        if (!printed.insert(&node).second) {
            out << line << "  proved above  [" << file << ":" << node.rule->line << "]\n";
            return;
        }
        out << line << "  by " << to_string(*node.rule) << "  [" << file << ":" << node.rule->line << "]\n";
        const std::string child_prefix = root ? "" : prefix + (last ? "    " : "|   ");
        for (std::size_t i = 0; i < node.children.size(); ++i)
            print(*node.children[i], child_prefix, i + 1 == node.children.size(), false);
    }
};

// Each shared subproof is visited once: its leaves are already collected.
void collect_leaves(const ProofNode& node, std::vector<std::string>& leaves, std::set<const ProofNode*>& seen) {
    if (!node.rule) {
        if (std::find(leaves.begin(), leaves.end(), node.predicate) == leaves.end())
            leaves.push_back(node.predicate);
        return;
    }
    if (!seen.insert(&node).second) return;
    for (const auto& c : node.children) collect_leaves(*c, leaves, seen);
}

void count_lines(const ProofNode& node, std::set<const ProofNode*>& seen, std::size_t& lines) {
    if (!node.rule || !seen.insert(&node).second) return;
    lines += node.children.size();
    for (const auto& c : node.children) count_lines(*c, seen, lines);
}

}  // namespace

ProofPtr explain(const HornTheory& theory, const std::string& goal, const Facts& facts) {
    return Prover(theory, facts).prove(goal);
}

void print_proof(std::ostream& out, const ProofNode& proof, const std::string& file) {
    ProofPrinter{out, file, {}}.print(proof, "", true, true);
}

std::size_t proof_lines(const ProofNode& proof) {
    std::set<const ProofNode*> seen;
    std::size_t lines = 1;  // the root
    count_lines(proof, seen, lines);
    return lines;
}

Rule analyze(const ProofNode& proof) {
    Rule rule;
    rule.head = proof.predicate;
    std::set<const ProofNode*> seen;
    collect_leaves(proof, rule.body, seen);
    return rule;
}

bool RuleMemory::refine(Rule rule) {
    const std::set<std::string> body(rule.body.begin(), rule.body.end());
    for (const auto& r : rules_)
        if (r.head == rule.head && std::set<std::string>(r.body.begin(), r.body.end()) == body) return false;
    rules_.push_back(std::move(rule));
    return true;
}

bool RuleMemory::classify(const std::string& goal, const Facts& facts) const {
    return std::any_of(rules_.begin(), rules_.end(), [&](const Rule& r) {
        return r.head == goal && std::all_of(r.body.begin(), r.body.end(), [&](const std::string& b) {
                   const auto it = facts.find(b);
                   return it != facts.end() && it->second;
               });
    });
}

}  // namespace ebnn::cup

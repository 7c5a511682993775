#include "cup/ebl.hpp"

#include <algorithm>
#include <set>

namespace ebnn::cup {

namespace {

std::optional<ProofNode> prove(const HornTheory& theory, const std::string& goal, const Facts& facts) {
    if (theory.is_feature(goal)) {
        const auto it = facts.find(goal);
        if (it == facts.end() || !it->second) return std::nullopt;
        return ProofNode{goal, nullptr, {}};
    }
    // The theory is acyclic (checked when parsed), so this recursion ends.
    for (const auto& rule : theory.rules()) {
        if (rule.head != goal) continue;
        ProofNode node{goal, &rule, {}};
        bool ok = true;
        for (const auto& b : rule.body) {
            auto child = prove(theory, b, facts);
            if (!child) {
                ok = false;
                break;
            }
            node.children.push_back(std::move(*child));
        }
        if (ok) return node;
    }
    return std::nullopt;
}

void print_node(std::ostream& out, const ProofNode& node, const std::string& file, const std::string& prefix,
                bool last, bool root) {
    std::string line = root ? "" : prefix + (last ? "`-- " : "|-- ");
    line += node.predicate;
    const std::size_t width = 36;
    if (line.size() < width) line.append(width - line.size(), ' ');
    if (node.rule)
        out << line << "  by " << to_string(*node.rule) << "  [" << file << ":" << node.rule->line << "]\n";
    else
        out << line << "  feature: true\n";
    const std::string child_prefix = root ? "" : prefix + (last ? "    " : "|   ");
    for (std::size_t i = 0; i < node.children.size(); ++i)
        print_node(out, node.children[i], file, child_prefix, i + 1 == node.children.size(), false);
}

void collect_leaves(const ProofNode& node, std::vector<std::string>& leaves) {
    if (!node.rule) {
        if (std::find(leaves.begin(), leaves.end(), node.predicate) == leaves.end())
            leaves.push_back(node.predicate);
        return;
    }
    for (const auto& c : node.children) collect_leaves(c, leaves);
}

}  // namespace

std::optional<ProofNode> explain(const HornTheory& theory, const std::string& goal, const Facts& facts) {
    return prove(theory, goal, facts);
}

void print_proof(std::ostream& out, const ProofNode& proof, const std::string& file) {
    print_node(out, proof, file, "", true, true);
}

Rule analyze(const ProofNode& proof) {
    Rule rule;
    rule.head = proof.predicate;
    collect_leaves(proof, rule.body);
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

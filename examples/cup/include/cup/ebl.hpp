#pragma once
// Symbolic explanation-based learning (paper §2.2) over a Horn theory:
//   explain: prove the goal for one example by chaining rules (a proof tree);
//   analyze: the weakest precondition of that proof, i.e. its leaf features;
//   refine:  add the generalized rule goal :- leaves to a rule memory.
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cup/horn.hpp"

namespace ebnn::cup {

using Facts = std::map<std::string, bool, std::less<>>;

struct ProofNode {
    std::string predicate;
    const Rule* rule = nullptr;  ///< the rule used; nullptr for a feature leaf
    std::vector<ProofNode> children;
};

/// A proof of `goal` from `facts` (rules tried in file order, first success
/// wins), or nothing when the theory cannot explain the example.
std::optional<ProofNode> explain(const HornTheory& theory, const std::string& goal, const Facts& facts);

/// The proof as an indented tree, naming the rule (file:line) of each step.
void print_proof(std::ostream& out, const ProofNode& proof, const std::string& file);

/// Weakest precondition: the proof's leaf features, in proof order, once each.
/// Every other feature of the example (color, is_expensive, ...) is dropped.
Rule analyze(const ProofNode& proof);

/// The learned rules, without duplicates (same head and same set of body
/// predicates). Learned rules are operational: their bodies are features.
class RuleMemory {
public:
    /// False if an equivalent rule is already stored.
    bool refine(Rule rule);
    const std::vector<Rule>& rules() const { return rules_; }
    /// Whether some stored rule for `goal` fires on `facts`.
    bool classify(const std::string& goal, const Facts& facts) const;

private:
    std::vector<Rule> rules_;
};

}  // namespace ebnn::cup

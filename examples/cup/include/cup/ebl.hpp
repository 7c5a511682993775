#pragma once
// Symbolic explanation-based learning (paper §2.2) over a Horn theory:
//   explain: prove the goal for one example by chaining rules (a proof tree);
//   analyze: the weakest precondition of that proof, i.e. its leaf features;
//   refine:  add the generalized rule goal :- leaves to a rule memory.
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cup/horn.hpp"

namespace ebnn::cup {

using Facts = std::map<std::string, bool, std::less<>>;

struct ProofNode;
/// Proofs share subproofs: a predicate used twice in one proof is proved once
/// (tabling), so a proof is a DAG whose size is polynomial in the theory even
/// where the tree it stands for is exponential (p :- q, q.  q :- r, r.  ...).
using ProofPtr = std::shared_ptr<const ProofNode>;

struct ProofNode {
    std::string predicate;
    const Rule* rule = nullptr;  ///< the rule used; nullptr for a feature leaf
    std::vector<ProofPtr> children;
};

/// Most lines a printed proof may have. With shared subproofs printed once, a
/// proof prints one line per body literal of the rules it uses, plus one.
inline constexpr std::size_t kMaxProofLines = 2000;

/// Backward chaining over a theory for one example's facts, rules tried in
/// file order, first success wins. Every predicate's outcome (its proof, or
/// that it has none) is remembered, so each rule is applied at most once per
/// Prover: time is linear in the size of the theory, where plain backward
/// chaining is exponential on shared or failing subgoals. The recursion is as
/// deep as the theory (at most RuleLimits::max_depth, checked when parsed).
class Prover {
public:
    /// Both are referenced, not copied: they must outlive the Prover.
    Prover(const HornTheory& theory, const Facts& facts) : theory_(theory), facts_(facts) {}
    /// A proof of `goal`, or nullptr when the theory cannot explain the example.
    ProofPtr prove(const std::string& goal);
    /// Rules tried so far (each one at most once), to show the bound in tests.
    std::size_t rule_applications() const { return rule_applications_; }

private:
    const HornTheory& theory_;
    const Facts& facts_;
    std::map<std::string, ProofPtr, std::less<>> table_;  // nullptr: proved not to hold
    std::size_t rule_applications_ = 0;
};

/// A proof of `goal` from `facts` (Prover), or nullptr when the theory cannot
/// explain the example.
ProofPtr explain(const HornTheory& theory, const std::string& goal, const Facts& facts);

/// The proof as an indented tree, naming the rule (file:line) of each step.
/// A subproof already printed is printed again as one line, "proved above".
void print_proof(std::ostream& out, const ProofNode& proof, const std::string& file);

/// How many lines print_proof writes for `proof`, computed without printing.
std::size_t proof_lines(const ProofNode& proof);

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

#pragma once
// The symbolic half of the tutorial: EBL on the Fig. 1(a) examples with a
// given rule file, printed step by step, and the learned rules checked
// against the true concept on generated objects.
#include <cstdint>
#include <optional>
#include <ostream>

#include "cup/ebl.hpp"
#include "cup/features.hpp"

namespace ebnn::cup {

struct EblOutcome {
    RuleMemory memory;
    int positives = 0;          ///< positive training examples seen
    int explained = 0;          ///< of which the theory could explain
    int negatives_proved = 0;   ///< negative examples the theory "proves" to be cups
};

/// explain / analyze / refine every positive example (goal "is_cup"),
/// printing each step to `out`. Negative examples are only checked: a theory
/// that proves one is contradicted by the data.
EblOutcome run_ebl(const HornTheory& theory, const std::vector<LabelledObject>& examples, std::ostream& out);

struct RuleCheck {
    int tested = 0;
    int false_positives = 0;  ///< learned rules say cup, the concept says not
    int false_negatives = 0;  ///< a cup no learned rule covers
    std::optional<LabelledObject> first_error;
};

/// The learned rules as a classifier, against Fig. 1(b) on `n` uniform objects.
RuleCheck check_rules(const RuleMemory& memory, std::uint64_t seed, std::size_t n);

void print_rule_check(std::ostream& out, const RuleCheck& check);

}  // namespace ebnn::cup

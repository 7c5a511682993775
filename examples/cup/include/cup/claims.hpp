#pragma once
// The cup example's claim for the paper's claims table: with a well-trained
// domain theory, EBNN (LOB*) is more accurate than induction (backprop on
// values alone) at small n (Mitchell & Thrun 1993; Mitchell, Machine
// Learning, ch. 12), one row per n with the protocol's verdict.
#include <string>
#include <vector>

#include "cup/config.hpp"
#include "cup/experiment.hpp"
#include "cup/paired.hpp"

namespace ebnn::cup {

/// The columns of the claims table, in order.
inline constexpr const char* kClaimsHeader =
    "id,figure,source,claim,variant,measure,baseline,value,value_lo,value_hi,baseline_value,difference,diff_lo,"
    "diff_hi,wilcoxon_p,pairs,verdict";

/// The scenarios the claim is about: strong theory, LOB* arbitration.
bool is_claim_scenario(const Scenario& scenario);

/// The claims rows (header first) for every claim scenario and n, from the
/// results and their pairs against backprop (paired_vs_backprop).
std::string claims_csv(const ExperimentResults& results, const std::vector<PairedRow>& paired,
                       const CupConfig& config);

}  // namespace ebnn::cup

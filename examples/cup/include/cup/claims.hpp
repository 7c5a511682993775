#pragma once
// The cup example's claim for the paper's claims table: with a well-trained
// domain theory, EBNN (LOB*) is more accurate than induction (backprop on
// values alone) at small n (Mitchell & Thrun 1993; Mitchell, Machine
// Learning, ch. 12), one row per claim scenario and n with the protocol's
// verdict, as rows of `ebnn claims` (claims.csv, docs/statistics.md), so
// that `ebnn claims ... --rows claims.csv` puts them in the same table.
#include <string>
#include <vector>

#include "cup/config.hpp"
#include "cup/experiment.hpp"
#include "cup/paired.hpp"
#include "ebnn/experiment/claims.hpp"

namespace ebnn::cup {

/// The scenarios the claim is about: strong theory, LOB* arbitration.
bool is_claim_scenario(const Scenario& scenario);

/// The claim's rows for every claim scenario and n, from the results and
/// their pairs against backprop (paired_vs_backprop): measure
/// "accuracy(n=N)", expect greater, margin 0.05, run the results folder's
/// name ("cup" when it has none).
std::vector<experiment::ClaimRow> claim_rows(const ExperimentResults& results, const std::vector<PairedRow>& paired,
                                             const CupConfig& config);

}  // namespace ebnn::cup

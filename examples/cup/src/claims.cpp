#include "cup/claims.hpp"

#include <fmt/format.h>

namespace ebnn::cup {

bool is_claim_scenario(const Scenario& scenario) {
    return scenario.theory == "strong" && scenario.arbitration.policy == ArbitrationSettings::Policy::lob_star;
}

namespace {
experiment::Estimate estimate_of(const Summary& s) { return {s.mean, s.ci95}; }
}  // namespace

std::vector<experiment::ClaimRow> claim_rows(const ExperimentResults& results, const std::vector<PairedRow>& paired,
                                             const CupConfig& config) {
    // The results folder's name, as `ebnn claims` names a run folder ("out/" too).
    auto dir = config.output_dir;
    if (dir.filename().empty()) dir = dir.parent_path();
    const std::string folder = dir.filename().string();
    std::vector<experiment::ClaimRow> rows;
    for (const auto& s : config.scenarios) {
        if (!is_claim_scenario(s)) continue;
        for (const auto& p : paired) {
            if (p.method != s.name) continue;
            const auto& v = results.at(p.method, p.n);
            const auto& b = results.at("backprop", p.n);
            experiment::ClaimRow r;
            r.claim = {"cup-small-n",
                       "cup (Mitchell & Thrun 1993)",
                       "Mitchell & Thrun 1993; Mitchell, Machine Learning, ch. 12",
                       "with a well-trained domain theory EBNN (LOB*) is more accurate than induction (backprop) "
                       "at small n",
                       folder.empty() || folder == "." ? "cup" : folder,
                       fmt::format("accuracy(n={})", p.n),
                       experiment::ClaimExpectation::greater,
                       0.05};
            r.variant = p.method;
            r.baseline = "backprop";
            r.variant_runs = static_cast<int>(v.repeats.size());
            r.variant_value = estimate_of(v.accuracy);
            r.baseline_runs = static_cast<int>(b.repeats.size());
            r.baseline_value = estimate_of(b.accuracy);
            r.pairs = p.accuracy.pairs;
            r.comparison = {p.accuracy.mean, p.accuracy.ci95};
            r.test = p.accuracy.wilcoxon;
            r.verdict = experiment::claim_verdict(r.claim.expect, r.comparison.ci, r.claim.margin, false, 0.0);
            rows.push_back(std::move(r));
        }
    }
    return rows;
}

}  // namespace ebnn::cup

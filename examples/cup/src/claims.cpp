#include "cup/claims.hpp"

#include <fmt/format.h>

namespace ebnn::cup {

bool is_claim_scenario(const Scenario& scenario) {
    return scenario.theory == "strong" && scenario.arbitration.policy == ArbitrationSettings::Policy::lob_star;
}

namespace {
// RFC 4180: a field with a comma, a quote or a line break is quoted, quotes doubled.
std::string field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}
}  // namespace

std::string claims_csv(const ExperimentResults& results, const std::vector<PairedRow>& paired,
                       const CupConfig& config) {
    std::string csv = std::string(kClaimsHeader) + "\n";
    for (const auto& s : config.scenarios) {
        if (!is_claim_scenario(s)) continue;
        for (const auto& p : paired) {
            if (p.method != s.name) continue;
            const auto& v = results.at(p.method, p.n).accuracy;
            const auto& b = results.at("backprop", p.n).accuracy;
            const auto& d = p.accuracy;
            csv += fmt::format("{},{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6g},{},{}\n",
                               field(fmt::format("cup-{}-n{}", p.method, p.n)), field("cup (Mitchell & Thrun 1993)"),
                               field("Mitchell & Thrun 1993; Mitchell, Machine Learning, ch. 12"),
                               field("EBNN is more accurate than induction at small n"), field("EBNN (LOB*)"),
                               field(fmt::format("accuracy n={}", p.n)), field("induction"), v.mean, v.ci95.lo,
                               v.ci95.hi, b.mean, d.mean, d.ci95.lo, d.ci95.hi, d.wilcoxon.p_value, d.pairs,
                               to_string(p.more_accurate));
        }
    }
    return csv;
}

}  // namespace ebnn::cup

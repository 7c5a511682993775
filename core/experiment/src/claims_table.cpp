#include "ebnn/experiment/claims_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ebnn/experiment/csv.hpp"

namespace ebnn::experiment {

namespace {

std::string number(double x) { return fmt::format("{}", x); }

const char* comparison_name(const ClaimRow& r) {
    return r.ratio ? "ratio" : r.against_reference ? "difference_from_reference" : "difference";
}

// Decimals for a number of this size: three for success rates and RMS,
// fewer for episode and example counts.
int decimals(double magnitude) { return magnitude >= 100 ? 0 : magnitude >= 10 ? 1 : 3; }

std::string shown(double x) { return fmt::format("{:.{}f}", x, decimals(std::abs(x))); }

// A value and its interval, all three with the same decimals.
std::string with_ci(const Estimate& e) {
    const int d = decimals(std::max({std::abs(e.value), std::abs(e.ci.lo), std::abs(e.ci.hi)}));
    return fmt::format("{:.{}f} [{:.{}f}, {:.{}f}]", e.value, d, e.ci.lo, d, e.ci.hi, d);
}

std::string reached(const std::optional<int>& n, int runs) {
    return n ? fmt::format(" ({}/{} reached)", *n, runs) : std::string();
}

std::string p_text(const ClaimRow& r) { return r.test ? fmt::format("{:.3g}", r.test->p_value) : "-"; }

std::string comparison_text(const ClaimRow& r) {
    if (r.ratio)
        return fmt::format("ratio {}{}", with_ci(r.comparison),
                           r.null_value != 1.0 ? fmt::format(" (vs {})", shown(r.null_value)) : std::string());
    return fmt::format("{}{}", r.comparison.value >= 0 ? "+" : "", with_ci(r.comparison));
}

std::string markdown_cell(std::string text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    return out;
}

}  // namespace

const std::vector<std::string>& claims_csv_columns() {
    static const std::vector<std::string> columns{
        "claim_id",        "figure",           "source",          "claim",           "run",
        "measure",         "expect",           "margin",          "variant",         "baseline",
        "variant_runs",    "variant_mean",     "variant_ci95_lo", "variant_ci95_hi", "variant_reached",
        "baseline_runs",   "baseline_mean",    "baseline_ci95_lo", "baseline_ci95_hi", "baseline_reached",
        "comparison",      "pairs",            "estimate",        "estimate_ci95_lo", "estimate_ci95_hi",
        "null_value",      "wilcoxon_p",       "wilcoxon_method", "verdict"};
    return columns;
}

std::string claims_csv(const std::vector<ClaimRow>& rows) {
    std::string out = fmt::format("{}\n", fmt::join(claims_csv_columns(), ","));
    for (const auto& r : rows) {
        const ClaimHeading& c = r.claim;
        const auto opt = [](const std::optional<int>& n) { return n ? std::to_string(*n) : std::string(); };
        std::vector<std::string> cells{
            csv_field(c.id), csv_field(c.figure), csv_field(c.source), csv_field(c.claim), csv_field(c.run),
            csv_field(c.measure), to_string(c.expect), number(c.margin), csv_field(r.variant),
            csv_field(r.baseline), std::to_string(r.variant_runs), number(r.variant_value.value),
            number(r.variant_value.ci.lo), number(r.variant_value.ci.hi), opt(r.variant_reached),
            r.against_reference ? std::string() : std::to_string(r.baseline_runs), number(r.baseline_value.value),
            number(r.baseline_value.ci.lo), number(r.baseline_value.ci.hi), opt(r.baseline_reached),
            comparison_name(r), std::to_string(r.pairs), number(r.comparison.value), number(r.comparison.ci.lo),
            number(r.comparison.ci.hi), number(r.null_value), r.test ? number(r.test->p_value) : std::string(),
            r.test ? to_string(r.test->method) : std::string(), to_string(r.verdict)};
        out += fmt::format("{}\n", fmt::join(cells, ","));
    }
    return out;
}

std::string claims_markdown(const std::vector<ClaimRow>& rows) {
    std::string out =
        "| figure | claim | variant | baseline | statistic [95 % CI] | paired difference [95 % CI] | p | verdict |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
        const ClaimHeading& c = r.claim;
        const std::string claim = fmt::format("{} ({}; {}, expect {}{})", c.claim, c.source, c.measure,
                                              to_string(c.expect), fmt::format(", margin {}", c.margin));
        const std::string statistic =
            with_ci(r.variant_value) + reached(r.variant_reached, r.variant_runs) + " vs " +
            (r.against_reference ? shown(r.baseline_value.value)
                                 : with_ci(r.baseline_value) + reached(r.baseline_reached, r.baseline_runs));
        out += fmt::format("| {} | {} | {} | {} | {} | {} ({} {}) | {} | {} |\n", markdown_cell(c.figure),
                           markdown_cell(claim), markdown_cell(r.variant), markdown_cell(r.baseline),
                           markdown_cell(statistic), comparison_text(r), r.pairs,
                           r.against_reference ? "runs" : "pairs", p_text(r), to_string(r.verdict));
    }
    return out;
}

std::string claims_verdicts_markdown(const std::vector<ClaimRow>& rows) {
    // Group the rows by (claim, baseline), keeping first-appearance order.
    std::vector<std::vector<const ClaimRow*>> groups;
    for (const auto& r : rows) {
        auto same = [&](const std::vector<const ClaimRow*>& g) {
            return g.front()->claim.id == r.claim.id && g.front()->baseline == r.baseline;
        };
        auto it = std::find_if(groups.begin(), groups.end(), same);
        if (it == groups.end())
            groups.push_back({&r});
        else
            it->push_back(&r);
    }
    std::string out = "| figure | claim | against | result [95 % CI] | verdict |\n|---|---|---|---|---|\n";
    for (const auto& g : groups) {
        const ClaimRow& first = *g.front();
        std::string result, verdict;
        if (g.size() == 1) {
            result = fmt::format("{}: {} vs {}; {} ({} {}{})", first.variant, with_ci(first.variant_value),
                                 first.against_reference ? shown(first.baseline_value.value)
                                                         : with_ci(first.baseline_value),
                                 comparison_text(first), first.pairs, first.against_reference ? "runs" : "pairs",
                                 first.test ? fmt::format(", p {}", p_text(first)) : std::string());
            verdict = fmt::format("**{}**", to_string(first.verdict));
        } else {
            const auto [lo, hi] = std::minmax_element(g.begin(), g.end(), [](const ClaimRow* a, const ClaimRow* b) {
                return a->comparison.value < b->comparison.value;
            });
            // Rows differ by variant, or (rows from elsewhere, e.g. the cup's) by measure.
            const bool same_variant =
                std::all_of(g.begin(), g.end(), [&](const ClaimRow* r) { return r->variant == first.variant; });
            auto label = [&](const ClaimRow* r) { return same_variant ? r->claim.measure : r->variant; };
            result = fmt::format("{} rows ({} … {}): {}{} to {}", g.size(), label(g.front()), label(g.back()),
                                 first.ratio ? "from " : "paired difference from ", comparison_text(**lo),
                                 comparison_text(**hi));
            constexpr std::pair<ClaimVerdict, const char*> plural[] = {
                {ClaimVerdict::holds, "hold"}, {ClaimVerdict::does_not_hold, "do not hold"},
                {ClaimVerdict::inconclusive, "inconclusive"}};
            for (const auto& [kind, name] : plural) {
                const ClaimVerdict v = kind;  // clang 14 cannot capture a structured binding (C++20 can)
                const auto n = std::count_if(g.begin(), g.end(), [v](const ClaimRow* r) { return r->verdict == v; });
                if (n) verdict += fmt::format("{}{} {}", verdict.empty() ? "" : ", ", n, name);
            }
        }
        out += fmt::format("| {} | {} | {} | {} | {} |\n", markdown_cell(first.claim.figure),
                           markdown_cell(first.claim.claim), markdown_cell(first.baseline), markdown_cell(result),
                           verdict);
    }
    return out;
}

std::string claims_text(const std::vector<ClaimRow>& rows) {
    std::size_t id_w = 8, v_w = 7, b_w = 8;
    for (const auto& r : rows) {
        id_w = std::max(id_w, r.claim.id.size());
        v_w = std::max(v_w, r.variant.size());
        b_w = std::max(b_w, r.baseline.size());
    }
    std::string out = fmt::format("  {:<{}} {:<{}} {:<{}} {:>5} {:>34} {:>8}  {}\n", "claim", id_w, "variant", v_w,
                                  "baseline", b_w, "pairs", "difference (ratio) [95% interval]", "p", "verdict");
    for (const auto& r : rows)
        out += fmt::format("  {:<{}} {:<{}} {:<{}} {:>5} {:>34} {:>8}  {}\n", r.claim.id, id_w, r.variant, v_w,
                           r.baseline, b_w, r.pairs, comparison_text(r), p_text(r), to_string(r.verdict));
    return out;
}

}  // namespace ebnn::experiment

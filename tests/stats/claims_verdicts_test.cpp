// The per-claim table of `ebnn claims --verdicts`: one line per claim and
// baseline, a single row shown whole, several rows as the range of their
// estimates and a count of verdicts.
#include <algorithm>

#include <catch2/catch.hpp>

#include "ebnn/experiment/claims_table.hpp"

using namespace ebnn::experiment;
using Catch::Matchers::Contains;

namespace {

ClaimRow row(const std::string& id, const std::string& variant, const std::string& baseline, double estimate,
             ClaimVerdict verdict) {
    ClaimRow r;
    r.claim.id = id;
    r.claim.figure = "Fig. " + id;
    r.claim.claim = "claim " + id;
    r.claim.measure = "mean_test_success";
    r.variant = variant;
    r.baseline = baseline;
    r.variant_runs = r.baseline_runs = r.pairs = 30;
    r.variant_value = {0.6, {0.5, 0.7}};
    r.baseline_value = {0.5, {0.4, 0.6}};
    r.comparison = {estimate, {estimate - 0.1, estimate + 0.1}};
    r.test = WilcoxonResult{WilcoxonResult::Method::exact, 30, 300, 0.01};
    r.verdict = verdict;
    return r;
}

}  // namespace

TEST_CASE("claims verdicts: one line per claim and baseline, several variants summed up") {
    const std::vector<ClaimRow> rows{row("13", "EBNN", "induction", 0.2, ClaimVerdict::holds),
                                     row("13", "EBNN", "tuned", -0.2, ClaimVerdict::does_not_hold),
                                     row("15", "n=5", "induction", -0.05, ClaimVerdict::inconclusive),
                                     row("15", "n=10", "induction", 0.3, ClaimVerdict::holds),
                                     row("15", "n=20", "induction", 0.1, ClaimVerdict::holds)};
    const std::string table = claims_verdicts_markdown(rows);
    CHECK(std::count(table.begin(), table.end(), '\n') == 2 + 3);  // header, rule, 3 groups
    CHECK_THAT(table, Contains("| Fig. 13 | claim 13 | induction | EBNN: 0.600 [0.500, 0.700] vs 0.500 [0.400, 0.600]; "
                               "+0.200 [0.100, 0.300] (30 pairs, p 0.01) | **holds** |"));
    CHECK_THAT(table, Contains("| tuned | EBNN: "));
    CHECK_THAT(table, Contains("**does not hold** |"));
    // The range runs from the smallest estimate to the largest, whatever the rows' order.
    CHECK_THAT(table, Contains("| Fig. 15 | claim 15 | induction | 3 rows (n=5 … n=20): paired difference from "
                               "-0.050 [-0.150, 0.050] to +0.300 [0.200, 0.400] | 2 hold, 1 inconclusive |"));
}

TEST_CASE("claims verdicts: rows of one variant (another program's) are told apart by their measure") {
    auto a = row("cup", "strong-lob", "backprop", 0.2, ClaimVerdict::holds);
    auto b = row("cup", "strong-lob", "backprop", 0.1, ClaimVerdict::holds);
    a.claim.measure = "accuracy(n=2)";
    b.claim.measure = "accuracy(n=32)";
    CHECK_THAT(claims_verdicts_markdown({a, b}), Contains("2 rows (accuracy(n=2) … accuracy(n=32)): paired difference "
                                                          "from +0.100 [0.000, 0.200] to +0.200 [0.100, 0.300] | 2 hold |"));
}

// Paired statistics of the cup experiment: EBNN and backprop compared repeat
// by repeat, only over pairs trained on the same objects from the same
// initial weights; the claims rows (the verdict's rule is
// experiment::claim_verdict, tested in tests/stats).
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "cup/claims.hpp"
#include "cup/paired.hpp"
#include "cup_test_support.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/claims_table.hpp"

using namespace ebnn;
using namespace ebnn::cup;
using Catch::Matchers::Contains;

namespace {

RepeatResult repeat(int k, double accuracy, double rms = 0.3) {
    // Same objects and weights for every method of repeat k, different across repeats.
    return {k, {accuracy, rms}, 0.0, 1000u + static_cast<std::uint64_t>(k), 2000u + static_cast<std::uint64_t>(k)};
}

ResultRow row(const std::string& method, std::vector<RepeatResult> repeats) {
    ResultRow r;
    r.method = method;
    r.n = 4;
    r.repeats = std::move(repeats);
    return r;
}

}  // namespace

TEST_CASE("paired differences match repeats by number, not by position") {
    const auto ebnn = row("strong-lob", {repeat(1, 0.90), repeat(2, 0.80), repeat(3, 0.70)});
    // Backprop's repeats in another order, and one EBNN lacks (left out).
    const auto backprop = row("backprop", {repeat(4, 0.10), repeat(3, 0.60), repeat(2, 0.75), repeat(1, 0.50)});
    const auto d = paired_difference(ebnn, backprop, Measure::accuracy);
    const std::vector<double> expected{0.40, 0.05, 0.10};  // repeats 1, 2, 3
    CHECK(d.pairs == 3);
    CHECK(d.mean == Approx((0.40 + 0.05 + 0.10) / 3));
    const auto ci = experiment::bootstrap_mean_interval(expected);
    CHECK(d.ci95.lo == Approx(ci.lo));
    CHECK(d.ci95.hi == Approx(ci.hi));
    CHECK(d.wilcoxon.p_value == Approx(experiment::wilcoxon_signed_rank(expected).p_value));
    CHECK(d.wilcoxon.w_plus == Approx(6.0));  // all three positive
    // Swapping the roles negates every difference.
    CHECK(paired_difference(backprop, ebnn, Measure::accuracy).mean == Approx(-d.mean));
    CHECK(paired_difference(ebnn, backprop, Measure::rms).mean == Approx(0.0).margin(1e-12));
}

TEST_CASE("a pair must share its training objects and initial weights") {
    const auto ebnn = row("strong-lob", {repeat(1, 0.9), repeat(2, 0.8)});
    auto other_data = row("backprop", {repeat(1, 0.5), repeat(2, 0.5)});
    other_data.repeats[1].training_data += 1;
    CHECK_THROWS_WITH(paired_difference(ebnn, other_data, Measure::accuracy),
                      Contains("repeat 2") && Contains("same objects"));
    auto other_init = row("backprop", {repeat(1, 0.5), repeat(2, 0.5)});
    other_init.repeats[0].init_seed += 1;
    CHECK_THROWS_WITH(paired_difference(ebnn, other_init, Measure::accuracy), Contains("repeat 1"));
    CHECK_THROWS_WITH(paired_difference(ebnn, row("backprop", {repeat(3, 0.5)}), Measure::accuracy),
                      Contains("no repeat in common"));
    CHECK_THROWS_WITH(paired_difference(row("x", {repeat(1, 0.5), repeat(1, 0.6)}), ebnn, Measure::accuracy),
                      Contains("repeat 1 appears twice"));
}

TEST_CASE("in the experiment every method of a repeat sees the same objects, and repeat k's seed is k's alone") {
    auto j = test::small_config();
    j["experiment"]["n_values"] = {3, 6};
    j["experiment"]["repeats"] = 3;
    PluginRegistry registry;
    const auto all = run_experiment(test::parse(j), registry, nullptr);
    j["experiment"]["first_repeat"] = 2;
    j["experiment"]["repeats"] = 2;
    const auto later = run_experiment(test::parse(j), registry, nullptr);

    for (std::size_t n : {3, 6}) {
        const auto& base = all.at("backprop", n);
        REQUIRE(base.repeats.size() == 3);
        std::set<std::uint64_t> data;
        for (std::size_t i = 0; i < 3; ++i) {
            CHECK(base.repeats[i].repeat == static_cast<int>(i) + 1);
            data.insert(base.repeats[i].training_data);
        }
        CHECK(data.size() == 3);  // each repeat draws its own objects
        for (const char* method : {"strong-lob", "weak-lob"}) {
            const auto& r = all.at(method, n);
            REQUIRE(r.repeats.size() == 3);
            for (std::size_t i = 0; i < 3; ++i) {
                INFO(method << " n = " << n << " repeat " << i + 1);
                CHECK(r.repeats[i].repeat == base.repeats[i].repeat);
                CHECK(r.repeats[i].training_data == base.repeats[i].training_data);  // slopes are not hashed
                CHECK(r.repeats[i].init_seed == base.repeats[i].init_seed);
            }
            CHECK(paired_difference(r, base, Measure::accuracy).pairs == 3);
        }
        // Repeats 2 and 3 run alone give what they gave as part of 1-3.
        for (const char* method : {"backprop", "strong-lob"}) {
            const auto& l = later.at(method, n).repeats;
            REQUIRE(l.size() == 2);
            for (std::size_t i = 0; i < 2; ++i) {
                const auto& a = all.at(method, n).repeats[i + 1];
                CHECK(l[i].repeat == a.repeat);
                CHECK(l[i].training_data == a.training_data);
                CHECK(l[i].metrics.accuracy == a.metrics.accuracy);
            }
        }
    }
    const auto paired = paired_vs_backprop(all);
    CHECK(paired.size() == 4);  // two scenarios x two n
    for (const auto& p : paired) CHECK(p.accuracy.pairs == 3);
}

TEST_CASE("the claims rows cover the strong-theory LOB* scenario at every n, with the claims table's columns") {
    auto j = test::small_config();
    const CupConfig config = test::parse(j);
    ExperimentResults results;
    for (const std::string method : {"backprop", "strong-lob", "weak-lob"})
        for (std::size_t n : {4, 8}) {
            const double acc = method == "backprop" ? 0.6 : method == "strong-lob" ? 0.8 : 0.62;
            auto r = row(method, {});
            r.n = n;
            for (int k = 1; k <= 10; ++k) r.repeats.push_back(repeat(k, acc + 0.01 * (k % 3)));
            r.accuracy.mean = acc + 0.01;
            r.accuracy.ci95 = {acc, acc + 0.02};
            results.rows.push_back(r);
        }
    const auto rows = claim_rows(results, paired_vs_backprop(results), config);
    REQUIRE(rows.size() == 2);  // strong-lob at n = 4 and 8; weak-lob is not the claim
    const auto& r = rows[0];
    CHECK(r.claim.id == "cup-small-n");
    CHECK(r.claim.run == config.output_dir.filename().string());
    CHECK(r.claim.measure == "accuracy(n=4)");
    CHECK(r.claim.expect == experiment::ClaimExpectation::greater);
    CHECK(r.claim.margin == 0.05);
    CHECK(r.variant == "strong-lob");
    CHECK(r.baseline == "backprop");
    CHECK(r.variant_runs == 10);
    CHECK(r.baseline_runs == 10);
    CHECK(r.variant_value.value == Approx(0.81));
    CHECK(r.baseline_value.ci.hi == Approx(0.62));
    CHECK(r.pairs == 10);
    CHECK(r.comparison.value == Approx(0.2));
    CHECK(r.verdict == experiment::ClaimVerdict::holds);
    CHECK(rows[1].claim.measure == "accuracy(n=8)");

    // Written in the claims table's columns and read back by `ebnn claims --rows` unchanged.
    const std::string csv = experiment::claims_csv(rows);
    CHECK(csv.rfind("claim_id,figure,source,claim,run,measure,expect,margin,variant,baseline,", 0) == 0);
    CHECK(csv.find("\ncup-small-n,cup (Mitchell & Thrun 1993),\"Mitchell & Thrun 1993; Mitchell, Machine Learning, "
                   "ch. 12\",") != std::string::npos);
    const auto back = experiment::parse_claims_csv(csv, "claims.csv");
    REQUIRE(back.size() == 2);
    CHECK(experiment::claims_csv(back) == csv);
}

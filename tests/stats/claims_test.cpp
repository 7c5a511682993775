// `ebnn claims` on hand-made run results: each measure with known answers
// (the trailing window, censoring, examples as a lower bound), the speed-up
// ratio and its paired bootstrap interval, every verdict rule at its
// boundaries, pairing by seed with a seed missing on one side, the
// reference rows, and the errors for what a run lacks.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/claims.hpp"
#include "ebnn/experiment/claims_table.hpp"
#include "claims_test_support.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
using Kind = ClaimMeasure::Kind;
using E = ClaimExpectation;
using V = ClaimVerdict;

namespace {

using test::run;

// A run that reaches success 1 at episode `at` (0 before), of `episodes`.
RunResult step_run(const std::string& variant, std::uint64_t seed, int at, int episodes = 10, int steps = 10) {
    std::vector<double> s(static_cast<std::size_t>(episodes), 0.0);
    for (int e = at; e <= episodes; ++e) s[static_cast<std::size_t>(e - 1)] = 1.0;
    return run(variant, seed, s, steps);
}

ClaimMeasure measure(Kind kind, double level = 0.8, int window = 3) {
    ClaimMeasure m;
    m.kind = kind;
    m.level = level;
    m.window = window;
    return m;
}

Claim claim(ClaimMeasure m, std::vector<std::string> variants, std::vector<std::string> baselines,
            E expect = E::greater) {
    Claim c;
    c.id = "c";
    c.figure = "Fig. 0";
    c.source = "test";
    c.claim = "a claim";
    c.run = "r";
    c.variants = std::move(variants);
    c.baselines = std::move(baselines);
    c.measure = std::move(m);
    c.expect = expect;
    c.at = "claims.json: /claims/0";
    return c;
}

BootstrapSettings fast() {
    BootstrapSettings s;
    s.resamples = 2000;
    return s;
}

}  // namespace

TEST_CASE("claims: the trailing window of a level, partial at the start") {
    const auto r = run("v", 1, {0.0, 0.5, 1.0, 1.0});
    // trailing 3-episode means: 0, 0.25, 0.5, 0.833
    CHECK(reach_level(r, 0.8, 3).episode == 4);
    CHECK(reach_level(r, 0.8, 3).examples == 40);
    CHECK(reach_level(r, 0.8, 1).episode == 3);
    CHECK(reach_level(r, 0.5, 3).episode == 3);
    CHECK(reach_level(r, 0.5, 2).episode == 3);  // 0.25 at 2, 0.75 at 3
    // At episode 1 the mean is over one episode (as examples/paper/summarize.sh).
    CHECK(reach_level(run("v", 1, {0.9, 0.0, 0.0}), 0.8, 3).episode == 1);
    // 0.7, 0.8, 0.9 average to 0.8 up to rounding: reached.
    CHECK(reach_level(run("v", 1, {0.7, 0.8, 0.9}), 0.8, 3).episode == 3);
}

TEST_CASE("claims: a run that never reaches the level is censored at episodes + 1 with all its steps") {
    const auto r = run("v", 1, {0.0, 0.5, 0.7, 0.6}, 25);
    const auto reach = reach_level(r, 0.8, 3);
    CHECK_FALSE(reach.reached);
    CHECK(reach.episode == 5);
    CHECK(reach.examples == 100);
    CHECK(run_measure(r, measure(Kind::episodes_to_level), "x") == 5);
    CHECK(run_measure(r, measure(Kind::examples_to_level), "x") == 100);

    // Reached counts per side, at the claim's level.
    const std::vector<RunResult> runs{step_run("v", 1, 3), step_run("v", 2, 20, 10), step_run("b", 1, 5),
                                      step_run("b", 2, 6)};
    const auto rows = evaluate_claim(claim(measure(Kind::episodes_to_level), {"v"}, {"b"}, E::less), runs, "runs/r",
                                     fast());
    REQUIRE(rows.size() == 1);
    CHECK(rows[0].variant_reached == 1);  // seed 2 never (success from episode 20 of 10)
    CHECK(rows[0].baseline_reached == 2);
    // step at 3 -> trailing means 0, 0, 1/3, 2/3, 1: episode 5; never -> 11; baseline 7 and 8.
    CHECK(rows[0].variant_value.value == Approx((5 + 11) / 2.0));
    CHECK(rows[0].baseline_value.value == Approx((7 + 8) / 2.0));
    CHECK(rows[0].comparison.value == Approx(((5 - 7) + (11 - 8)) / 2.0));
}

TEST_CASE("claims: mean, final (last 10 episodes), condition and domain-theory measures") {
    std::vector<double> s(12, 0.0);
    s[0] = s[1] = 1.0;  // the first two are outside the last 10
    s[11] = 0.5;
    const auto r = run("v", 1, s);
    CHECK(run_measure(r, measure(Kind::mean_test_success), "x") == Approx(2.5 / 12));
    CHECK(run_measure(r, measure(Kind::final_test_success), "x") == Approx(0.05));
    CHECK(run_measure(run("v", 1, {0.2, 0.4}), measure(Kind::final_test_success), "x") == Approx(0.3));

    RunResult c = run("v", 1, {0.1});
    c.conditions = {{"training", 0.1, 30}, {"moved marker", 0.95, 20}};
    auto m = measure(Kind::condition_success);
    m.condition = "moved marker";
    CHECK(run_measure(c, m, "x") == 0.95);
    m.condition = "obstacle";
    CHECK_THROWS_WITH(run_measure(c, m, "claims.json: /claims/1/measure"),
                      Catch::Contains("claims.json: /claims/1/measure") && Catch::Contains("'obstacle'") &&
                          Catch::Contains("'moved marker'"));
    CHECK_THROWS_WITH(run_measure(run("v", 1, {0.1}), m, "x"), Catch::Contains("no evaluation.conditions"));

    c.domain_theory_rms = 0.13;
    CHECK(run_measure(c, measure(Kind::domain_theory_rms), "x") == 0.13);
    CHECK_THROWS_WITH(run_measure(run("v", 1, {0.1}), measure(Kind::domain_theory_rms), "x"),
                      Catch::Contains("no domain theory"));
}

TEST_CASE("claims: the speed-up is the mean over levels of the ratio of mean examples") {
    auto m = measure(Kind::speedup);
    m.levels = {0.5};
    m.window = 1;
    // Variant reaches at episodes 1 and 3 (10, 30 examples), baseline at 4 and 8 (40, 80).
    const std::vector<RunResult> v{step_run("v", 1, 1), step_run("v", 2, 3)};
    const std::vector<RunResult> b{step_run("b", 1, 4), step_run("b", 2, 8)};
    const std::vector<const RunResult*> pv{&v[0], &v[1]}, pb{&b[0], &b[1]};
    CHECK(speedup(pv, pb, m) == Approx(60.0 / 20.0));  // the ratio of the means, not the pairs' mean ratio (3.33)
    // Two levels, window 3: a step at k > 1 reaches 0.5 at k + 1 (means 1/3, 2/3) and 1.0 at k + 2; a
    // step at 1 reaches both at 1 (the window is partial there).
    m.levels = {0.5, 1.0};
    m.window = 3;
    // variant 0.5: 10, 40 examples; 1.0: 10, 50; baseline 0.5: 50, 90; 1.0: 60, 100.
    CHECK(speedup(pv, pb, m) == Approx((70.0 / 25.0 + 80.0 / 30.0) / 2.0));
}

TEST_CASE("claims: the speed-up counts a run that never reaches a level with all its steps, or leaves its pair out") {
    auto m = measure(Kind::speedup);
    m.levels = {0.5};
    m.window = 1;
    // Pair 1: 10 vs 40 examples; pair 2: the baseline never gets there (step at 11 > 10 episodes: 100 steps).
    const std::vector<RunResult> v{step_run("v", 1, 1), step_run("v", 2, 2)};
    const std::vector<RunResult> b{step_run("b", 1, 4), step_run("b", 2, 11)};
    const std::vector<const RunResult*> pv{&v[0], &v[1]}, pb{&b[0], &b[1]};
    CHECK(speedup(pv, pb, m) == Approx(140.0 / 30.0));  // count: a lower bound for the baseline
    m.unreached = ClaimMeasure::Unreached::exclude;
    CHECK(speedup(pv, pb, m) == Approx(40.0 / 10.0));  // exclude: pair 1 only
    CHECK(describe(m) == "speedup(levels=0.5,window=1,unreached=exclude)");
    // A level no pair reaches is left out of the mean; none reached at all is an error.
    m.levels = {0.5, 0.99};
    const std::vector<RunResult> flat{step_run("b", 1, 11), step_run("b", 2, 11)};
    const std::vector<const RunResult*> pf{&flat[0], &flat[1]};
    CHECK_THROWS_WITH(speedup(pv, pf, m), Catch::Contains("no pair of runs reaches any of the levels"));
}

TEST_CASE("claims: the ratio's interval resamples seeds in pairs") {
    ClaimMeasure m = measure(Kind::speedup);
    m.levels = {1.0};
    m.window = 1;
    // Pair 1: 20 vs 10 examples (ratio 0.5); pair 2: 10 vs 40 (ratio 4); together 50 / 30.
    const std::vector<RunResult> runs{step_run("v", 1, 2), step_run("v", 2, 1), step_run("b", 1, 1),
                                      step_run("b", 2, 4)};
    const auto rows = evaluate_claim(claim(m, {"v"}, {"b"}), runs, "runs/r");
    REQUIRE(rows.size() == 1);
    const auto& row = rows[0];
    CHECK(row.ratio);
    CHECK_FALSE(row.test);  // no Wilcoxon test of a ratio
    CHECK(row.null_value == 1.0);
    CHECK(row.comparison.value == Approx(50.0 / 30.0));
    // A resample is one of {1,1}, {2,2} (each 1/4 of the draws, more than the
    // 2.5 % tails) or a mix: the interval is the single pairs' ratios.
    CHECK(row.comparison.ci.lo == Approx(0.5));
    CHECK(row.comparison.ci.hi == Approx(4.0));
    CHECK(row.verdict == V::inconclusive);
    CHECK(row.variant_reached == 2);
    // The variant's own statistic: mean examples over levels and runs.
    CHECK(row.variant_value.value == Approx(15.0));

    // Identical pairs: the interval is the ratio.
    const std::vector<RunResult> same{step_run("v", 1, 1), step_run("v", 2, 1), step_run("b", 1, 3),
                                      step_run("b", 2, 3)};
    const auto tight = evaluate_claim(claim(m, {"v"}, {"b"}), same, "runs/r").at(0);
    CHECK(tight.comparison.ci.lo == Approx(3.0));
    CHECK(tight.comparison.ci.hi == Approx(3.0));
    CHECK(tight.verdict == V::holds);

    // A reference replaces 1 as the null ratio.
    auto c = claim(m, {"v"}, {"b"}, E::equal);
    c.reference = 3.4;
    c.margin = 0.25;
    const auto vs = evaluate_claim(c, same, "runs/r");
    REQUIRE(vs.size() == 1);
    CHECK(vs[0].null_value == 3.4);
    CHECK(vs[0].verdict == V::holds);  // 3 within [3.4 / 1.25, 3.4 * 1.25]
}

TEST_CASE("claims: bootstrap_interval of the mean equals bootstrap_mean_interval") {
    const std::vector<double> x{0.1, 0.5, 0.2, 0.9, 0.4};
    const auto a = bootstrap_mean_interval(x);
    const auto b = bootstrap_interval(x.size(), [&](std::span<const std::size_t> picks) {
        double s = 0;
        for (auto i : picks) s += x[i];
        return s / static_cast<double>(picks.size());
    });
    CHECK(a.lo == b.lo);
    CHECK(a.hi == b.hi);
    CHECK_THROWS_AS(bootstrap_interval(0, [](std::span<const std::size_t>) { return 0.0; }), std::invalid_argument);
}

TEST_CASE("claims: verdict rules at their boundaries") {
    const double m = 0.05;
    const auto v = [&](E e, double lo, double hi) { return claim_verdict(e, {lo, hi}, m, false, 0.0); };
    // greater: lo > 0 holds; hi < 0 or within ±m does not; else inconclusive.
    CHECK(v(E::greater, 0.001, 0.3) == V::holds);
    CHECK(v(E::greater, 0.01, 0.02) == V::holds);  // holds is checked first
    CHECK(v(E::greater, 0.0, 0.3) == V::inconclusive);
    CHECK(v(E::greater, -0.3, -0.001) == V::does_not_hold);
    CHECK(v(E::greater, -0.3, 0.0) == V::inconclusive);
    CHECK(v(E::greater, -0.05, 0.05) == V::does_not_hold);  // within the band, ends included
    CHECK(v(E::greater, -0.0501, 0.05) == V::inconclusive);
    CHECK(v(E::greater, -0.05, 0.0501) == V::inconclusive);
    // less: mirrored.
    CHECK(v(E::less, -0.3, -0.001) == V::holds);
    CHECK(v(E::less, -0.3, 0.0) == V::inconclusive);
    CHECK(v(E::less, 0.001, 0.3) == V::does_not_hold);
    CHECK(v(E::less, -0.05, 0.05) == V::does_not_hold);
    CHECK(v(E::less, -0.06, 0.04) == V::inconclusive);
    // equal: within the band holds, wholly outside does not.
    CHECK(v(E::equal, -0.05, 0.05) == V::holds);
    CHECK(v(E::equal, -0.0501, 0.0) == V::inconclusive);
    CHECK(v(E::equal, 0.0501, 0.2) == V::does_not_hold);
    CHECK(v(E::equal, 0.05, 0.2) == V::inconclusive);  // touches the band
    CHECK(v(E::equal, -0.2, -0.0501) == V::does_not_hold);
    // not_less: lo > -m holds; hi < 0 does not.
    CHECK(v(E::not_less, -0.0499, 0.3) == V::holds);
    CHECK(v(E::not_less, -0.04, -0.01) == V::holds);  // a deficit within the margin
    CHECK(v(E::not_less, -0.05, 0.3) == V::inconclusive);
    CHECK(v(E::not_less, -0.3, -0.001) == V::does_not_hold);
    CHECK(v(E::not_less, -0.3, 0.0) == V::inconclusive);
    // not_greater: mirrored.
    CHECK(v(E::not_greater, -0.3, 0.0499) == V::holds);
    CHECK(v(E::not_greater, -0.3, 0.05) == V::inconclusive);
    CHECK(v(E::not_greater, 0.001, 0.3) == V::does_not_hold);
    CHECK(v(E::not_greater, 0.0, 0.3) == V::inconclusive);
}

TEST_CASE("claims: ratio verdicts compare with 1 (or the reference) and a relative margin") {
    const auto v = [](E e, double lo, double hi, double null = 1.0) {
        return claim_verdict(e, {lo, hi}, 0.25, true, null);
    };
    CHECK(v(E::greater, 1.001, 5) == V::holds);
    CHECK(v(E::greater, 1.0, 5) == V::inconclusive);
    CHECK(v(E::greater, 0.2, 0.999) == V::does_not_hold);
    CHECK(v(E::greater, 0.8, 1.25) == V::does_not_hold);  // within [1 / 1.25, 1.25]
    CHECK(v(E::greater, 0.79, 1.25) == V::inconclusive);
    CHECK(v(E::equal, 3.4 / 1.25, 3.4 * 1.25, 3.4) == V::holds);
    CHECK(v(E::equal, 4.3, 9, 3.4) == V::does_not_hold);
    CHECK(v(E::not_less, 0.81, 2) == V::holds);
    CHECK(v(E::not_less, 0.8, 2) == V::inconclusive);
}

TEST_CASE("claims: pairs by seed, leaving out a seed missing on one side") {
    // Variant seeds 1, 2, 3; baseline seeds 2, 3, 4.
    const std::vector<RunResult> runs{run("v", 1, {0.9}), run("v", 2, {0.6}), run("v", 3, {0.7}),
                                      run("b", 2, {0.5}), run("b", 3, {0.4}), run("b", 4, {0.0})};
    const auto rows = evaluate_claim(claim(measure(Kind::mean_test_success), {"v"}, {"b"}), runs, "runs/r", fast());
    REQUIRE(rows.size() == 1);
    const auto& r = rows[0];
    CHECK(r.pairs == 2);
    CHECK(r.variant_runs == 3);
    CHECK(r.baseline_runs == 3);
    CHECK(r.variant_value.value == Approx(2.2 / 3));  // each side over all its runs
    CHECK(r.baseline_value.value == Approx(0.3));
    CHECK(r.comparison.value == Approx(0.2));  // (0.1 + 0.3) / 2 over seeds 2 and 3
    CHECK(r.comparison.ci.lo == Approx(0.1));
    CHECK(r.comparison.ci.hi == Approx(0.3));
    REQUIRE(r.test);
    CHECK(r.test->n == 2);
    CHECK(r.test->p_value == Approx(0.5));  // exact, n = 2: 2 / 2^2
    CHECK(r.verdict == V::holds);

    // No shared seed: an error naming the claim's baseline and the folder.
    const std::vector<RunResult> apart{run("v", 1, {0.9}), run("b", 2, {0.5})};
    CHECK_THROWS_WITH(evaluate_claim(claim(measure(Kind::mean_test_success), {"v"}, {"b"}), apart, "runs/r"),
                      Catch::Contains("claims.json: /claims/0/baselines/0") && Catch::Contains("share no seed") &&
                          Catch::Contains("runs/r"));
}

TEST_CASE("claims: baselines from another run folder, paired by seed, named with the folder") {
    // Same variant name in both folders; fig15's runs are 0.1 better on seeds 1, 2, 3.
    const std::vector<RunResult> fig17{run("EBNN", 1, {0.5}), run("EBNN", 2, {0.6}), run("EBNN", 3, {0.7})};
    const std::vector<RunResult> fig15{run("EBNN", 3, {0.8}), run("EBNN", 2, {0.7}), run("EBNN", 1, {0.6}),
                                       run("induction", 1, {0.0})};
    auto c = claim(measure(Kind::mean_test_success), {"EBNN"}, {"EBNN"}, E::not_less);
    c.run = "fig17";
    c.baseline_run = "fig15";
    const auto rows = evaluate_claim(c, fig17, "runs/fig17", fig15, "runs/fig15", fast());
    REQUIRE(rows.size() == 1);
    const auto& r = rows[0];
    CHECK(r.variant == "EBNN");
    CHECK(r.baseline == "fig15/EBNN");
    CHECK(r.claim.run == "fig17");
    CHECK(r.pairs == 3);
    CHECK(r.baseline_runs == 3);
    CHECK(r.comparison.value == Approx(-0.1));  // by seed, not by position
    CHECK(r.comparison.ci.lo == Approx(-0.1));
    CHECK(r.verdict == V::does_not_hold);  // all below 0

    // Within one folder the variant's own runs would be its baseline: the
    // baselines really come from the other vector.
    CHECK_THROWS_WITH(evaluate_claim(c, fig17, "runs/fig17", {run("EBNN", 7, {0.1})}, "runs/fig15"),
                      Catch::Contains("share no seed") && Catch::Contains("runs/fig17") &&
                          Catch::Contains("runs/fig15"));
    CHECK_THROWS_WITH(evaluate_claim(c, fig17, "runs/fig17", {run("induction", 1, {0.1})}, "runs/fig15"),
                      Catch::Contains("/baselines/0") && Catch::Contains("run folder runs/fig15 has no variant 'EBNN'"));
}

TEST_CASE("claims: every variant against every baseline, then against the reference") {
    const std::vector<RunResult> runs{run("v1", 1, {0.95}), run("v1", 2, {0.97}), run("v2", 1, {0.5}),
                                      run("v2", 2, {0.6}),  run("b1", 1, {0.1}),  run("b1", 2, {0.2}),
                                      run("b2", 1, {0.3}),  run("b2", 2, {0.4})};
    auto c = claim(measure(Kind::mean_test_success), {"v1", "v2"}, {"b1", "b2"});
    c.reference = 0.9;
    const auto rows = evaluate_claim(c, runs, "runs/r", fast());
    REQUIRE(rows.size() == 6);
    CHECK(rows[0].variant == "v1");
    CHECK(rows[0].baseline == "b1");
    CHECK(rows[1].baseline == "b2");
    CHECK(rows[2].variant == "v2");
    CHECK(rows[4].against_reference);
    CHECK(rows[4].baseline == "= 0.9");
    CHECK(rows[4].comparison.value == Approx(0.06));
    CHECK(rows[4].verdict == V::holds);  // 0.95, 0.97 both above 0.9
    CHECK(rows[5].variant == "v2");
    CHECK(rows[5].verdict == V::does_not_hold);
    CHECK(rows[5].pairs == 2);

    // The CSV: a header and one line per row; the reference row names its value as the baseline.
    const std::string csv = claims_csv(rows);
    CHECK(csv.rfind("claim_id,figure,source,claim,run,measure,expect,margin,variant,baseline,", 0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 7);
    CHECK(csv.find(",= 0.9,") != std::string::npos);
    const std::string md = claims_markdown(rows);
    CHECK(md.find("| figure | claim | variant | baseline | statistic [95 % CI] | paired difference [95 % CI] | p | "
                  "verdict |") == 0);
    CHECK(md.find("does not hold") != std::string::npos);
}

TEST_CASE("claims: a variant the run does not have is named with the claim's path and the folder") {
    const std::vector<RunResult> runs{run("induction", 1, {0.5}), run("EBNN", 1, {0.6})};
    CHECK_THROWS_WITH(evaluate_claim(claim(measure(Kind::mean_test_success), {"EBNN"}, {"induction (tuned)"}), runs,
                                     "runs/fig13"),
                      Catch::Contains("claims.json: /claims/0/baselines/0") && Catch::Contains("runs/fig13") &&
                          Catch::Contains("'induction (tuned)'") && Catch::Contains("'induction', 'EBNN'"));
}

TEST_CASE("claims: describe names the measure and its settings") {
    CHECK(describe(measure(Kind::episodes_to_level, 0.9, 1)) == "episodes_to_level(level=0.9,window=1)");
    CHECK(describe(measure(Kind::mean_test_success)) == "mean_test_success");
    auto m = measure(Kind::speedup);
    m.levels = {0.2, 0.5};
    CHECK(describe(m) == "speedup(levels=0.2;0.5,window=3)");
}

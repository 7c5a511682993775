// The statistics of the summary (summary.json, the printed tables,
// summary.csv) from hand-made run results: intervals, take-off counts, the
// baseline (named or the induction variant), paired differences over the
// seeds both variants ran, and the warning for a mean alpha of 0.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/summary.hpp"
#include "summary_entry.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
using nlohmann::json;
using Policy = ArbitrationSettings::Policy;

namespace {

VariantPlan variant(const std::string& name, Policy policy) {
    VariantPlan v;
    v.name = name;
    v.file_stem = name;
    v.q_function.plugin = "toy";
    v.episodes = 3;
    v.arbitration.policy = policy;
    return v;
}

// A run whose every episode has test success `success` and mean alpha `alpha`.
RunResult summary_run(const std::string& variant, std::uint64_t seed, double success, double alpha = 0.5) {
    RunResult r;
    r.variant = variant;
    r.seed = seed;
    for (int e = 1; e <= 3; ++e) {
        EpisodeRecord rec;
        rec.episode = e;
        rec.test_success = success;
        rec.mean_alpha = alpha;
        r.episodes.push_back(rec);
    }
    return r;
}

ExperimentPlan plan_of(std::vector<VariantPlan> variants, json summary_block = json::object()) {
    ExperimentPlan plan;
    plan.name = "stats";
    plan.label = "exp.json";
    plan.variants = std::move(variants);
    plan.resolved = {{"summary", summary_block}};
    plan.summary = read_summary_settings(plan.resolved, {}, plan.label);  // as the config reader fills it in
    return plan;
}

const json& entry(const json& summary, const std::string& name) { return test::summary_entry(summary, name); }

}  // namespace

TEST_CASE("the summary has per-variant intervals, medians and take-off counts") {
    const auto plan = plan_of({variant("induction", Policy::induction), variant("ebnn", Policy::lob_star)});
    const std::vector<RunResult> runs{summary_run("induction", 1, 0.0),  summary_run("induction", 2, 0.05), summary_run("induction", 3, 0.6),
                                      summary_run("induction", 4, 0.7), summary_run("ebnn", 1, 0.8),       summary_run("ebnn", 2, 0.9),
                                      summary_run("ebnn", 3, 0.6),      summary_run("ebnn", 4, 0.0)};
    const json s = make_summary(plan, runs, 1.0, 1);
    CHECK(s["take_off_threshold"] == 0.1);
    CHECK(s["baseline"] == "induction");  // the default: the induction variant
    const json& ind = entry(s, "induction")["statistics"];
    CHECK(ind["never_take_off"] == 2);  // 0 and 0.05 stay below 0.1
    CHECK(ind["final_test_success"]["mean"].get<double>() == Approx(0.3375));
    CHECK(ind["final_test_success"]["median"].get<double>() == Approx(0.325));
    const auto ci = ind["final_test_success"]["ci95"];
    CHECK(ci[0].get<double>() <= 0.3375);
    CHECK(ci[1].get<double>() >= 0.3375);
    CHECK(entry(s, "ebnn")["statistics"]["never_take_off"] == 1);
    CHECK_FALSE(entry(s, "induction").contains("paired_vs_baseline"));

    const json& c = entry(s, "ebnn")["paired_vs_baseline"];
    CHECK(c["baseline"] == "induction");
    CHECK(c["pairs"] == 4);
    // differences 0.8, 0.85, 0, -0.7: mean 0.2375
    CHECK(c["final_test_success"]["difference"].get<double>() == Approx(0.2375));
    CHECK(c["final_test_success"]["wilcoxon_method"] == "normal");  // a zero difference
    // scipy.stats.wilcoxon([0.8, 0.85, 0, -0.7], method='approx').pvalue (SciPy 1.10)
    CHECK(c["final_test_success"]["wilcoxon_p"].get<double>() == Approx(0.28504940740261275).epsilon(1e-9));

    const std::string table = format_summary(s);
    CHECK_THAT(table, Catch::Contains("95% bootstrap interval"));
    CHECK_THAT(table, Catch::Contains("paired vs baseline 'induction'"));
    CHECK_THAT(table, Catch::Contains("2/4"));
    const std::string csv = summary_csv(s);
    CHECK_THAT(csv, Catch::StartsWith("variant,runs,measure,mean,ci95_lo,ci95_hi,median,never_take_off,baseline"));
    CHECK_THAT(csv, Catch::Contains("\"ebnn\",4,final_test_success,"));
    CHECK_THAT(csv, Catch::Contains(",\"induction\",4,0.2375"));
}

TEST_CASE("the paired comparison of identical variants is 0 with interval [0, 0] and p = 1") {
    const auto plan = plan_of({variant("a", Policy::induction), variant("b", Policy::lob_star)});
    std::vector<RunResult> runs;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) runs.push_back(summary_run("a", seed, 0.1 * static_cast<double>(seed)));
    for (std::uint64_t seed = 1; seed <= 6; ++seed) runs.push_back(summary_run("b", seed, 0.1 * static_cast<double>(seed)));
    const json c = entry(make_summary(plan, runs, 1.0, 1), "b")["paired_vs_baseline"]["final_test_success"];
    CHECK(c["difference"] == 0.0);
    CHECK(c["ci95"] == json::array({0.0, 0.0}));
    CHECK(c["wilcoxon_p"] == 1.0);
    CHECK(c["wilcoxon_method"] == "none");
}

TEST_CASE("pairs are the seeds both variants ran") {
    const auto plan = plan_of({variant("base", Policy::induction), variant("other", Policy::lob_star)});
    const std::vector<RunResult> runs{summary_run("base", 1, 0.2), summary_run("base", 2, 0.4), summary_run("base", 3, 0.6),
                                      summary_run("other", 3, 0.9), summary_run("other", 1, 0.5), summary_run("other", 7, 0.0)};
    const json c = entry(make_summary(plan, runs, 1.0, 1), "other")["paired_vs_baseline"];
    CHECK(c["pairs"] == 2);  // seeds 3 and 1; seed 7 has no partner
    CHECK(c["final_test_success"]["difference"].get<double>() == Approx((0.3 + 0.3) / 2));
}

TEST_CASE("the config names the baseline and the take-off threshold") {
    const auto plan = plan_of({variant("induction", Policy::induction), variant("lob", Policy::lob_star),
                               variant("static", Policy::static_alpha)},
                              {{"baseline", "lob"}, {"take_off_threshold", 0.5}});
    const std::vector<RunResult> runs{summary_run("induction", 1, 0.3), summary_run("lob", 1, 0.6), summary_run("static", 1, 0.7)};
    const json s = make_summary(plan, runs, 1.0, 1);
    CHECK(s["baseline"] == "lob");
    CHECK(entry(s, "induction")["statistics"]["never_take_off"] == 1);
    CHECK(entry(s, "static")["statistics"]["never_take_off"] == 0);
    CHECK(entry(s, "induction")["paired_vs_baseline"]["baseline"] == "lob");
    CHECK_FALSE(entry(s, "lob").contains("paired_vs_baseline"));
}

TEST_CASE("without an induction variant or a named baseline there is no comparison") {
    const auto plan = plan_of({variant("x", Policy::lob_star), variant("y", Policy::static_alpha)});
    const json s = make_summary(plan, {summary_run("x", 1, 0.3), summary_run("y", 1, 0.6)}, 1.0, 1);
    CHECK(s["baseline"].is_null());
    CHECK_FALSE(entry(s, "y").contains("paired_vs_baseline"));
    CHECK_THAT(format_summary(s), !Catch::Contains("paired vs baseline"));
}

TEST_CASE("a baseline that names no variant is refused by the config reader and warned about in the summary") {
    const auto plan = plan_of({variant("x", Policy::induction)}, {{"baseline", "nope"}});
    try {
        read_summary_settings(plan.resolved, plan.variants, "exp.json");
        FAIL("accepted");
    } catch (const ConfigError& e) {
        CHECK_THAT(e.what(), Catch::Contains("exp.json: /summary/baseline: no variant is named 'nope'"));
        CHECK_THAT(e.what(), Catch::Contains("'x'"));
    }
    const json s = make_summary(plan, {summary_run("x", 1, 0.3)}, 1.0, 1);
    CHECK(s["baseline"].is_null());
    CHECK_THAT(s["warnings"].dump(), Catch::Contains("'nope' names no variant"));
}

TEST_CASE("a variant with a domain theory whose mean alpha is 0 is warned about") {
    const auto plan = plan_of({variant("induction", Policy::induction), variant("zero", Policy::static_alpha),
                               variant("fine", Policy::lob_star)});
    const std::vector<RunResult> runs{summary_run("induction", 1, 0.3, 0.0), summary_run("zero", 1, 0.3, 0.0),
                                      summary_run("fine", 1, 0.3, 0.4)};
    const json s = make_summary(plan, runs, 1.0, 1);
    REQUIRE(s["warnings"].size() == 1);
    CHECK_THAT(s["warnings"][0].get<std::string>(), Catch::Contains("variant 'zero': mean alpha is 0"));
    CHECK_THAT(format_summary(s), Catch::Contains("warning: variant 'zero'"));
}

TEST_CASE("the summary counts the runs whose exploring episodes never reached the goal") {
    const auto plan = plan_of({variant("induction", Policy::induction)});
    std::vector<RunResult> runs{summary_run("induction", 1, 0.0), summary_run("induction", 2, 0.5), summary_run("induction", 3, 0.5)};
    runs[1].episodes[1].exploration.end = rl::EpisodeEnd::goal;
    runs[2].episodes[0].exploration.end = rl::EpisodeEnd::crash;
    const json s = make_summary(plan, runs, 1.0, 1);
    const json& v = entry(s, "induction");
    CHECK(v["statistics"]["never_reach_goal"] == 2);
    CHECK(v["per_run"][1]["first_goal_episode"] == 2);
    CHECK(v["per_run"][0]["first_goal_episode"].is_null());
    CHECK(v["per_run"][2]["crashes"] == 1);
    CHECK(v["per_run"][2]["timeouts"] == 2);
    CHECK_THAT(summary_csv(s), Catch::Contains(",wilcoxon_method,never_reach_goal\n"));
    CHECK_THAT(format_summary(s), Catch::Contains("no goal"));
}

TEST_CASE("the summary separates taking off from learning once off") {
    const auto plan = plan_of({variant("induction", Policy::induction), variant("ebnn", Policy::lob_star)});
    // Seed 1: induction never takes off; seeds 2-4: both do, ebnn 0.1 better.
    const std::vector<RunResult> runs{summary_run("induction", 1, 0.0), summary_run("induction", 2, 0.5), summary_run("induction", 3, 0.6),
                                      summary_run("induction", 4, 0.7), summary_run("ebnn", 1, 0.8),      summary_run("ebnn", 2, 0.6),
                                      summary_run("ebnn", 3, 0.7),      summary_run("ebnn", 4, 0.8)};
    const json s = make_summary(plan, runs, 1.0, 1);
    const json& off = entry(s, "induction")["statistics"]["runs_that_take_off"];
    CHECK(off["runs"] == 3);
    CHECK(off["mean_test_success"]["mean"].get<double>() == Approx(0.6));
    const json& both = entry(s, "ebnn")["paired_vs_baseline"]["both_take_off"];
    CHECK(both["pairs"] == 3);
    CHECK(both["mean_test_success"]["difference"].get<double>() == Approx(0.1));
    CHECK(entry(s, "ebnn")["paired_vs_baseline"]["mean_test_success"]["difference"].get<double>() == Approx(0.275));
    CHECK_THAT(format_summary(s), Catch::Contains("runs that take off only"));
}

#include "ebnn/experiment/summary.hpp"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "ebnn/arbitration.hpp"
#include "ebnn/experiment/diagnostics.hpp"
#include "ebnn/experiment/statistics.hpp"

namespace ebnn::experiment {

using nlohmann::json;

namespace {

double mean_of(const std::vector<EpisodeRecord>& e, std::size_t from, double EpisodeRecord::*field) {
    if (from >= e.size()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = from; i < e.size(); ++i) sum += e[i].*field;
    return sum / static_cast<double>(e.size() - from);
}

// Whether some episode's test success reaches `threshold`.
bool takes_off(const RunResult& r, double threshold) {
    return std::any_of(r.episodes.begin(), r.episodes.end(),
                       [&](const EpisodeRecord& e) { return e.test_success >= threshold; });
}

json run_summary(const RunResult& r, double take_off_threshold) {
    const std::size_t last = r.episodes.size() > 10 ? r.episodes.size() - 10 : 0;
    json out = {{"seed", r.seed},
            {"takes_off", takes_off(r, take_off_threshold)},
            {"mean_test_success", mean_of(r.episodes, 0, &EpisodeRecord::test_success)},
            {"final_test_success", mean_of(r.episodes, last, &EpisodeRecord::test_success)},
            {"final_test_mean_steps", mean_of(r.episodes, last, &EpisodeRecord::test_mean_steps)},
            {"mean_alpha", mean_of(r.episodes, 0, &EpisodeRecord::mean_alpha)},
            {"domain_theory_rms", r.domain_theory_rms >= 0 ? json(r.domain_theory_rms) : json()},
            {"domain_theory", r.domain_theory_dir},
            {"seconds", r.seconds}};
    out.update(run_diagnostics(r));
    if (!r.conditions.empty()) {
        json conditions = json::array();
        for (const auto& c : r.conditions)
            conditions.push_back(
                {{"name", c.name}, {"test_success", c.test_success}, {"test_mean_steps", c.test_mean_steps}});
        out["conditions"] = conditions;
    }
    return out;
}

// Per condition of one variant: the mean over its runs (config order).
json condition_means(const std::vector<const RunResult*>& runs) {
    json out = json::array();
    if (runs.empty() || runs.front()->conditions.empty()) return out;
    for (std::size_t k = 0; k < runs.front()->conditions.size(); ++k) {
        double success = 0, steps = 0;
        for (const auto* r : runs) success += r->conditions[k].test_success, steps += r->conditions[k].test_mean_steps;
        const double n = static_cast<double>(runs.size());
        out.push_back({{"name", runs.front()->conditions[k].name},
                       {"runs", runs.size()},
                       {"test_success", success / n},
                       {"test_mean_steps", steps / n}});
    }
    return out;
}

// The measures of run_summary that the summary averages over a variant's runs.
constexpr const char* kMeanMeasures[] = {"mean_test_success", "final_test_success", "final_test_mean_steps",
                                         "mean_alpha"};

// One variant's runs (in order), their summaries and the sums of their measures.
struct VariantRuns {
    std::vector<const RunResult*> runs;
    json per_run = json::array();
    double sums[std::size(kMeanMeasures)] = {};
    double rms = 0, seconds = 0;
    int rms_runs = 0;
};

VariantRuns runs_of(const VariantPlan& v, const std::vector<RunResult>& runs, double take_off_threshold) {
    VariantRuns out;
    for (const auto& r : runs) {
        if (r.variant != v.name) continue;
        out.runs.push_back(&r);
        const json s = run_summary(r, take_off_threshold);
        out.per_run.push_back(s);
        for (std::size_t k = 0; k < std::size(kMeanMeasures); ++k) out.sums[k] += s[kMeanMeasures[k]].get<double>();
        if (r.domain_theory_rms >= 0) out.rms += r.domain_theory_rms, ++out.rms_runs;
        out.seconds += r.seconds;
    }
    return out;
}

// The measures the summary gives intervals and paired comparisons for.
constexpr const char* kComparedMeasures[] = {"final_test_success", "mean_test_success"};

std::vector<double> measure_of(const json& per_run, const char* measure) {
    std::vector<double> values;
    for (const auto& r : per_run) values.push_back(r[measure].get<double>());
    return values;
}

json interval_json(const Interval& i) { return json::array({i.lo, i.hi}); }

// {"mean", "ci95"} of `values`, nulls when there are none.
json mean_and_interval(const std::vector<double>& values) {
    if (values.empty()) return {{"mean", nullptr}, {"ci95", nullptr}};
    return {{"mean", mean(values)}, {"ci95", interval_json(bootstrap_mean_interval(values))}};
}

// The compared measures over the runs that take off alone: how well a
// variant learns once off, apart from whether it takes off at all.
json taking_off_statistics(const json& per_run) {
    json off = json::array();
    for (const auto& r : per_run)
        if (r["takes_off"].get<bool>()) off.push_back(r);
    json out = {{"runs", off.size()}};
    for (const char* measure : kComparedMeasures) out[measure] = mean_and_interval(measure_of(off, measure));
    return out;
}

// Mean, bootstrap interval and median of each compared measure, and the
// runs that never take off.
json variant_statistics(const json& per_run) {
    int grounded = 0, no_goal = 0;
    for (const auto& r : per_run) grounded += r["takes_off"].get<bool>() ? 0 : 1;
    for (const auto& r : per_run) no_goal += r["first_goal_episode"].is_null() ? 1 : 0;
    json out = {{"never_take_off", grounded}, {"never_reach_goal", no_goal}};
    for (const char* measure : kComparedMeasures) {
        const auto values = measure_of(per_run, measure);
        if (values.empty()) {
            out[measure] = {{"mean", nullptr}, {"ci95", nullptr}, {"median", nullptr}};
            continue;
        }
        out[measure] = {{"mean", mean(values)},
                        {"ci95", interval_json(bootstrap_mean_interval(values))},
                        {"median", median(values)}};
    }
    out["runs_that_take_off"] = taking_off_statistics(per_run);
    return out;
}

// Per compared measure: the mean of variant - baseline over `pairs`, its
// bootstrap interval and the Wilcoxon signed-rank test.
json paired_differences(const std::vector<std::pair<const json*, const json*>>& pairs) {
    json out = json::object();
    for (const char* measure : kComparedMeasures) {
        std::vector<double> d;
        for (const auto& [r, b] : pairs) d.push_back((*r)[measure].get<double>() - (*b)[measure].get<double>());
        if (d.empty()) {
            out[measure] = {{"difference", nullptr}, {"ci95", nullptr}, {"wilcoxon_p", nullptr}};
            continue;
        }
        const WilcoxonResult w = wilcoxon_signed_rank(d);
        out[measure] = {{"difference", mean(d)},
                        {"ci95", interval_json(bootstrap_mean_interval(d))},
                        {"wilcoxon_p", w.p_value},
                        {"wilcoxon_method", to_string(w.method)},
                        {"wilcoxon_n", w.n}};
    }
    return out;
}

// `variant` - `baseline` over the seeds both have (paired by seed, in the
// variant's run order): per measure the mean difference, its bootstrap
// interval and the Wilcoxon signed-rank test.
json paired_comparison(const json& variant, const json& baseline) {
    std::vector<std::pair<const json*, const json*>> pairs;
    for (const auto& r : variant["per_run"])
        for (const auto& b : baseline["per_run"])
            if (b["seed"] == r["seed"]) {
                pairs.emplace_back(&r, &b);
                break;
            }
    json out = {{"baseline", baseline["name"]}, {"pairs", pairs.size()}};
    out.update(paired_differences(pairs));
    // The same over the seeds where both take off: learning faster once off.
    std::vector<std::pair<const json*, const json*>> both;
    for (const auto& [r, b] : pairs)
        if ((*r)["takes_off"].get<bool>() && (*b)["takes_off"].get<bool>()) both.emplace_back(r, b);
    out["both_take_off"] = paired_differences(both);
    out["both_take_off"]["pairs"] = both.size();
    return out;
}

// What a reader of the means should know: a variant that uses a domain
// theory but gives its slopes no weight (mean alpha 0) learns as induction does.
json summary_warnings(const ExperimentPlan& plan, const json& variants, const SummarySettings& settings) {
    json out = json::array();
    if (!settings.baseline.empty() && baseline_variant(settings, plan.variants).empty())
        out.push_back(fmt::format("summary.baseline '{}' names no variant: no paired comparison", settings.baseline));
    for (std::size_t i = 0; i < plan.variants.size(); ++i) {
        const json& v = variants[i];
        if (plan.variants[i].arbitration.policy == ArbitrationSettings::Policy::induction || v["runs"] == 0) continue;
        if (v["mean_alpha"].get<double>() == 0.0)
            out.push_back(fmt::format("variant '{}': mean alpha is 0 although its arbitration is '{}': the slopes "
                                      "get no weight, so it learns as induction does",
                                      v["name"].get<std::string>(), v["arbitration"].get<std::string>()));
    }
    return out;
}

// One variant's entry of the summary: its settings, the means over its runs, each run.
json variant_summary(const VariantPlan& v, const std::vector<RunResult>& runs, double take_off_threshold) {
    const VariantRuns own = runs_of(v, runs, take_off_threshold);
    const int n = static_cast<int>(own.runs.size());
    const double d = n > 0 ? n : 1;
    json entry = {{"name", v.name},
                  {"arbitration", make_arbitration(v.arbitration)->describe()},
                  {"q_function", v.q_function.plugin},
                  {"episodes", v.episodes},
                  {"runs", n}};
    for (std::size_t k = 0; k < std::size(kMeanMeasures); ++k) entry[kMeanMeasures[k]] = own.sums[k] / d;
    entry["domain_theory_rms"] = own.rms_runs > 0 ? json(own.rms / own.rms_runs) : json();
    entry["seconds"] = own.seconds;
    entry["statistics"] = variant_statistics(own.per_run);
    entry["per_run"] = own.per_run;
    if (const json means = condition_means(own.runs); !means.empty()) entry["conditions"] = means;
    return entry;
}

std::string variants_table(const json& summary) {
    std::string out = fmt::format("experiment {}: {:.1f} s\n", summary.value("experiment", std::string()),
                                  summary.value("seconds", 0.0));
    out += fmt::format("  {:<28} {:>4} {:>8} {:>13} {:>14} {:>11} {:>10} {:>8} {:>9}\n", "variant", "runs",
                       "episodes", "mean success", "final success", "final steps", "mean alpha", "DT rms", "time");
    for (const auto& v : summary["variants"]) {
        const std::string rms =
            v["domain_theory_rms"].is_null() ? "-" : fmt::format("{:.4f}", v["domain_theory_rms"].get<double>());
        out += fmt::format("  {:<28} {:>4} {:>8} {:>13.3f} {:>14.3f} {:>11.1f} {:>10.3f} {:>8} {:>8.1f}s\n",
                           v["name"].get<std::string>(), v["runs"].get<int>(), v["episodes"].get<int>(),
                           v["mean_test_success"].get<double>(), v["final_test_success"].get<double>(),
                           v["final_test_mean_steps"].get<double>(), v["mean_alpha"].get<double>(), rms,
                           v["seconds"].get<double>());
    }
    return out + "  mean success: test success (fixed test starts) averaged over all episodes; final: last 10 episodes\n";
}

// Every condition name of the summary, in order of first appearance.
std::vector<std::string> condition_names(const json& summary) {
    std::vector<std::string> names;
    for (const auto& v : summary["variants"])
        for (const auto& c : v.value("conditions", json::array()))
            if (std::find(names.begin(), names.end(), c["name"].get<std::string>()) == names.end())
                names.push_back(c["name"].get<std::string>());
    return names;
}

// One row of the conditions table: the variant's mean test success per condition.
std::string conditions_row(const json& variant, const std::vector<std::string>& names, std::size_t width) {
    std::string out = fmt::format("  {:<{}}", variant["name"].get<std::string>(), width);
    const json conditions = variant.value("conditions", json::array());
    for (const auto& name : names) {
        std::string cell = "-";
        for (const auto& c : conditions)
            if (c["name"] == name) cell = fmt::format("{:.3f}", c["test_success"].get<double>());
        out += fmt::format(" {:>6}", cell);
    }
    return out + "\n";
}

// Generalization tests: variant x condition, mean test success over the
// runs; conditions are numbered (names are long) with a legend.
std::string conditions_table(const json& summary) {
    const auto names = condition_names(summary);
    if (names.empty()) return "";
    std::string out = "test conditions: final greedy policy, test success (mean over runs)\n";
    for (std::size_t k = 0; k < names.size(); ++k) out += fmt::format("  c{:<3} {}\n", k, names[k]);
    std::size_t width = 28;
    for (const auto& v : summary["variants"]) width = std::max(width, v["name"].get<std::string>().size());
    out += fmt::format("  {:<{}}", "variant", width);
    for (std::size_t k = 0; k < names.size(); ++k) out += fmt::format(" {:>6}", fmt::format("c{}", k));
    out += "\n";
    for (const auto& v : summary["variants"]) out += conditions_row(v, names, width);
    return out;
}

// "0.263 [0.100, 0.400]", or "-" for a measure without runs.
std::string with_interval(const json& value, const json& interval) {
    if (value.is_null()) return "-";
    return fmt::format("{:.3f} [{:.3f}, {:.3f}]", value.get<double>(), interval[0].get<double>(),
                       interval[1].get<double>());
}

std::size_t name_width(const json& summary) {
    std::size_t width = 28;
    for (const auto& v : summary["variants"]) width = std::max(width, v["name"].get<std::string>().size());
    return width;
}

// Per variant: mean with its interval and median of each compared measure,
// and the runs that never take off.
std::string statistics_table(const json& summary) {
    if (!summary["variants"].is_array() || summary["variants"].empty() ||
        !summary["variants"][0].contains("statistics"))
        return "";
    const std::size_t width = name_width(summary);
    std::string out = fmt::format(
        "statistics over runs: mean [95% bootstrap interval], median; no take-off: runs with test success below "
        "{:.2f} in every episode; no goal: runs whose exploring episodes never reached the goal\n",
        summary.value("take_off_threshold", 0.1));
    out += fmt::format("  {:<{}} {:>22} {:>7} {:>22} {:>7} {:>11} {:>7}\n", "variant", width, "final success",
                       "median", "mean success", "median", "no take-off", "no goal");
    for (const auto& v : summary["variants"]) {
        const json& st = v["statistics"];
        std::string row = fmt::format("  {:<{}}", v["name"].get<std::string>(), width);
        for (const char* measure : kComparedMeasures) {
            const json& m = st[measure];
            row += fmt::format(" {:>22} {:>7}", with_interval(m["mean"], m["ci95"]),
                               m["median"].is_null() ? "-" : fmt::format("{:.3f}", m["median"].get<double>()));
        }
        const auto of_runs = [&](const char* key) { return fmt::format("{}/{}", st[key].get<int>(), v["runs"].get<int>()); };
        out += row + fmt::format(" {:>11} {:>7}\n", of_runs("never_take_off"), of_runs("never_reach_goal"));
    }
    return out;
}

std::string p_value_text(const json& m) {
    return m["wilcoxon_p"].is_null() ? "-" : fmt::format("{:.3g}", m["wilcoxon_p"].get<double>());
}

// Per variant other than the baseline: the paired differences.
std::string comparisons_table(const json& summary) {
    if (!summary.contains("baseline") || summary["baseline"].is_null()) return "";
    const std::size_t width = name_width(summary);
    std::string out = fmt::format(
        "paired vs baseline '{}' (variant - baseline over shared seeds): mean difference [95% bootstrap "
        "interval], Wilcoxon signed-rank p (two-sided)\n",
        summary["baseline"].get<std::string>());
    out += fmt::format("  {:<{}} {:>5} {:>24} {:>8} {:>24} {:>8}\n", "variant", width, "pairs", "final success diff",
                       "p", "mean success diff", "p");
    for (const auto& v : summary["variants"]) {
        if (!v.contains("paired_vs_baseline")) continue;
        const json& c = v["paired_vs_baseline"];
        std::string row = fmt::format("  {:<{}} {:>5}", v["name"].get<std::string>(), width, c["pairs"].get<int>());
        for (const char* measure : kComparedMeasures)
            row += fmt::format(" {:>24} {:>8}", with_interval(c[measure]["difference"], c[measure]["ci95"]),
                               p_value_text(c[measure]));
        out += row + "\n";
    }
    return out;
}

// The compared measures over the runs that take off, and the paired
// differences over the seeds where both variant and baseline take off.
std::string take_off_table(const json& summary) {
    if (!summary["variants"].is_array() || summary["variants"].empty() ||
        !summary["variants"][0].contains("statistics"))
        return "";
    const std::size_t width = name_width(summary);
    std::string out =
        "runs that take off only: mean [95% bootstrap interval]; diff: variant - baseline over the seeds where both "
        "take off, Wilcoxon p\n";
    out += fmt::format("  {:<{}} {:>4} {:>22} {:>22} {:>5} {:>24} {:>8}\n", "variant", width, "runs",
                       "final success", "mean success", "pairs", "mean success diff", "p");
    for (const auto& v : summary["variants"]) {
        const json& off = v["statistics"]["runs_that_take_off"];
        std::string row = fmt::format("  {:<{}} {:>4}", v["name"].get<std::string>(), width, off["runs"].get<int>());
        for (const char* measure : kComparedMeasures)
            row += fmt::format(" {:>22}", with_interval(off[measure]["mean"], off[measure]["ci95"]));
        if (v.contains("paired_vs_baseline")) {
            const json& both = v["paired_vs_baseline"]["both_take_off"];
            const json& m = both["mean_test_success"];
            row += fmt::format(" {:>5} {:>24} {:>8}", both["pairs"].get<int>(), with_interval(m["difference"], m["ci95"]),
                               p_value_text(m));
        }
        out += row + "\n";
    }
    return out;
}

std::string warnings_text(const json& summary) {
    std::string out;
    for (const auto& w : summary.value("warnings", json::array())) out += "warning: " + w.get<std::string>() + "\n";
    return out;
}

}  // namespace

json make_summary(const ExperimentPlan& plan, const std::vector<RunResult>& runs, double total_seconds,
                  int threads) {
    const SummarySettings& settings = plan.summary;
    json variants = json::array();
    for (const auto& v : plan.variants) variants.push_back(variant_summary(v, runs, settings.take_off_threshold));
    const std::string baseline = baseline_variant(settings, plan.variants);
    for (auto& v : variants) {
        if (baseline.empty() || v["name"] == baseline) continue;
        for (const auto& b : variants)
            if (b["name"] == baseline) v["paired_vs_baseline"] = paired_comparison(v, b);
    }
    const BootstrapSettings bootstrap;
    return {{"experiment", plan.name},
            {"config", plan.file.string()},
            {"measures",
             {{"mean_test_success", "test success probability (20 fixed starts) averaged over all episodes: "
                                    "the paper's cumulative success over the first episodes, divided by their number"},
              {"final_test_success", "test success averaged over the last 10 episodes"},
              {"conditions", "generalization tests: the final greedy policy from the same test starts in each "
                             "test world (evaluation.conditions; 'training': the training world), mean over runs"},
              {"statistics", fmt::format("per variant and measure: mean over runs, its {:g}% percentile-bootstrap "
                                         "interval ({} resamples, fixed seed), median; never_take_off: runs whose "
                                         "test success stays below take_off_threshold in every episode; "
                                         "never_reach_goal: runs whose exploring episodes never reached the goal",
                                         100 * bootstrap.confidence, bootstrap.resamples)},
              {"exploration", "per run (per_run): first_goal_episode (null: no exploring episode reached the "
                              "goal), goals, crashes and timeouts of the exploring episodes, and the means over "
                              "episodes of the Q spread (max - min over actions, mean over the visited states) and "
                              "of the fraction of visited states with a tied greedy action (diagnostics.csv: per "
                              "episode; docs/diagnostics.md)"},
              {"runs_that_take_off", "statistics.runs_that_take_off: the compared measures over the runs that "
                                     "take off alone (mean, bootstrap interval); paired_vs_baseline.both_take_off: "
                                     "the paired differences over the seeds where variant and baseline both take off"},
              {"paired_vs_baseline", "variant minus baseline over the seeds both ran: mean difference, its "
                                     "bootstrap interval, two-sided Wilcoxon signed-rank p-value (zero differences "
                                     "dropped; exact for up to 50 untied differences, else normal approximation "
                                     "with tie correction)"}}},
            {"threads", threads},
            {"seconds", total_seconds},
            {"take_off_threshold", settings.take_off_threshold},
            {"baseline", baseline.empty() ? json() : json(baseline)},
            {"warnings", summary_warnings(plan, variants, settings)},
            {"variants", variants}};
}

std::string format_summary(const json& summary) {
    return variants_table(summary) + statistics_table(summary) + comparisons_table(summary) +
           take_off_table(summary) + conditions_table(summary) + warnings_text(summary);
}

std::string summary_csv(const json& summary) {
    std::string out =
        "variant,runs,measure,mean,ci95_lo,ci95_hi,median,never_take_off,baseline,pairs,difference,"
        "difference_ci95_lo,difference_ci95_hi,wilcoxon_p,wilcoxon_method,never_reach_goal\n";
    const auto number = [](const json& x) { return x.is_null() ? std::string() : fmt::format("{}", x.get<double>()); };
    for (const auto& v : summary["variants"]) {
        const json& st = v["statistics"];
        for (const char* measure : kComparedMeasures) {
            const json& m = st[measure];
            const bool has = !m["mean"].is_null();
            out += fmt::format("\"{}\",{},{},{},{},{},{},{}", v["name"].get<std::string>(), v["runs"].get<int>(), measure,
                               number(m["mean"]), has ? number(m["ci95"][0]) : "", has ? number(m["ci95"][1]) : "",
                               number(m["median"]), st["never_take_off"].get<int>());
            if (v.contains("paired_vs_baseline")) {
                const json& c = v["paired_vs_baseline"];
                const json& d = c[measure];
                const bool paired = !d["difference"].is_null();
                out += fmt::format(",\"{}\",{},{},{},{},{},{}", c["baseline"].get<std::string>(), c["pairs"].get<int>(),
                                   number(d["difference"]), paired ? number(d["ci95"][0]) : "",
                                   paired ? number(d["ci95"][1]) : "", number(d["wilcoxon_p"]),
                                   d.value("wilcoxon_method", std::string()));
            } else {
                out += ",,,,,,,";
            }
            out += fmt::format(",{}\n", st["never_reach_goal"].get<int>());
        }
    }
    return out;
}

}  // namespace ebnn::experiment

#include "ebnn/experiment/summary.hpp"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "ebnn/arbitration.hpp"

namespace ebnn::experiment {

using nlohmann::json;

namespace {

double mean_of(const std::vector<EpisodeRecord>& e, std::size_t from, double EpisodeRecord::*field) {
    if (from >= e.size()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = from; i < e.size(); ++i) sum += e[i].*field;
    return sum / static_cast<double>(e.size() - from);
}

json run_summary(const RunResult& r) {
    const std::size_t last = r.episodes.size() > 10 ? r.episodes.size() - 10 : 0;
    json out = {{"seed", r.seed},
            {"mean_test_success", mean_of(r.episodes, 0, &EpisodeRecord::test_success)},
            {"final_test_success", mean_of(r.episodes, last, &EpisodeRecord::test_success)},
            {"final_test_mean_steps", mean_of(r.episodes, last, &EpisodeRecord::test_mean_steps)},
            {"mean_alpha", mean_of(r.episodes, 0, &EpisodeRecord::mean_alpha)},
            {"domain_theory_rms", r.domain_theory_rms >= 0 ? json(r.domain_theory_rms) : json()},
            {"domain_theory", r.domain_theory_dir},
            {"seconds", r.seconds}};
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

VariantRuns runs_of(const VariantPlan& v, const std::vector<RunResult>& runs) {
    VariantRuns out;
    for (const auto& r : runs) {
        if (r.variant != v.name) continue;
        out.runs.push_back(&r);
        const json s = run_summary(r);
        out.per_run.push_back(s);
        for (std::size_t k = 0; k < std::size(kMeanMeasures); ++k) out.sums[k] += s[kMeanMeasures[k]].get<double>();
        if (r.domain_theory_rms >= 0) out.rms += r.domain_theory_rms, ++out.rms_runs;
        out.seconds += r.seconds;
    }
    return out;
}

// One variant's entry of the summary: its settings, the means over its runs, each run.
json variant_summary(const VariantPlan& v, const std::vector<RunResult>& runs) {
    const VariantRuns own = runs_of(v, runs);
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

}  // namespace

json make_summary(const ExperimentPlan& plan, const std::vector<RunResult>& runs, double total_seconds,
                  int threads) {
    json variants = json::array();
    for (const auto& v : plan.variants) variants.push_back(variant_summary(v, runs));
    return {{"experiment", plan.name},
            {"config", plan.file.string()},
            {"measures",
             {{"mean_test_success", "test success probability (20 fixed starts) averaged over all episodes: "
                                    "the paper's cumulative success over the first episodes, divided by their number"},
              {"final_test_success", "test success averaged over the last 10 episodes"},
              {"conditions", "generalization tests: the final greedy policy from the same test starts in each "
                             "test world (evaluation.conditions; 'training': the training world), mean over runs"}}},
            {"threads", threads},
            {"seconds", total_seconds},
            {"variants", variants}};
}

std::string format_summary(const json& summary) {
    return variants_table(summary) + conditions_table(summary);
}

}  // namespace ebnn::experiment

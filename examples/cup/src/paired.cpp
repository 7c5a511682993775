#include "cup/paired.hpp"

#include <map>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::cup {

const char* to_string(Measure measure) { return measure == Measure::accuracy ? "accuracy" : "rms"; }

namespace {

double value(const RepeatResult& r, Measure measure) {
    return measure == Measure::accuracy ? r.metrics.accuracy : r.metrics.rms;
}

std::map<int, const RepeatResult*> by_repeat(const ResultRow& row) {
    std::map<int, const RepeatResult*> m;
    for (const auto& r : row.repeats)
        if (!m.emplace(r.repeat, &r).second)
            throw Error(fmt::format("{} at n = {}: repeat {} appears twice", row.method, row.n, r.repeat));
    return m;
}

}  // namespace

PairedDifference paired_difference(const ResultRow& variant, const ResultRow& baseline, Measure measure) {
    const auto base = by_repeat(baseline);
    std::vector<double> differences;
    for (const auto& [repeat, v] : by_repeat(variant)) {
        const auto b = base.find(repeat);
        if (b == base.end()) continue;
        if (v->training_data != b->second->training_data || v->init_seed != b->second->init_seed)
            throw Error(fmt::format("{} vs {} at n = {}, repeat {}: not trained on the same objects from the same "
                                    "initial weights, so not a pair",
                                    variant.method, baseline.method, variant.n, repeat));
        differences.push_back(value(*v, measure) - value(*b->second, measure));
    }
    if (differences.empty())
        throw Error(fmt::format("{} vs {} at n = {}: no repeat in common", variant.method, baseline.method, variant.n));
    PairedDifference d;
    d.pairs = static_cast<int>(differences.size());
    d.mean = experiment::mean(differences);
    d.ci95 = experiment::bootstrap_mean_interval(differences);
    d.wilcoxon = experiment::wilcoxon_signed_rank(differences);
    return d;
}

std::vector<PairedRow> paired_vs_backprop(const ExperimentResults& results) {
    std::vector<PairedRow> rows;
    for (const auto& r : results.rows) {
        if (r.method == "backprop") continue;
        const auto& base = results.at("backprop", r.n);
        PairedRow p{r.method, r.n, paired_difference(r, base, Measure::accuracy),
                    paired_difference(r, base, Measure::rms)};
        p.more_accurate = experiment::claim_verdict(experiment::ClaimExpectation::greater, p.accuracy.ci95, 0.05,
                                                    false, 0.0);
        rows.push_back(std::move(p));
    }
    return rows;
}

}  // namespace ebnn::cup

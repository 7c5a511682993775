#include "ebnn/experiment/claims.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::experiment {

namespace {

using Kind = ClaimMeasure::Kind;

const char* kind_name(Kind kind) {
    switch (kind) {
        case Kind::mean_test_success: return "mean_test_success";
        case Kind::final_test_success: return "final_test_success";
        case Kind::episodes_to_level: return "episodes_to_level";
        case Kind::examples_to_level: return "examples_to_level";
        case Kind::speedup: return "speedup";
        case Kind::condition_success: return "condition_success";
        case Kind::domain_theory_rms: break;
    }
    return "domain_theory_rms";
}

double mean_success(const std::vector<EpisodeRecord>& episodes, std::size_t from) {
    double sum = 0;
    for (std::size_t i = from; i < episodes.size(); ++i) sum += episodes[i].test_success;
    return sum / static_cast<double>(episodes.size() - from);
}

bool uses_levels(Kind kind) {
    return kind == Kind::episodes_to_level || kind == Kind::examples_to_level || kind == Kind::speedup;
}

// The highest level the measure asks for: reaching it means reaching every
// lower one (a trailing mean at or above it is at or above them).
double top_level(const ClaimMeasure& m) {
    return m.kind == Kind::speedup ? *std::max_element(m.levels.begin(), m.levels.end()) : m.level;
}

// Examples to each of the measure's levels, per run: [run][level].
using ExamplesTable = std::vector<std::vector<double>>;

ExamplesTable examples_table(const std::vector<const RunResult*>& runs, const ClaimMeasure& m) {
    ExamplesTable out;
    for (const auto* r : runs) {
        std::vector<double> row;
        for (double level : m.levels) {
            const LevelReach reach = reach_level(*r, level, m.window);
            const bool left_out = !reach.reached && m.unreached == ClaimMeasure::Unreached::exclude;
            row.push_back(left_out ? std::numeric_limits<double>::quiet_NaN() : reach.examples);
        }
        out.push_back(std::move(row));
    }
    return out;
}

// The speed-up over the picked pairs (indices into both tables): per level
// mean baseline examples / mean variant examples, then the mean over levels.
// A NaN entry (a run left out at that level: ClaimMeasure::unreached)
// leaves out its pair there; a level without pairs is left out of the mean.
double speedup_of(const ExamplesTable& variant, const ExamplesTable& baseline, std::span<const std::size_t> picks) {
    const std::size_t levels = variant.front().size();
    double sum = 0;
    int counted = 0;
    for (std::size_t l = 0; l < levels; ++l) {
        double v = 0, b = 0;
        int pairs = 0;
        for (std::size_t i : picks) {
            if (std::isnan(variant[i][l]) || std::isnan(baseline[i][l])) continue;
            v += variant[i][l];
            b += baseline[i][l];
            ++pairs;
        }
        if (pairs == 0) continue;
        if (!(v > 0)) throw Error("speedup: the variant's runs have no training steps up to a level");
        sum += b / v;
        ++counted;
    }
    if (counted == 0) throw Error("speedup: no pair of runs reaches any of the levels");
    return sum / counted;
}

std::vector<const RunResult*> runs_of(const std::vector<RunResult>& runs, const std::string& variant) {
    std::vector<const RunResult*> out;
    for (const auto& r : runs)
        if (r.variant == variant) out.push_back(&r);
    return out;
}

std::string variant_names(const std::vector<RunResult>& runs) {
    std::vector<std::string> names;
    for (const auto& r : runs)
        if (std::find(names.begin(), names.end(), r.variant) == names.end()) names.push_back(r.variant);
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
    return out;
}

struct Side {
    std::vector<const RunResult*> runs;
    std::vector<double> values;  ///< the measure per run
};

Side side_of(const Claim& c, const std::vector<RunResult>& runs, const std::string& folder, const std::string& name,
             const std::string& at) {
    Side s{runs_of(runs, name), {}};
    if (s.runs.empty())
        throw Error(fmt::format("{}: run folder {} has no variant '{}' (variants: {})", at, folder, name,
                                variant_names(runs)));
    for (const auto* r : s.runs)
        s.values.push_back(run_measure(*r, c.measure, fmt::format("{}/measure: variant '{}' seed {} in {}", c.at, name,
                                                                  r->seed, folder)));
    return s;
}

Estimate estimate_of(const std::vector<double>& values, const BootstrapSettings& settings) {
    return {mean(values), bootstrap_mean_interval(values, settings)};
}

std::optional<int> reached_of(const Claim& c, const Side& s) {
    if (!uses_levels(c.measure.kind)) return std::nullopt;
    int n = 0;
    for (const auto* r : s.runs) n += reach_level(*r, top_level(c.measure), c.measure.window).reached ? 1 : 0;
    return n;
}

ClaimRow row_base(const Claim& c, const std::string& variant, const Side& v, const BootstrapSettings& settings) {
    ClaimRow row;
    row.claim = heading_of(c);
    row.variant = variant;
    row.variant_runs = static_cast<int>(v.runs.size());
    row.variant_value = estimate_of(v.values, settings);
    row.variant_reached = reached_of(c, v);
    row.ratio = is_ratio(c.measure);
    return row;
}

ClaimRow paired_row(const Claim& c, const std::string& variant, const Side& v, const std::string& baseline,
                    const Side& b, std::size_t baseline_index, const std::string& folders,
                    const BootstrapSettings& settings) {
    ClaimRow row = row_base(c, variant, v, settings);
    row.baseline = c.baseline_run.empty() || c.baseline_run == c.run ? baseline : c.baseline_run + "/" + baseline;
    row.baseline_runs = static_cast<int>(b.runs.size());
    row.baseline_value = estimate_of(b.values, settings);
    row.baseline_reached = reached_of(c, b);
    // Pairs by seed, in the variant's run order (as the summary pairs them).
    std::vector<const RunResult*> pv, pb;
    std::vector<double> differences;
    for (std::size_t i = 0; i < v.runs.size(); ++i)
        for (std::size_t j = 0; j < b.runs.size(); ++j)
            if (b.runs[j]->seed == v.runs[i]->seed) {
                pv.push_back(v.runs[i]);
                pb.push_back(b.runs[j]);
                differences.push_back(v.values[i] - b.values[j]);
                break;
            }
    if (pv.empty())
        throw Error(fmt::format("{}/baselines/{}: variant '{}' and baseline '{}' share no seed in {}", c.at,
                                baseline_index, variant, baseline, folders));
    row.pairs = static_cast<int>(pv.size());
    if (row.ratio) {
        row.null_value = c.reference.value_or(1.0);
        // Examples per run and level once: a resample only sums them.
        const ExamplesTable tv = examples_table(pv, c.measure), tb = examples_table(pb, c.measure);
        std::vector<std::size_t> all(pv.size());
        for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
        const auto statistic = [&](std::span<const std::size_t> picks) { return speedup_of(tv, tb, picks); };
        row.comparison = {statistic(all), bootstrap_interval(pv.size(), statistic, settings)};
    } else {
        row.comparison = estimate_of(differences, settings);
        row.test = wilcoxon_signed_rank(differences);
    }
    row.verdict = claim_verdict(c.expect, row.comparison.ci, c.margin, row.ratio, row.null_value);
    return row;
}

// The variant's runs against the claim's reference value (one-sample).
ClaimRow reference_row(const Claim& c, const std::string& variant, const Side& v, const BootstrapSettings& settings) {
    ClaimRow row = row_base(c, variant, v, settings);
    const double ref = *c.reference;
    row.baseline = fmt::format("= {}", ref);
    row.against_reference = true;
    row.baseline_value = {ref, {ref, ref}};
    row.pairs = row.variant_runs;
    std::vector<double> differences;
    for (double x : v.values) differences.push_back(x - ref);
    row.comparison = estimate_of(differences, settings);
    row.test = wilcoxon_signed_rank(differences);
    row.verdict = claim_verdict(c.expect, row.comparison.ci, c.margin, false, 0.0);
    return row;
}

}  // namespace

std::string describe(const ClaimMeasure& m) {
    std::string out = kind_name(m.kind);
    switch (m.kind) {
        case Kind::episodes_to_level:
        case Kind::examples_to_level: return out + fmt::format("(level={},window={})", m.level, m.window);
        case Kind::speedup:
            return out + fmt::format("(levels={},window={}{})", fmt::join(m.levels, ";"), m.window,
                                     m.unreached == ClaimMeasure::Unreached::exclude ? ",unreached=exclude" : "");
        case Kind::condition_success: return out + "(" + m.condition + ")";
        default: return out;
    }
}

bool is_ratio(const ClaimMeasure& m) { return m.kind == Kind::speedup; }

const char* to_string(ClaimExpectation e) {
    switch (e) {
        case ClaimExpectation::greater: return "greater";
        case ClaimExpectation::less: return "less";
        case ClaimExpectation::equal: return "equal";
        case ClaimExpectation::not_less: return "not_less";
        case ClaimExpectation::not_greater: break;
    }
    return "not_greater";
}

const char* to_string(ClaimVerdict v) {
    switch (v) {
        case ClaimVerdict::holds: return "holds";
        case ClaimVerdict::does_not_hold: return "does not hold";
        case ClaimVerdict::inconclusive: break;
    }
    return "inconclusive";
}

ClaimVerdict claim_verdict(ClaimExpectation expect, Interval ci, double margin, bool ratio, double null) {
    // The band of "no effect worth the name": null ± margin, or for a
    // ratio [null / (1 + margin), null * (1 + margin)] (symmetric in log).
    const double band_lo = ratio ? null / (1.0 + margin) : null - margin;
    const double band_hi = ratio ? null * (1.0 + margin) : null + margin;
    const bool within = ci.lo >= band_lo && ci.hi <= band_hi;
    using E = ClaimExpectation;
    using V = ClaimVerdict;
    switch (expect) {
        case E::greater:
            if (ci.lo > null) return V::holds;
            return ci.hi < null || within ? V::does_not_hold : V::inconclusive;
        case E::less:
            if (ci.hi < null) return V::holds;
            return ci.lo > null || within ? V::does_not_hold : V::inconclusive;
        case E::equal:
            if (within) return V::holds;
            return ci.hi < band_lo || ci.lo > band_hi ? V::does_not_hold : V::inconclusive;
        case E::not_less:
            if (ci.lo > band_lo) return V::holds;
            return ci.hi < null ? V::does_not_hold : V::inconclusive;
        case E::not_greater:
            if (ci.hi < band_hi) return V::holds;
            return ci.lo > null ? V::does_not_hold : V::inconclusive;
    }
    return V::inconclusive;
}

LevelReach reach_level(const RunResult& run, double level, int window) {
    LevelReach out;
    const auto& e = run.episodes;
    const std::size_t w = static_cast<std::size_t>(std::max(window, 1));
    for (std::size_t i = 0; i < e.size(); ++i) {
        out.examples += e[i].steps;
        const std::size_t from = i + 1 >= w ? i + 1 - w : 0;
        double sum = 0;
        for (std::size_t k = from; k <= i; ++k) sum += e[k].test_success;
        if (sum / static_cast<double>(i + 1 - from) >= level - 1e-9) {
            out.reached = true;
            out.episode = static_cast<int>(i + 1);
            return out;
        }
    }
    out.episode = static_cast<int>(e.size()) + 1;
    return out;
}

double run_measure(const RunResult& run, const ClaimMeasure& m, const std::string& at) {
    if (m.kind != Kind::condition_success && m.kind != Kind::domain_theory_rms && run.episodes.empty())
        throw Error(at + ": the run has no episodes");
    switch (m.kind) {
        case Kind::mean_test_success: return mean_success(run.episodes, 0);
        case Kind::final_test_success:
            return mean_success(run.episodes, run.episodes.size() > 10 ? run.episodes.size() - 10 : 0);
        case Kind::episodes_to_level: return reach_level(run, m.level, m.window).episode;
        case Kind::examples_to_level: return reach_level(run, m.level, m.window).examples;
        case Kind::speedup: {
            double sum = 0;
            for (double level : m.levels) sum += reach_level(run, level, m.window).examples;
            return sum / static_cast<double>(m.levels.size());
        }
        case Kind::condition_success: {
            std::string names;
            for (const auto& c : run.conditions) {
                if (c.name == m.condition) return c.test_success;
                names += (names.empty() ? "'" : ", '") + c.name + "'";
            }
            throw Error(fmt::format("{}: no test condition '{}' (the run has: {})", at, m.condition,
                                    names.empty() ? "none; the config sets no evaluation.conditions" : names));
        }
        case Kind::domain_theory_rms:
            if (run.domain_theory_rms < 0) throw Error(at + ": the run used no domain theory (no domain_theory_rms)");
            return run.domain_theory_rms;
    }
    return 0;
}

double speedup(const std::vector<const RunResult*>& variant, const std::vector<const RunResult*>& baseline,
               const ClaimMeasure& measure) {
    if (variant.empty() || variant.size() != baseline.size())
        throw std::invalid_argument("speedup: needs paired runs, as many of the variant as of the baseline");
    std::vector<std::size_t> all(variant.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return speedup_of(examples_table(variant, measure), examples_table(baseline, measure), all);
}

ClaimHeading heading_of(const Claim& c) {
    return {c.id, c.figure, c.source, c.claim, c.run, describe(c.measure), c.expect, c.margin};
}

std::vector<ClaimRow> evaluate_claim(const Claim& c, const std::vector<RunResult>& runs, const std::string& folder,
                                     const BootstrapSettings& settings) {
    return evaluate_claim(c, runs, folder, runs, folder, settings);
}

std::vector<ClaimRow> evaluate_claim(const Claim& c, const std::vector<RunResult>& runs, const std::string& folder,
                                     const std::vector<RunResult>& baseline_runs, const std::string& baseline_folder,
                                     const BootstrapSettings& settings) {
    std::vector<Side> variants, baselines;
    for (std::size_t i = 0; i < c.variants.size(); ++i)
        variants.push_back(side_of(c, runs, folder, c.variants[i], fmt::format("{}/variants/{}", c.at, i)));
    for (std::size_t j = 0; j < c.baselines.size(); ++j)
        baselines.push_back(side_of(c, baseline_runs, baseline_folder, c.baselines[j],
                                    fmt::format("{}/baselines/{}", c.at, j)));
    const std::string folders = baseline_folder == folder
                                    ? "run folder " + folder
                                    : fmt::format("run folders {} (variant) and {} (baseline)", folder, baseline_folder);
    std::vector<ClaimRow> rows;
    for (std::size_t i = 0; i < c.variants.size(); ++i)
        for (std::size_t j = 0; j < c.baselines.size(); ++j)
            rows.push_back(
                paired_row(c, c.variants[i], variants[i], c.baselines[j], baselines[j], j, folders, settings));
    if (c.reference && !is_ratio(c.measure))
        for (std::size_t i = 0; i < c.variants.size(); ++i)
            rows.push_back(reference_row(c, c.variants[i], variants[i], settings));
    return rows;
}

}  // namespace ebnn::experiment

#include "cup/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "cup/experiment.hpp"
#include "ebnn/files.hpp"
#include "ebnn/finite_difference.hpp"

namespace ebnn::cup {

namespace fs = std::filesystem;

void print_chain_explanation(std::ostream& out, const NeuralDomainTheory& theory, const LabelledObject& example,
                             int index) {
    const Vector x = encode(example.object);
    Vector v1(1), v2(1), z(2), y(1);
    theory.f1->predict_one(x, v1);
    theory.f2->predict_one(x, v2);
    z << v1[0], v2[0];
    theory.f3->predict_one(z, y);
    const ModelDomainTheory chain = theory.domain_theory();
    const Explanation e = chain.explain(x, Vector::Constant(1, encode(example.is_cup)));  // explain
    const Matrix slope = chain.slope(x);                                                   // analyze
    const Matrix numeric = numerical_jacobian(*theory.chain, x);

    out << fmt::format("explanation of Fig. 1(a) example {}: {}  (is_cup? {}, code {:.1f})\n", index,
                       describe(example.object), example.is_cup ? "yes" : "no", encode(example.is_cup));
    out << fmt::format("  f1 is_liftable(x)          = {:.3f}   (true concept: {})\n", v1[0],
                       is_liftable(example.object) ? "yes" : "no");
    out << fmt::format("  f2 holds_liquid(x)         = {:.3f}   (true concept: {})\n", v2[0],
                       holds_liquid(example.object) ? "yes" : "no");
    out << fmt::format("  f3 is_cup(f1(x), f2(x))    = {:.3f}   (the chain gives {:.3f}; delta = {:.3f})\n", y[0],
                       e.value[0], e.delta);
    Matrix j1(1, kInputCount), j2(1, kInputCount), j3(1, 2);
    theory.f1->jacobian(x, j1);
    theory.f2->jacobian(x, j2);
    theory.f3->jacobian(z, j3);
    out << fmt::format("  slopes by the chain rule: d is_cup/dx = df3/df1 * df1/dx + df3/df2 * df2/dx,"
                       " with df3/df1 = {:+.3f}, df3/df2 = {:+.3f}\n",
                       j3(0, 0), j3(0, 1));
    out << fmt::format("    {:<18} {:>8} {:>8} {:>12}\n", "feature", "df1/dx", "df2/dx", "d is_cup/dx");
    for (Index j = 0; j < kInputCount; ++j)
        out << fmt::format("    {:<18} {:+8.4f} {:+8.4f} {:+12.4f}\n", input_names()[static_cast<std::size_t>(j)],
                           j1(0, j), j2(0, j), slope(0, j));
    out << fmt::format("  largest |slope - central finite difference of the chain| = {:.1e}\n",
                       (slope - numeric).cwiseAbs().maxCoeff());
}

namespace {

// The methods of each table and plot row: backprop, then up to four
// scenarios in config order, a new group where the scenarios switch between
// the built-in theories and those from rule files.
std::vector<std::vector<std::string>> method_groups(const CupConfig& config) {
    std::vector<std::vector<std::string>> groups;
    bool last_rules = false;
    for (const auto& s : config.scenarios) {
        const bool rules = s.theory == "rules";
        if (groups.empty() || rules != last_rules || groups.back().size() == 5) groups.push_back({"backprop"});
        groups.back().push_back(s.name);
        last_rules = rules;
    }
    if (groups.empty()) groups.push_back({"backprop"});
    return groups;
}

std::string theory_text(const std::string& label) {
    return label == "strong" || label == "weak" ? label + " domain theory" : "domain theory from " + label;
}

}  // namespace

namespace {

// One table: a column pair (or triple) per method, a row per n.
void method_table(std::ostringstream& t, const ExperimentResults& results, const CupConfig& config,
                  const std::vector<std::string>& methods) {
    t << fmt::format("{:>4} ", "n");
    for (const auto& m : methods) t << fmt::format("| {:<21}", m);
    t << "\n" << fmt::format("{:>4} ", "");
    for (const auto& m : methods) t << (m == "backprop" ? fmt::format("| {:>6} {:>6} {:>7}", "acc", "rms", "")
                                                        : fmt::format("| {:>6} {:>6} {:>7}", "acc", "rms", "alpha"));
    t << "\n";
    for (std::size_t n : config.n_values) {
        t << fmt::format("{:>4} ", n);
        for (const auto& m : methods) {
            const auto& r = results.at(m, n);
            t << (m == "backprop" ? fmt::format("| {:6.3f} {:6.3f} {:>7}", r.accuracy.mean, r.rms.mean, "")
                                  : fmt::format("| {:6.3f} {:6.3f} {:7.2f}", r.accuracy.mean, r.rms.mean, r.alpha.mean));
        }
        t << "\n";
    }
}

}  // namespace

std::string repeat_range(const CupConfig& config) {
    return config.repeats == 1 ? fmt::format("repeat {}", config.first_repeat)
                               : fmt::format("repeats {}-{}", config.first_repeat,
                                             config.first_repeat + config.repeats - 1);
}

namespace {

std::string with_ci(const Summary& s) { return fmt::format("{:.3f} [{:.3f}, {:.3f}]", s.mean, s.ci95.lo, s.ci95.hi); }

std::string difference_text(const PairedDifference& d) {
    return fmt::format("{:+.3f} [{:+.3f}, {:+.3f}] {:7.1e}", d.mean, d.ci95.lo, d.ci95.hi, d.wilcoxon.p_value);
}

// Per method and n the 95 % intervals; per scenario the paired difference from backprop.
void interval_tables(std::ostringstream& t, const ExperimentResults& results, const CupConfig& config) {
    const auto paired = paired_vs_backprop(results);
    t << "\n95% intervals: percentile bootstrap of the mean over repeats; a - b: paired difference over the same "
         "repeats\n(same training objects, same initial weights), its 95% interval and the two-sided Wilcoxon "
         "signed-rank p;\nverdict on \"more accurate than backprop\" (examples/paper/README.md, protocol): holds if "
         "the interval lies above 0,\ndoes not hold if below 0 or within +-0.05, else inconclusive\n";
    t << "\nbackprop\n" << fmt::format("{:>4} | {:<20} | {:<20}\n", "n", "acc [95% CI]", "rms [95% CI]");
    for (std::size_t n : config.n_values) {
        const auto& r = results.at("backprop", n);
        t << fmt::format("{:>4} | {:<20} | {:<20}\n", n, with_ci(r.accuracy), with_ci(r.rms));
    }
    for (const auto& s : config.scenarios) {
        const auto first = std::find_if(paired.begin(), paired.end(), [&](const auto& p) { return p.method == s.name; });
        t << fmt::format("\n{} - backprop ({} pairs)\n", s.name, first == paired.end() ? 0 : first->accuracy.pairs)
          << fmt::format("{:>4} | {:<20} | {:<20} | {:<31} | {:<31} | {}\n", "n", "acc [95% CI]", "rms [95% CI]",
                         fmt::format("{:<23} {:>7}", "acc diff [95% CI]", "p"),
                         fmt::format("{:<23} {:>7}", "rms diff [95% CI]", "p"), "verdict");
        for (const auto& p : paired) {
            if (p.method != s.name) continue;
            const auto& r = results.at(p.method, p.n);
            t << fmt::format("{:>4} | {:<20} | {:<20} | {:<31} | {:<31} | {}\n", p.n, with_ci(r.accuracy),
                             with_ci(r.rms), difference_text(p.accuracy), difference_text(p.rms),
                             to_string(p.more_accurate));
        }
    }
}

}  // namespace

std::string results_table(const ExperimentResults& results, const CupConfig& config) {
    std::ostringstream t;
    t << fmt::format("test set: {} objects ({:.0f}% cups); mean over {} ({}); acc = accuracy, rms = RMS error "
                     "vs 0.8/0.2, alpha = mean slope weight\n",
                     config.test_examples, 100.0 * config.positive_fraction, repeat_range(config), config.repeats);
    for (const auto& s : config.scenarios)
        t << fmt::format("  {:<14} EBNN, {}, {}\n", s.name, theory_text(theory_label(s)), s.arbitration_block.dump());
    for (const auto& q : results.theories)
        t << fmt::format("  {} ({} examples per net): chain alone acc {:.3f}, rms {:.3f}\n", theory_text(q.theory),
                         q.examples, q.accuracy.mean, q.rms.mean);
    const auto groups = method_groups(config);
    for (std::size_t g = 0; g < groups.size(); ++g) {
        if (g > 0) t << "\n";
        method_table(t, results, config, groups[g]);
    }
    interval_tables(t, results, config);
    return t.str();
}

std::string results_csv(const ExperimentResults& results) {
    std::string csv = "method,n,repeats,accuracy_mean,accuracy_sd,accuracy_ci95_lo,accuracy_ci95_hi,"
                      "rms_mean,rms_sd,rms_ci95_lo,rms_ci95_hi,alpha_mean\n";
    for (const auto& r : results.rows)
        csv += fmt::format("{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", r.method, r.n,
                           r.repeats.size(), r.accuracy.mean, r.accuracy.sd, r.accuracy.ci95.lo, r.accuracy.ci95.hi,
                           r.rms.mean, r.rms.sd, r.rms.ci95.lo, r.rms.ci95.hi, r.alpha.mean);
    return csv;
}

std::string paired_csv(const std::vector<PairedRow>& paired) {
    std::string csv = "method,baseline,n,pairs";
    for (const char* m : {"accuracy", "rms"})
        csv += fmt::format(",{0}_difference,{0}_difference_ci95_lo,{0}_difference_ci95_hi,{0}_wilcoxon_p,"
                           "{0}_wilcoxon_method",
                           m);
    csv += ",verdict_more_accurate\n";
    for (const auto& p : paired) {
        csv += fmt::format("{},backprop,{},{}", p.method, p.n, p.accuracy.pairs);
        for (const auto* d : {&p.accuracy, &p.rms})
            csv += fmt::format(",{:.6f},{:.6f},{:.6f},{:.6g},{}", d->mean, d->ci95.lo, d->ci95.hi, d->wilcoxon.p_value,
                               experiment::to_string(d->wilcoxon.method));
        csv += fmt::format(",{}\n", to_string(p.more_accurate));
    }
    return csv;
}

std::string repeats_csv(const ExperimentResults& results) {
    std::string csv = "method,n,repeat,accuracy,rms,alpha,training_data_fnv1a,init_seed\n";
    for (const auto& row : results.rows)
        for (const auto& r : row.repeats)
            csv += fmt::format("{},{},{},{:.6f},{:.6f},{:.6f},{:016x},{}\n", row.method, row.n, r.repeat,
                               r.metrics.accuracy, r.metrics.rms, r.alpha, r.training_data, r.init_seed);
    return csv;
}

namespace {
bool on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::stringstream ss(path);
    for (std::string dir; std::getline(ss, dir, ':');)
        if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
    return false;
}
}  // namespace

bool write_plot(const fs::path& dir, const ExperimentResults& results, const CupConfig& config, std::ostream& log) {
    std::vector<std::string> methods{"backprop"};
    for (const auto& s : config.scenarios) methods.push_back(s.name);
    // gnuplot datablock names are identifiers; scenario names may hold '-'.
    auto block = [](std::string name) {
        for (auto& c : name) c = c == '-' ? '_' : c;
        return "$" + name;
    };
    // Self-contained script: the data are inline blocks, so it can be rerun anywhere.
    std::string gp;
    for (const auto& m : methods) {
        gp += block(m) + " << EOD\n";
        for (std::size_t n : config.n_values) {
            const auto& r = results.at(m, n);
            gp += fmt::format("{} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f}\n", n, r.accuracy.mean, r.accuracy.ci95.lo,
                              r.accuracy.ci95.hi, r.rms.mean, r.rms.ci95.lo, r.rms.ci95.hi);
        }
        gp += "EOD\n";
    }
    // One row of two panels per group of methods (method_groups); error bars:
    // the 95 % bootstrap interval of the mean, each method shifted a little
    // along n so that the bars do not hide each other.
    const auto groups = method_groups(config);
    gp += fmt::format("set terminal pngcairo size 1100,{} font ',10'\nOUTPUT\n"
                      "set multiplot layout {},2 title 'Cup example: backprop vs EBNN (mean over {}; "
                      "error bars: 95% bootstrap interval of the mean)'\n"
                      "set grid\nset logscale x 2\nset xlabel 'training examples n'\nset bars small\n",
                      450 * groups.size(), groups.size(), repeat_range(config));
    auto plot = [&](const std::vector<std::string>& group, const char* ylabel, int column, const char* key) {
        std::string s = fmt::format("set ylabel '{}'\nset key {}\nplot ", ylabel, key);
        for (std::size_t k = 0; k < group.size(); ++k) {
            const double shift = std::exp2(0.04 * (static_cast<double>(k) - 0.5 * static_cast<double>(group.size() - 1)));
            s += fmt::format("{}{} using ($1*{:.4f}):{}:{}:{} with yerrorlines lw 2 title '{}'", k ? ", " : "",
                             block(group[k]), shift, column, column + 1, column + 2, group[k]);
        }
        return s + "\n";
    };
    for (const auto& group : groups) {
        gp += plot(group, "test accuracy", 2, "bottom right");
        gp += plot(group, "test RMS error", 5, "top right");
    }
    gp += "unset multiplot\n";
    const std::string marker = "OUTPUT";
    std::string shipped = gp, temporary = gp;
    shipped.replace(shipped.find(marker), marker.size(), "set output 'results.png'");
    temporary.replace(temporary.find(marker), marker.size(), "set output '.results.png.tmp'");
    write_file_atomically(dir / "results.gp", shipped);
    if (!on_path("gnuplot")) {
        log << "warning: gnuplot is not on the PATH; skipped results.png (the script is "
            << (dir / "results.gp").string() << ")\n";
        return false;
    }
    // Render under a temporary name, then rename: a reader never sees half a figure.
    write_file_atomically(dir / ".results.tmp.gp", temporary);
    const std::string run = "cd '" + dir.string() + "' && gnuplot .results.tmp.gp";
    const int rc = std::system(run.c_str());
    fs::remove(dir / ".results.tmp.gp");
    if (rc != 0) {
        log << "warning: gnuplot failed (exit status " << rc << "); skipped results.png\n";
        fs::remove(dir / ".results.png.tmp");
        return false;
    }
    fs::rename(dir / ".results.png.tmp", dir / "results.png");
    return true;
}

}  // namespace ebnn::cup

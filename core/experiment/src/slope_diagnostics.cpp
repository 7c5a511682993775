#include "ebnn/experiment/slope_diagnostics.hpp"

#include <fstream>
#include <map>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/rank_correlation.hpp"
#include "ebnn/experiment/statistics.hpp"
#include "ebnn/files.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path slopes_file(const fs::path& dir, const Unit& u) { return dir / "runs" / (u.id() + "-slopes.csv"); }
fs::path correlation_file(const fs::path& dir, const Unit& u) {
    return dir / "runs" / (u.id() + "-slope-correlation.json");
}

std::string quoted(const std::string& field) {
    std::string out = "\"";
    for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

}  // namespace

void SlopeTable::add(const rl::SlopeRecord& record) { rows_.push_back(record); }

std::string SlopeTable::csv() const {
    std::string out = "replay,episode,step,action,delta,alpha,slope_error,true_slope_norm";
    const Index n = rows_.empty() ? 0 : rows_.front().extracted.size();
    for (Index k = 0; k < n; ++k) out += fmt::format(",g{}", k);
    for (Index k = 0; k < n; ++k) out += fmt::format(",true_g{}", k);
    out += "\n";
    for (const auto& r : rows_) {
        out += fmt::format("{},{},{},{},{:.9g},{:.9g},{:.9g},{:.9g}", r.replay, r.episode, r.step, r.action, r.delta,
                           r.alpha, r.slope_error, r.truth.norm());
        for (Index k = 0; k < n; ++k) out += fmt::format(",{:.9g}", r.extracted[k]);
        for (Index k = 0; k < n; ++k) out += fmt::format(",{:.9g}", r.truth[k]);
        out += "\n";
    }
    return out;
}

json SlopeTable::correlation() const {
    std::vector<double> delta, error;
    double alpha = 0.0, norm = 0.0;
    for (const auto& r : rows_) {
        delta.push_back(r.delta);
        error.push_back(r.slope_error);
        alpha += r.alpha;
        norm += r.truth.norm();
    }
    const double m = static_cast<double>(rows_.size());
    const double rho = spearman(delta, error);
    return {{"examples", rows_.size()},
            {"spearman_delta_slope_error", std::isnan(rho) ? json() : json(rho)},
            {"mean_delta", rows_.empty() ? 0.0 : mean(delta)},
            {"mean_alpha", rows_.empty() ? 0.0 : alpha / m},
            {"mean_slope_error", rows_.empty() ? 0.0 : mean(error)},
            {"mean_true_slope_norm", rows_.empty() ? 0.0 : norm / m}};
}

void write_slope_diagnostics(const fs::path& dir, const Unit& unit, const SlopeTable& table) {
    if (table.empty()) return;
    write_file_atomically(slopes_file(dir, unit), table.csv());
    write_file_atomically(correlation_file(dir, unit), table.correlation().dump(2) + "\n");
}

void write_slope_correlation_summary(const fs::path& dir, const std::vector<Unit>& units) {
    struct PerVariant {
        std::vector<double> rho, delta, error;
        long long examples = 0;
    };
    std::vector<std::string> order;
    std::map<std::string, PerVariant> variants;
    for (const auto& unit : units) {
        const fs::path file = correlation_file(dir, unit);
        if (!fs::exists(file)) continue;
        std::ifstream in(file);
        const json c = json::parse(in, nullptr, false);
        if (c.is_discarded() || !c.is_object()) throw Error(file.string() + ": not a slope-correlation record");
        const std::string& name = unit.variant->name;
        if (!variants.contains(name)) order.push_back(name);
        auto& v = variants[name];
        const json rho = c.value("spearman_delta_slope_error", json());
        if (rho.is_number()) v.rho.push_back(rho.get<double>());
        v.delta.push_back(c.value("mean_delta", 0.0));
        v.error.push_back(c.value("mean_slope_error", 0.0));
        v.examples += c.value("examples", 0LL);
    }
    if (order.empty()) return;
    std::string out =
        "variant,units,examples,spearman_mean,spearman_ci95_lo,spearman_ci95_hi,mean_delta,mean_slope_error\n";
    for (const auto& name : order) {
        const auto& v = variants[name];
        std::string rho = ",,";
        if (!v.rho.empty()) {
            const Interval ci = bootstrap_mean_interval(v.rho);
            rho = fmt::format("{:.6g},{:.6g},{:.6g}", mean(v.rho), ci.lo, ci.hi);
        }
        out += fmt::format("{},{},{},{},{:.6g},{:.6g}\n", quoted(name), v.rho.size(), v.examples, rho, mean(v.delta),
                           mean(v.error));
    }
    write_file_atomically(dir / "slope-correlation.csv", out);
}

}  // namespace ebnn::experiment

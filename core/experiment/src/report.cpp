#include "ebnn/experiment/report.hpp"

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "ebnn/files.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/experiment/diagnostics.hpp"
#include "ebnn/experiment/summary.hpp"
#include "ebnn/version.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kStreams[] = {"env", "exploration", "init", "test_starts", "domain_theory"};

constexpr const char* kCsvHeader = "episode,steps,return,test_success,test_mean_steps,mean_alpha";

std::string csv_row(const EpisodeRecord& e, bool with_seconds) {
    std::string row = fmt::format("{},{},{},{},{},{}", e.episode, e.steps, e.total_reward, e.test_success,
                                  e.test_mean_steps, e.mean_alpha);
    if (with_seconds) row += fmt::format(",{:.4f}", e.seconds);
    return row;
}

}  // namespace

json plugin_versions(const ExperimentPlan& plan, PluginRegistry& registry) {
    std::vector<std::string> names{plan.environment.plugin};
    for (const auto& v : plan.variants) {
        names.push_back(v.q_function.plugin);
        if (v.domain_theory.source == DomainTheoryPlan::Source::trained)
            names.push_back(v.domain_theory.training.plugin);
    }
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    json plugins = json::array();
    for (const auto& name : names) {
        const auto& info = registry.info(name);
        plugins.push_back({{"name", info.name},
                           {"kind", to_string(info.kind)},
                           {"version", info.version},
                           {"api_version", info.api_version},
                           {"file", info.file.string()}});
    }
    return plugins;
}

json seed_streams(std::uint64_t root) {
    json streams = json::object();
    for (const char* name : kStreams) streams[name] = derive_seed(root, name);
    return {{"root", root}, {"streams", streams}};
}

std::string conditions_csv(const std::vector<RunResult>& runs) {
    std::string out = "variant,seed,condition,test_success,test_mean_steps\n";
    for (const auto& r : runs)
        for (const auto& c : r.conditions)
            out += fmt::format("\"{}\",{},\"{}\",{},{}\n", r.variant, r.seed, c.name, c.test_success, c.test_mean_steps);
    return out;
}

std::string episodes_csv(const RunResult& run, bool with_seconds) {
    std::string out = std::string(kCsvHeader) + (with_seconds ? ",seconds\n" : "\n");
    for (const auto& e : run.episodes) out += csv_row(e, with_seconds) + "\n";
    return out;
}

void write_run_record(const fs::path& out_dir, const json& config, const ExperimentPlan& plan,
                      const std::vector<std::uint64_t>& seeds, PluginRegistry& registry) {
    write_file_atomically(out_dir / "config.resolved.json", config.dump(2) + "\n");
    const json versions = {{"ebnn", kVersion}, {"plugin_api", kPluginApiVersion}, {"plugins", plugin_versions(plan, registry)}};
    write_file_atomically(out_dir / "versions.json", versions.dump(2) + "\n");
    json seed_list = json::array();
    for (auto s : seeds) seed_list.push_back(seed_streams(s));
    write_file_atomically(out_dir / "seeds.json", seed_list.dump(2) + "\n");
}

std::string timings_csv(const std::vector<RunResult>& runs) {
    std::string out = "variant,seed,episode,seconds\n";
    for (const auto& r : runs)
        for (const auto& e : r.episodes) out += fmt::format("\"{}\",{},{},{:.4f}\n", r.variant, r.seed, e.episode, e.seconds);
    return out;
}

void write_results(const fs::path& out_dir, const ExperimentResult& result) {
    std::string csv = std::string("variant,seed,") + kCsvHeader + "\n";
    for (const auto& r : result.runs)
        for (const auto& e : r.episodes) csv += fmt::format("\"{}\",{},{}\n", r.variant, r.seed, csv_row(e, false));
    write_file_atomically(out_dir / "episodes.csv", csv);
    write_file_atomically(out_dir / "timings.csv", timings_csv(result.runs));
    write_file_atomically(out_dir / "diagnostics.csv", diagnostics_csv(result.runs));
    if (std::any_of(result.runs.begin(), result.runs.end(), [](const RunResult& r) { return !r.conditions.empty(); }))
        write_file_atomically(out_dir / "conditions.csv", conditions_csv(result.runs));
    write_file_atomically(out_dir / "summary.json", result.summary.dump(2) + "\n");
    write_file_atomically(out_dir / "summary.csv", summary_csv(result.summary));
}

}  // namespace ebnn::experiment

#include "ebnn/experiment/learning_curves.hpp"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <map>

#include "ebnn/error.hpp"
#include "ebnn/experiment/csv.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::size_t column(const std::vector<std::string>& header, const std::string& name, const fs::path& file) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw Error(file.string() + ": line 1: no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
}

double number(const std::string& text, const fs::path& file, int line) {
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error != std::errc() || end != text.data() + text.size())
        throw Error(file.string() + ": line " + std::to_string(line) + ": '" + text + "' is not a number");
    return value;
}

// The config's name, description and variant order, as far as the folder tells.
void read_names(const fs::path& folder, RunFolderCurves& out, std::vector<std::string>& order) {
    out.experiment = folder.filename().empty() ? folder.parent_path().filename().string() : folder.filename().string();
    json config;
    if (fs::is_regular_file(folder / "config.resolved.json")) config = load_json_file(folder / "config.resolved.json");
    else if (fs::is_regular_file(folder / "summary.json")) config = load_json_file(folder / "summary.json");
    if (!config.is_object()) return;
    if (config.contains("name") && config["name"].is_string()) out.experiment = config["name"].get<std::string>();
    if (config.contains("experiment") && config["experiment"].is_string())
        out.experiment = config["experiment"].get<std::string>();
    if (config.contains("description") && config["description"].is_string())
        out.description = config["description"].get<std::string>();
    for (const auto& v : config.value("variants", json::array()))
        if (v.is_object() && v.contains("name") && v["name"].is_string()) order.push_back(v["name"].get<std::string>());
}

}  // namespace

constexpr CurveMetricInfo kMetrics[] = {
    {"test_success", "test_success", "test success", "test success (greedy policy from the fixed test starts)"},
    {"steps", "test_mean_steps", "steps per test episode", "steps per test episode (mean over the test starts)"},
    {"alpha", "mean_alpha", "mean alpha", "mean alpha (weight of the slopes, Eq. 1)"},
};

const CurveMetricInfo& info(CurveMetric metric) { return kMetrics[static_cast<int>(metric)]; }

CurveMetric curve_metric(const std::string& name) {
    for (int k = 0; k < static_cast<int>(std::size(kMetrics)); ++k)
        if (name == kMetrics[k].name) return static_cast<CurveMetric>(k);
    throw Error("unknown metric '" + name + "': expected test_success, steps or alpha");
}

RunFolderCurves read_learning_curves(const fs::path& folder, CurveMetric metric) {
    if (!fs::is_directory(folder)) throw Error(folder.string() + ": not a run folder (not a folder)");
    const fs::path file = folder / "episodes.csv";
    if (!fs::is_regular_file(file))
        throw Error(folder.string() + ": not a run folder (no episodes.csv; `ebnn run` writes it when every run of "
                                      "the experiment is done)");
    RunFolderCurves out;
    out.folder = folder;
    std::vector<std::string> order;
    read_names(folder, out, order);

    const auto records = read_csv_records(read_file(file), file.string());
    if (records.empty()) throw Error(file.string() + ": empty");
    const auto& header = records.front().fields;
    const std::size_t c_variant = column(header, "variant", file), c_episode = column(header, "episode", file),
                      c_value = column(header, info(metric).column, file);
    // variant -> episode -> values over runs
    std::map<std::string, std::map<int, std::vector<double>>> values;
    for (std::size_t k = 1; k < records.size(); ++k) {
        const auto& [n, f] = records[k];
        if (f.size() != header.size())
            throw Error(file.string() + ": line " + std::to_string(n) + ": " + std::to_string(f.size()) +
                        " fields, the header has " + std::to_string(header.size()));
        if (std::find(order.begin(), order.end(), f[c_variant]) == order.end()) order.push_back(f[c_variant]);
        values[f[c_variant]][static_cast<int>(number(f[c_episode], file, n))].push_back(number(f[c_value], file, n));
    }
    BootstrapSettings bootstrap;
    bootstrap.resamples = 2000;
    for (const auto& name : order) {
        const auto it = values.find(name);
        if (it == values.end()) continue;  // in the config, but no rows
        LearningCurve curve{name, {}};
        for (const auto& [episode, v] : it->second)
            curve.points.push_back({episode, static_cast<int>(v.size()), mean(v), bootstrap_mean_interval(v, bootstrap)});
        out.curves.push_back(std::move(curve));
    }
    if (out.curves.empty()) throw Error(file.string() + ": no episodes");
    return out;
}

}  // namespace ebnn::experiment

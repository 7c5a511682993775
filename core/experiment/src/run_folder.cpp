#include "ebnn/experiment/run_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/diagnostics.hpp"
#include "ebnn/experiment/report.hpp"
#include "ebnn/files.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/version.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path runs_dir(const fs::path& dir) { return dir / "runs"; }
fs::path csv_file(const fs::path& dir, const Unit& u) { return runs_dir(dir) / (u.id() + ".csv"); }
fs::path record_file(const fs::path& dir, const Unit& u) { return runs_dir(dir) / (u.id() + ".json"); }
fs::path time_file(const fs::path& dir, const Unit& u) { return runs_dir(dir) / (u.id() + ".time.json"); }
fs::path diagnostics_file(const fs::path& dir, const Unit& u) { return runs_dir(dir) / (u.id() + ".diagnostics.csv"); }

json read_json(const fs::path& file) {
    try {
        return json::parse(read_file(file));
    } catch (const json::exception& e) {
        throw Error(file.string() + ": not a result file of ebnn run: " + e.what());
    }
}

// One number of a CSV row, exactly as fmt's shortest round-trip form wrote it.
template <class T>
T parse_field(const std::string& text, const fs::path& file, std::size_t line) {
    T value{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
        throw Error(fmt::format("{}: line {}: '{}' is not a number", file.string(), line, text));
    return value;
}

std::vector<EpisodeRecord> read_episodes(const fs::path& file) {
    std::istringstream in(read_file(file));
    std::string line;
    std::getline(in, line);  // header
    std::vector<EpisodeRecord> episodes;
    for (std::size_t n = 2; std::getline(in, line); ++n) {
        std::vector<std::string> f;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
        if (f.size() != 6) throw Error(fmt::format("{}: line {}: expected 6 columns", file.string(), n));
        EpisodeRecord e;
        e.episode = parse_field<int>(f[0], file, n);
        e.steps = parse_field<int>(f[1], file, n);
        e.total_reward = parse_field<double>(f[2], file, n);
        e.test_success = parse_field<double>(f[3], file, n);
        e.test_mean_steps = parse_field<double>(f[4], file, n);
        e.mean_alpha = parse_field<double>(f[5], file, n);
        episodes.push_back(e);
    }
    return episodes;
}

std::string utc_now() {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string host_name() {
    char name[256] = {};
    return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

bool is_empty_folder(const fs::path& dir) { return fs::is_directory(dir) && fs::is_empty(dir); }

bool is_run_folder(const fs::path& dir) {
    return fs::is_regular_file(dir / "status.json") || fs::is_regular_file(dir / "config.resolved.json");
}

fs::path staging_folder(const fs::path& out) {
    fs::path target = out.lexically_normal();
    if (target.filename().empty()) target = target.parent_path();  // "runs/x/"
    return target.parent_path() / (target.filename().string() + ".overwrite");
}

// The resolved config without what may change between the sessions of one
// run (threads change nothing in the results).
json comparable(json config) {
    if (config.is_object()) config.erase("threads");
    return config;
}

void check_same_config(const fs::path& out, const json& config) {
    const fs::path file = out / "config.resolved.json";
    if (!fs::is_regular_file(file))
        throw Error(out.string() + ": cannot resume: no config.resolved.json (not a run folder of ebnn run)");
    const json old = comparable(read_json(file));
    const json now = comparable(config);
    if (old == now) return;
    const json patch = json::diff(old, now);
    std::string path = patch.empty() ? "" : patch[0].value("path", "");
    // An element added to an array is at ".../-" (its end), which names no value: name the array.
    if (path.ends_with("/-")) path.resize(path.size() - 2);
    std::string was = "(none)", is = "(none)";
    try {
        const json::json_pointer pointer(path);
        if (old.contains(pointer)) was = old.at(pointer).dump();
        if (now.contains(pointer)) is = now.at(pointer).dump();
    } catch (const json::exception&) {
    }
    throw Error(fmt::format("{}: cannot resume: this run's config differs from the one in config.resolved.json at "
                            "{}: {} there, {} now (resume runs the same experiment; --overwrite replaces it)",
                            out.string(), path.empty() ? "/" : path, was, is));
}

}  // namespace

std::string Unit::id() const { return fmt::format("{}-seed{}", variant->file_stem, seed); }

std::vector<Unit> units_of(const ExperimentPlan& plan, const std::vector<std::uint64_t>& seeds) {
    std::vector<Unit> units;
    for (const auto& v : plan.variants)
        for (auto s : seeds) units.push_back({&v, s});
    return units;
}

void write_unit(const fs::path& dir, const Unit& unit, const RunResult& run) {
    write_file_atomically(csv_file(dir, unit), episodes_csv(run, false));
    write_file_atomically(diagnostics_file(dir, unit), unit_diagnostics_csv(run));
    json seconds = json::array();
    for (const auto& e : run.episodes) seconds.push_back(e.seconds);
    write_file_atomically(time_file(dir, unit), json{{"seconds", run.seconds}, {"episodes", seconds}}.dump(2) + "\n");
    json conditions = json::array();
    for (const auto& c : run.conditions)
        conditions.push_back({{"name", c.name}, {"test_success", c.test_success}, {"test_mean_steps", c.test_mean_steps}});
    const json record = {{"variant", run.variant},
                         {"seed", run.seed},
                         {"episodes", run.episodes.size()},
                         {"conditions", conditions},
                         {"domain_theory_rms", run.domain_theory_rms >= 0 ? json(run.domain_theory_rms) : json()},
                         {"domain_theory", run.domain_theory_dir}};
    write_file_atomically(record_file(dir, unit), record.dump(2) + "\n");
}

std::optional<RunResult> read_unit(const fs::path& dir, const Unit& unit) {
    const fs::path record_path = record_file(dir, unit);
    if (!fs::exists(record_path) || !fs::exists(csv_file(dir, unit)) || !fs::exists(time_file(dir, unit)) ||
        !fs::exists(diagnostics_file(dir, unit)))
        return std::nullopt;
    const json record = read_json(record_path);
    const json times = read_json(time_file(dir, unit));
    try {
        RunResult run;
        run.variant = record.at("variant").get<std::string>();
        run.seed = record.at("seed").get<std::uint64_t>();
        if (run.variant != unit.variant->name || run.seed != unit.seed)
            throw Error(record_path.string() + ": the record of variant '" + run.variant + "' seed " +
                        std::to_string(run.seed) + ", not of unit " + unit.id());
        run.episodes = read_episodes(csv_file(dir, unit));
        read_unit_diagnostics(diagnostics_file(dir, unit), run.episodes);
        const auto episodes = record.at("episodes").get<std::size_t>();
        const auto& seconds = times.at("episodes");
        if (run.episodes.size() != episodes || seconds.size() != episodes ||
            episodes != static_cast<std::size_t>(unit.variant->episodes))
            throw Error(record_path.string() + ": unit " + unit.id() + " has " + std::to_string(run.episodes.size()) +
                        " episode rows, its record says " + std::to_string(episodes) + " and the config " +
                        std::to_string(unit.variant->episodes));
        for (std::size_t i = 0; i < episodes; ++i) run.episodes[i].seconds = seconds.at(i).get<double>();
        for (const auto& c : record.at("conditions"))
            run.conditions.push_back({c.at("name").get<std::string>(), c.at("test_success").get<double>(),
                                      c.at("test_mean_steps").get<double>()});
        const auto& rms = record.at("domain_theory_rms");
        run.domain_theory_rms = rms.is_null() ? -1.0 : rms.get<double>();
        run.domain_theory_dir = record.at("domain_theory").get<std::string>();
        run.seconds = times.at("seconds").get<double>();
        return run;
    } catch (const json::exception& e) {
        throw Error(record_path.string() + ": not a unit record of ebnn run: " + e.what());
    }
}

json run_config(const ExperimentPlan& plan, const std::vector<std::uint64_t>& seeds, int threads) {
    json config = plan.resolved;
    config["seeds"] = seeds;
    config["threads"] = threads;
    return config;
}

RunFolder plan_run_folder(const fs::path& out, ExistingRun mode, const json& config, const std::vector<Unit>& units) {
    RunFolder folder;
    folder.out = out;
    folder.work = out;
    std::error_code error;
    const fs::file_status status = fs::status(out, error);
    if (error && status.type() != fs::file_type::not_found)
        throw Error(out.string() + ": cannot use as the run folder: " + error.message());
    if (!fs::exists(status) || is_empty_folder(out)) return folder;
    if (!fs::is_directory(status))
        throw Error(out.string() + ": cannot write the run folder here: a file of that name is in the way");
    switch (mode) {
        case ExistingRun::refuse:
            throw Error(out.string() + ": the run folder exists; pass --resume to continue that run or --overwrite "
                                       "to replace it (or choose another --out)");
        case ExistingRun::resume:
            check_same_config(out, config);
            for (std::size_t i = 0; i < units.size(); ++i)
                if (read_unit(out, units[i])) folder.kept.push_back(i);
            return folder;
        case ExistingRun::overwrite:
            if (!is_run_folder(out))
                throw Error(out.string() + ": --overwrite replaces run folders only, and this folder holds no run "
                                           "(no status.json or config.resolved.json); not touching it");
            folder.work = staging_folder(out);
            folder.replaces = true;
            return folder;
    }
    return folder;
}

void make_run_folder(const RunFolder& folder) {
    if (folder.replaces) fs::remove_all(folder.work);  // a stale one of a killed --overwrite
    std::error_code error;
    fs::create_directories(runs_dir(folder.work), error);
    if (error) throw Error(folder.work.string() + ": cannot make the run folder: " + error.message());
}

void publish_run_folder(const RunFolder& folder) {
    if (!folder.replaces) return;
    // One atomic exchange where the kernel has it: a reader sees the old run
    // or the new one, never neither.
    if (::renameat2(AT_FDCWD, folder.work.c_str(), AT_FDCWD, folder.out.c_str(), RENAME_EXCHANGE) == 0) {
        fs::remove_all(folder.work);
        return;
    }
    const fs::path old = folder.work.string() + ".old";
    fs::remove_all(old);
    fs::rename(folder.out, old);
    fs::rename(folder.work, folder.out);
    fs::remove_all(old);
}

void write_status(const fs::path& dir, const std::string& state, const std::vector<Unit>& units,
                  const std::string& error) {
    json done = json::array();
    for (const auto& u : units)
        if (fs::exists(record_file(dir, u))) done.push_back(u.id());
    json status = {{"state", state},
                   {"units", units.size()},
                   {"done", done.size()},
                   {"done_units", done},
                   {"host", host_name()},
                   {"pid", static_cast<long>(::getpid())},
                   {"updated", utc_now()}};
    if (!error.empty()) status["error"] = error;
    write_file_atomically(dir / "status.json", status.dump(2) + "\n");
}

BuildCommit build_commit(const std::string& version) {
    BuildCommit out;
    const auto plus = version.find('+');
    if (plus == std::string::npos) return out;
    // "g<hash>", "<tag>-<n>-g<hash>", or a tag alone (a build of a tagged commit).
    std::string describe = version.substr(plus + 1);
    constexpr std::string_view dirty = ".dirty";
    if (describe.ends_with(dirty)) {
        out.dirty = true;
        describe.resize(describe.size() - dirty.size());
    }
    const auto g = describe.rfind("-g");
    if (g != std::string::npos) out.commit = describe.substr(g + 2);
    else out.commit = describe.starts_with("g") ? describe.substr(1) : describe;
    return out;
}

void append_provenance(const fs::path& dir, const Invocation& invocation) {
    const fs::path file = dir / "provenance.json";
    json record = fs::exists(file) ? read_json(file) : json::object();
    if (!record.contains("invocations") || !record["invocations"].is_array()) record["invocations"] = json::array();
    const BuildCommit commit = build_commit(kVersion);
    record["invocations"].push_back({{"command_line", invocation.command_line},
                                     {"date", utc_now()},
                                     {"host", host_name()},
                                     {"build", {{"commit", commit.commit}, {"dirty", commit.dirty}}},
                                     {"ebnn", kVersion},
                                     {"plugin_api", kPluginApiVersion},
                                     {"plugins", invocation.plugins},
                                     {"threads", invocation.threads},
                                     {"ranks", invocation.ranks}});
    write_file_atomically(file, record.dump(2) + "\n");
}

}  // namespace ebnn::experiment

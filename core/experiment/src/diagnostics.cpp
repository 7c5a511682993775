#include "ebnn/experiment/diagnostics.hpp"

#include <charconv>
#include <sstream>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kHeader = "episode,end,q_spread,tied_fraction";

std::string row(const EpisodeRecord& e) {
    return fmt::format("{},{},{},{}", e.episode, rl::to_string(e.exploration.end), e.exploration.q_spread,
                       e.exploration.tied_fraction);
}

rl::EpisodeEnd parse_end(const std::string& text, const fs::path& file, std::size_t line) {
    for (auto end : {rl::EpisodeEnd::goal, rl::EpisodeEnd::crash, rl::EpisodeEnd::timeout})
        if (text == rl::to_string(end)) return end;
    throw Error(fmt::format("{}: line {}: '{}' is not goal, crash or timeout", file.string(), line, text));
}

template <class T>
T parse_number(const std::string& text, const fs::path& file, std::size_t line) {
    T value{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
        throw Error(fmt::format("{}: line {}: '{}' is not a number", file.string(), line, text));
    return value;
}

}  // namespace

std::string unit_diagnostics_csv(const RunResult& run) {
    std::string out = std::string(kHeader) + "\n";
    for (const auto& e : run.episodes) out += row(e) + "\n";
    return out;
}

void read_unit_diagnostics(const fs::path& file, std::vector<EpisodeRecord>& episodes) {
    std::istringstream in(read_file(file));
    std::string line;
    std::getline(in, line);  // header
    std::size_t i = 0;
    for (std::size_t n = 2; std::getline(in, line); ++n, ++i) {
        std::vector<std::string> f;
        std::stringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
        if (f.size() != 4) throw Error(fmt::format("{}: line {}: expected 4 columns", file.string(), n));
        if (i >= episodes.size() || parse_number<int>(f[0], file, n) != episodes[i].episode)
            throw Error(fmt::format("{}: line {}: episode {} does not match the unit's episodes file", file.string(),
                                    n, f[0]));
        auto& d = episodes[i].exploration;
        d.end = parse_end(f[1], file, n);
        d.q_spread = parse_number<double>(f[2], file, n);
        d.tied_fraction = parse_number<double>(f[3], file, n);
    }
    if (i != episodes.size())
        throw Error(fmt::format("{}: {} episode rows, the unit has {}", file.string(), i, episodes.size()));
}

std::string diagnostics_csv(const std::vector<RunResult>& runs) {
    std::string out = std::string("variant,seed,") + kHeader + "\n";
    for (const auto& r : runs)
        for (const auto& e : r.episodes) out += fmt::format("\"{}\",{},{}\n", r.variant, r.seed, row(e));
    return out;
}

json run_diagnostics(const RunResult& run) {
    int goals = 0, crashes = 0, timeouts = 0;
    json first_goal;  // null: never
    double spread = 0.0, tied = 0.0;
    for (const auto& e : run.episodes) {
        switch (e.exploration.end) {
            case rl::EpisodeEnd::goal:
                if (goals++ == 0) first_goal = e.episode;
                break;
            case rl::EpisodeEnd::crash: ++crashes; break;
            case rl::EpisodeEnd::timeout: ++timeouts; break;
        }
        spread += e.exploration.q_spread;
        tied += e.exploration.tied_fraction;
    }
    const double n = run.episodes.empty() ? 1.0 : static_cast<double>(run.episodes.size());
    return {{"first_goal_episode", first_goal}, {"goals", goals},          {"crashes", crashes},
            {"timeouts", timeouts},             {"mean_q_spread", spread / n}, {"mean_tied_fraction", tied / n}};
}

}  // namespace ebnn::experiment

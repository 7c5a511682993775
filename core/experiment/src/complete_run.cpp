#include "ebnn/experiment/complete_run.hpp"

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/experiment/saved_run.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;

std::vector<RunResult> read_complete_run(const fs::path& dir, PluginRegistry& registry) {
    if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a run folder (no such folder)");
    const fs::path status_file = dir / "status.json";
    if (!fs::is_regular_file(status_file))
        throw Error(dir.string() + ": not a run folder (no status.json; `ebnn run` writes one)");
    const auto status = load_json_file(status_file);
    const std::string state = status.is_object() && status.contains("state") && status["state"].is_string()
                                  ? status["state"].get<std::string>()
                                  : std::string("?");
    if (state != kComplete)
        throw Error(fmt::format("{}: the run is not complete (status.json says '{}', {} of {} units done); finish it "
                                "with `ebnn run ... --resume`",
                                dir.string(), state, status.value("done", 0), status.value("units", 0)));
    const SavedRun run = open_saved_run(dir, registry);
    std::vector<RunResult> results;
    for (const auto& unit : run.units) {
        auto result = read_unit(dir, unit);
        if (!result) throw Error(fmt::format("{}: unit {} has no complete files under runs/", dir.string(), unit.id()));
        results.push_back(std::move(*result));
    }
    return results;
}

}  // namespace ebnn::experiment

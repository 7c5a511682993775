#pragma once
// The run folder of an experiment, as the runner writes it:
//
//   status.json           running / complete / failed, units done (rewritten as units finish)
//   provenance.json       each invocation: command line, date, host, build commit, versions, threads, ranks
//   config.resolved.json  what ran (a runnable config: `ebnn run` on it repeats the run)
//   versions.json  seeds.json
//   runs/<stem>-seed<seed>.csv     one unit's episodes     } a unit's files, complete on their
//   runs/<stem>-seed<seed>.json    its record (written last) } own: read_unit() reads them back
//   runs/<stem>-seed<seed>.time.json  its wall-clock times
//   runs/<stem>-seed<seed>.q/         its final Q, with --save-q (saved_q.hpp)
//   runs/<stem>-seed<seed>.diagnostics.csv  its exploration diagnostics (diagnostics.hpp)
//   episodes.csv  conditions.csv  summary.json  summary.csv  timings.csv  diagnostics.csv  (when all units are done)
//
// Every file except provenance.json, status.json, timings.csv, the
// *.time.json files and the "seconds" of summary.json is the same, byte for
// byte, for the same config and seeds, however the run was split, killed
// or resumed.
//
// A folder holds one run: an existing one is refused unless the run resumes
// it (same resolved config; complete units are kept) or overwrites it (the
// new run is built in <out>.overwrite beside it and replaces it only when
// complete).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/results.hpp"

namespace ebnn::experiment {

/// What to do with an --out folder that already holds files.
enum class ExistingRun {
    refuse,     ///< Error naming --resume and --overwrite
    resume,     ///< keep its complete units, run the others (its config must match)
    overwrite,  ///< run in a folder beside it, then replace it
};

/// One unit: one variant run with one seed.
struct Unit {
    const VariantPlan* variant = nullptr;
    std::uint64_t seed = 0;
    std::string id() const;  ///< "<stem>-seed<seed>", the stem of its files
};

/// Every unit of `plan` with `seeds`: variant-major, then seed, in config order.
std::vector<Unit> units_of(const ExperimentPlan& plan, const std::vector<std::uint64_t>& seeds);

/// Writes the unit's files into `dir`/runs, its record last (atomically
/// each): the record's presence means the unit is complete.
void write_unit(const std::filesystem::path& dir, const Unit& unit, const RunResult& run);

/// The unit's result as it was written, or nothing if its files are not all
/// there. Throws Error naming the file if one is there but unreadable or of
/// another unit (variant, seed, episodes).
std::optional<RunResult> read_unit(const std::filesystem::path& dir, const Unit& unit);

/// The config a run records in config.resolved.json (the plan's, with the
/// seeds and threads it ran with).
nlohmann::json run_config(const ExperimentPlan& plan, const std::vector<std::uint64_t>& seeds, int threads);

/// Where a run goes, decided before anything is written (every process of a
/// run decides the same from the same files).
struct RunFolder {
    std::filesystem::path out;      ///< the --out folder
    std::filesystem::path work;     ///< where the files are written: `out`, or the staging folder
    bool replaces = false;          ///< work is a staging folder that replaces `out` when complete
    std::vector<std::size_t> kept;  ///< indices of units complete in `out` (resume)
};

/// Checks `out` against `mode` and the run's config: refuses an existing
/// run folder (refuse), one whose resolved config differs (resume, naming
/// the first JSON path that differs) or a path that is not a folder.
RunFolder plan_run_folder(const std::filesystem::path& out, ExistingRun mode, const nlohmann::json& config,
                          const std::vector<Unit>& units);

/// Makes `folder.work` (removing a stale staging folder) with its runs/.
void make_run_folder(const RunFolder& folder);

/// Puts a complete staging folder in the place of `folder.out`.
void publish_run_folder(const RunFolder& folder);

/// Run states of status.json.
inline constexpr const char* kRunning = "running";
inline constexpr const char* kComplete = "complete";
inline constexpr const char* kFailed = "failed";

/// status.json: {"state", "units", "done", "done_units": [ids], "error"?, "host", "pid", "updated"}.
/// `done` lists the units whose record exists in `dir`.
void write_status(const std::filesystem::path& dir, const std::string& state, const std::vector<Unit>& units,
                  const std::string& error = {});

/// The context of one invocation, for provenance.json.
struct Invocation {
    std::vector<std::string> command_line;  ///< argv as given; empty: not known (library use)
    int threads = 1;
    int ranks = 1;
    nlohmann::json plugins;  ///< as in versions.json
};

/// This build's git commit and whether its tree had uncommitted changes,
/// from ebnn::kVersion ("0.1.0+g<hash>[.dirty]"); commit "" outside a checkout.
struct BuildCommit {
    std::string commit;
    bool dirty = false;
};
BuildCommit build_commit(const std::string& version);

/// Appends this invocation to provenance.json in `dir` ({"invocations": [...]}).
void append_provenance(const std::filesystem::path& dir, const Invocation& invocation);

}  // namespace ebnn::experiment

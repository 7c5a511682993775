// Numbers a plugin gets wrong are reported, never a crash: a Q plugin that
// predicts NaN used to reach Rng::below(0), an integer division by zero
// (SIGFPE, exit 136, nothing written).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

/// quick.json, one short run, with the Q function of the test plugin that
/// predicts NaN once fitted (tests/sdk/faulty, defect "nan_q").
void write_nan_q_config(const ScratchDir& dir) {
    auto config = small_experiment();
    config["learner"]["episodes"] = 3;
    config["q_function"] = {{"plugin", "sdk-faulty"}, {"params", {{"defect", "nan_q"}}}};
    write_file(dir / "exp.json", config.dump(2));
}

Outcome run_numerics_config(const ScratchDir& dir) {
    return run(ebnn_program(),
               {"--plugin-path", test_plugin_dir().string(), "run", "exp.json", "--quiet", "--out",
                (dir / "out").string()},
               dir.path);
}

}  // namespace

TEST_CASE("a Q plugin predicting NaN is a numerical error naming the plugin and the action, not SIGFPE") {
    ScratchDir dir("nan-q");
    write_nan_q_config(dir);
    const auto outcome = run_numerics_config(dir);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
    CHECK_THAT(outcome.err, Contains("Q plugin 'sdk-faulty' predicted Q = nan for action "));
    // No results: the run record (resolved config, seeds, versions) is
    // written before the runs start, the per-run CSVs only after them.
    for (const auto& [file, contents] : snapshot(dir.path)) CHECK_FALSE(file.ends_with(".csv"));
}

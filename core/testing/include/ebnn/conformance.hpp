#pragma once
// The checks every approximator plugin must pass, as a library function so
// that `ebnn check-plugin` and the test suite run exactly the same code.
//
// Each check catches its own exceptions and records PASS/FAIL with what it
// measured; a failing check never stops the others (checks that need a
// working object are reported as failed with the reason).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/types.hpp"

namespace ebnn {

class PluginRegistry;

struct ConformanceOptions {
    /// The params block (validated against the plugin's schema, defaults filled).
    nlohmann::json params = nlohmann::json::object();
    Index input_dim = 3;
    Index output_dim = 2;
    std::uint64_t seed = 20260613;
    /// Threads of the thread-safety check (more than cores: see there), and
    /// the time (seconds) they call the const methods concurrently; the
    /// check stops at the first wrong result.
    int threads = 8;
    double race_seconds = 0.3;
    /// Max scale-aware error (relative_error) of the Jacobian against central
    /// differences with step fd_step.
    double fd_tolerance = 1e-6;
    double fd_step = 1e-5;
    /// Max scale-aware error between two analytic routes to the same number
    /// (vjp vs Jacobian rows, predict_batch vs predict_one): rounding only.
    double consistency_tolerance = 1e-10;
    /// A fit must bring the value loss below this fraction of the loss of the
    /// best constant predictor (the targets' variance).
    double fit_fraction = 0.5;
    /// Slope fitting must bring the slope loss below this fraction of the
    /// slope loss of the same model fitted on values only.
    double slope_fit_fraction = 0.5;
    /// Examples of the slope-fit problem: few, so values alone leave the
    /// slopes open and slope targets have something to add.
    Index slope_examples = 6;
    /// Folder for scratch model files; empty: a fresh folder under temp.
    std::filesystem::path scratch_dir;
    /// Run only the checks of these names (conformance_check_names()), in
    /// their usual order; empty: all. An unknown name is a ConfigError. A
    /// check run alone tests what it tests in the full run: each builds its
    /// own fixtures, or reads shared ones that no check changes.
    std::vector<std::string> only;
};

struct CheckResult {
    std::string name;
    bool passed = false;
    std::string detail;  ///< what was measured, or why it failed
};

struct ConformanceReport {
    std::string plugin;          ///< as asked for (name or path)
    std::string resolved_name;   ///< the name the plugin calls itself ("" if it did not load)
    std::string file;
    std::string version;
    std::vector<CheckResult> checks;

    bool passed() const;
    int failures() const;
    /// The result of check `name`; throws std::out_of_range if not run.
    const CheckResult& at(const std::string& name) const;
    /// One line per check, then a summary line.
    std::string format() const;
};

/// Run every check on approximator plugin `name_or_path` (a plugin name
/// found on the registry's search path, or a path to an ebnn-<name>.so).
/// A plugin that cannot be loaded or is not an approximator is a
/// PluginError, params that do not validate a ConfigError: one error, not
/// a report of failed checks.
ConformanceReport check_approximator_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                            const ConformanceOptions& options = {});

/// The names of the checks in the order they run (stable: tests refer to them).
const std::vector<std::string>& conformance_check_names();

}  // namespace ebnn

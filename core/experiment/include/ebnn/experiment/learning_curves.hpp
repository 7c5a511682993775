#pragma once
// Learning curves of a run folder, for `ebnn plot`: per variant and
// episode, the mean over runs of one measure with its bootstrap interval.
// Reads the documented files of a run folder (episodes.csv; names from
// config.resolved.json or summary.json when they are there), by column name,
// so that added columns or files do not break it.
#include <filesystem>
#include <string>
#include <vector>

#include "ebnn/experiment/statistics.hpp"

namespace ebnn::experiment {

/// Values index the table behind info(): keep the order.
enum class CurveMetric {
    test_success,  ///< episodes.csv test_success
    steps,         ///< episodes.csv test_mean_steps
    alpha,         ///< episodes.csv mean_alpha
};

/// What `ebnn plot --metric` can draw: its name there, its episodes.csv
/// column, a short axis label and a longer description.
struct CurveMetricInfo {
    const char* name;
    const char* column;
    const char* axis;
    const char* description;
};
const CurveMetricInfo& info(CurveMetric metric);
/// The metric named "test_success", "steps" or "alpha"; else throws Error.
CurveMetric curve_metric(const std::string& name);

struct CurvePoint {
    int episode = 0;
    int runs = 0;  ///< runs that reached this episode
    double mean = 0.0;
    Interval ci95;  ///< percentile bootstrap (statistics.hpp), 2000 resamples
};

struct LearningCurve {
    std::string variant;
    std::vector<CurvePoint> points;  ///< by episode
};

struct RunFolderCurves {
    std::filesystem::path folder;
    std::string experiment;   ///< config's name (else the folder's name)
    std::string description;  ///< config's description, if any
    std::vector<LearningCurve> curves;  ///< variants in config order (else in order of appearance)
};

/// The learning curves of `metric` in run folder `folder`. Throws Error for
/// a folder that is not a run folder (no episodes.csv) or a file that does
/// not read as one, naming the file (and line).
RunFolderCurves read_learning_curves(const std::filesystem::path& folder, CurveMetric metric);

}  // namespace ebnn::experiment

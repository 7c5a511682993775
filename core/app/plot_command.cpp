// `ebnn plot RUN_DIR... [--out FILE] [--metric test_success|steps|alpha]`:
// learning curves of one or more run folders on one picture, per variant
// the mean over runs with its 95% bootstrap band, drawn by gnuplot
// (pngcairo or SVG by the file's extension).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "command.hpp"
#include "gnuplot.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/learning_curves.hpp"

namespace ebnn::app {
namespace {

namespace fs = std::filesystem;
using experiment::CurveMetric;
using experiment::RunFolderCurves;

struct PlotArgs {
    std::vector<std::string> folders;
    std::string out;
    std::string metric = "test_success";
};

std::string title_of(const std::vector<RunFolderCurves>& runs, CurveMetric metric) {
    std::string names;
    for (const auto& r : runs) names += (names.empty() ? "" : " vs ") + r.experiment;
    std::string title =
        fmt::format("{}: {} (mean over runs, 95% bootstrap band)", names, experiment::info(metric).axis);
    if (runs.size() == 1 && !runs[0].description.empty()) {
        std::string d = runs[0].description;
        if (d.size() > 110) d = d.substr(0, 107) + "...";
        title += "\n" + d;
    }
    return title;
}

// How a curve's label names its run folder: the experiment's name, or the
// folder when two folders hold the same experiment.
std::string source_name(const std::vector<RunFolderCurves>& runs, const RunFolderCurves& run) {
    const auto same = std::count_if(runs.begin(), runs.end(),
                                    [&](const RunFolderCurves& r) { return r.experiment == run.experiment; });
    return same > 1 ? run.folder.lexically_normal().string() : run.experiment;
}

// The gnuplot program: one data block per curve, then the bands and lines.
std::string gnuplot_script(const std::vector<RunFolderCurves>& runs, CurveMetric metric) {
    std::string script = fmt::format("set title {} noenhanced\nset xlabel 'episode'\nset ylabel {}\nset grid\n",
                                     gnuplot::double_quoted(title_of(runs, metric)),
                                     gnuplot::quoted(experiment::info(metric).axis));
    script += metric == CurveMetric::steps ? "set key top right\n" : "set key bottom right\nset yrange [0:1]\n";
    script += "set style fill transparent solid 0.18 noborder\nset linetype cycle 9\n";
    std::string plots;
    int k = 0;
    for (const auto& run : runs)
        for (const auto& curve : run.curves) {
            ++k;
            script += fmt::format("$c{} << EOD\n", k);
            for (const auto& p : curve.points)
                script += fmt::format("{} {} {} {}\n", p.episode, p.mean, p.ci95.lo, p.ci95.hi);
            script += "EOD\n";
            const std::string label = runs.size() > 1 ? source_name(runs, run) + ": " + curve.variant : curve.variant;
            const int runs_at_start = curve.points.empty() ? 0 : curve.points.front().runs;
            plots += fmt::format(
                "{}$c{} using 1:3:4 with filledcurves lc {} notitle, $c{} using 1:2 with lines lw 2 lc {} title {}",
                plots.empty() ? "" : ", ", k, k, k, k, gnuplot::quoted(fmt::format("{} ({} runs)", label, runs_at_start)));
        }
    return script + "plot " + plots + "\n";
}

const CommandRegistration registration{"plot", [](CLI::App& app, const GlobalOptions&) {
    auto* cmd = app.add_subcommand(
        "plot", "Learning curves of run folders: per variant the mean over runs with a 95% bootstrap band (gnuplot)");
    auto args = std::make_shared<PlotArgs>();
    cmd->add_option("run_dirs", args->folders, "Run folders (written by `ebnn run`); several: one picture")
        ->required()
        ->type_name("RUN_DIR...");
    cmd->add_option("--out", args->out, "Picture to write, .png or .svg (default: RUN_DIR/plot-<metric>.png)")
        ->type_name("FILE");
    cmd->add_option("--metric", args->metric, "What to plot per episode")
        ->check(CLI::IsMember({"test_success", "steps", "alpha"}))
        ->capture_default_str();
    return std::function<int()>([args] {
        const CurveMetric metric = experiment::curve_metric(args->metric);
        std::vector<RunFolderCurves> runs;
        for (const auto& folder : args->folders) runs.push_back(experiment::read_learning_curves(folder, metric));
        const fs::path out = args->out.empty() ? fs::path(args->folders.front()) / ("plot-" + args->metric + ".png")
                                               : fs::path(args->out);
        gnuplot::draw(gnuplot_script(runs, metric), out, 1000, 650);
        std::cout << out.string() << "\n";
        return 0;
    });
}};

}  // namespace
}  // namespace ebnn::app

// `ebnn inspect-dt DIR --action A [--observation x,...]`: one action model
// of a saved domain theory at one observation — its prediction (the next
// observation and the pay-off) and its output-input slope matrix, the
// Jacobian EBNN extracts slopes from (paper Fig. 9), printed, written as CSV
// and drawn as a Hinton diagram (white: positive, black: negative, box
// area: magnitude).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"
#include "gnuplot.hpp"

namespace ebnn::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct InspectArgs {
    std::string dir;
    int action = -1;
    std::vector<double> observation;
    std::uint64_t start_seed = 0;
    std::string out;
    std::string csv;
};

// What the manifest says the domain theory fits (checked again by the load).
experiment::DomainTheoryExpectation expectation_of(const fs::path& dir) {
    const fs::path file = dir / "manifest.json";
    if (!fs::is_regular_file(file))
        throw Error(dir.string() + ": not a domain theory folder (no manifest.json; `ebnn train-domain-theory` "
                                   "writes one, and so does every entry of a run's domain-theory cache)");
    const json m = load_json_file(file);
    try {
        return {m.at("environment").at("plugin").get<std::string>(), m.at("environment").at("params"),
                m.at("observation_dim").get<long long>(), m.at("action_count").get<int>()};
    } catch (const json::exception&) {
        throw ModelFileError(file.string() + ": no environment, observation_dim or action_count");
    }
}

// Row names of the slope matrix: the predicted observation, then the pay-off.
std::vector<std::string> output_names(long long obs_dim) {
    std::vector<std::string> names;
    for (long long i = 0; i < obs_dim; ++i) names.push_back(fmt::format("next x{}", i));
    names.push_back("pay-off");
    return names;
}

std::string slopes_csv(const Matrix& J) {
    std::string out = "output";
    for (Index j = 0; j < J.cols(); ++j) out += fmt::format(",x{}", j);
    out += "\n";
    const auto names = output_names(J.cols());
    for (Index i = 0; i < J.rows(); ++i) {
        out += names[static_cast<std::size_t>(i)];
        for (Index j = 0; j < J.cols(); ++j) out += fmt::format(",{}", J(i, j));
        out += "\n";
    }
    return out;
}

std::string slopes_table(const Matrix& J) {
    std::string out = fmt::format("  {:<10}", "");
    for (Index j = 0; j < J.cols(); ++j) out += fmt::format(" {:>10}", fmt::format("d/dx{}", j));
    out += "\n";
    const auto names = output_names(J.cols());
    for (Index i = 0; i < J.rows(); ++i) {
        out += fmt::format("  {:<10}", names[static_cast<std::size_t>(i)]);
        for (Index j = 0; j < J.cols(); ++j) out += fmt::format(" {:>10.4f}", J(i, j));
        out += "\n";
    }
    return out;
}

// Hinton diagram: one square per slope, side sqrt(|slope| / max |slope|)
// (area proportional to magnitude), on a gray ground; rows top to bottom.
std::string hinton_script(const Matrix& J, const std::string& title) {
    const double largest = std::max(J.cwiseAbs().maxCoeff(), 1e-300);
    std::string script = fmt::format("set title {}\nunset key\nset size ratio -1\n", gnuplot::double_quoted(title));
    script += fmt::format("set xrange [-0.5:{}]\nset yrange [{}:-0.5]\n", J.cols() - 0.5, J.rows() - 0.5);
    script += "set object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb '#808080' fillstyle solid noborder\n";
    std::string xtics, ytics;
    for (Index j = 0; j < J.cols(); ++j) xtics += fmt::format("{}'x{}' {}", j ? ", " : "", j, j);
    const auto names = output_names(J.cols());
    for (Index i = 0; i < J.rows(); ++i)
        ytics += fmt::format("{}'{}' {}", i ? ", " : "", names[static_cast<std::size_t>(i)], i);
    script += fmt::format("set xtics ({}) nomirror\nset ytics ({}) nomirror\n", xtics, ytics);
    script += "set xlabel 'input (observation)'\nset ylabel 'output of the action model'\n";
    script += "set style fill solid 1.0 noborder\n$slopes << EOD\n";
    for (Index i = 0; i < J.rows(); ++i)
        for (Index j = 0; j < J.cols(); ++j) {
            const double half = 0.45 * std::sqrt(std::abs(J(i, j)) / largest);
            script += fmt::format("{} {} {} {}\n", j, i, half, J(i, j) >= 0 ? 0xffffff : 0x000000);
        }
    return script + "EOD\nplot $slopes using 1:2:3:3:4 with boxxyerror lc rgb variable\n";
}

const CommandRegistration registration{"inspect-dt", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "inspect-dt", "One action model of a saved domain theory at one observation: prediction and slope matrix "
                      "(printed, CSV, Hinton diagram; paper Fig. 9)");
    auto args = std::make_shared<InspectArgs>();
    cmd->add_option("dir", args->dir, "Domain theory folder (ebnn train-domain-theory, or a cache entry)")
        ->required();
    cmd->add_option("--action", args->action, "Action whose model to inspect (0-based)")->required();
    cmd->add_option("--observation", args->observation,
                    "Observation to explain, comma-separated (default: the environment's start for --start-seed)")
        ->delimiter(',');
    cmd->add_option("--start-seed", args->start_seed, "Reset seed of the start when no --observation is given")
        ->capture_default_str();
    cmd->add_option("--out", args->out, "Hinton diagram, .png or .svg (default: slopes-action<A>.png here)")
        ->type_name("FILE");
    cmd->add_option("--csv", args->csv, "Slope matrix as CSV (default: the picture's name with .csv)")
        ->type_name("FILE");
    return std::function<int()>([args, &global] {
        const fs::path dir = args->dir;
        const auto expected = expectation_of(dir);
        if (args->action < 0 || args->action >= expected.action_count)
            throw Error(fmt::format("--action {}: the domain theory has actions 0 to {}", args->action,
                                    expected.action_count - 1));
        PluginRegistry registry(global.plugin_path);
        const auto stored = experiment::load_domain_theory(dir, registry, expected, dir.string());
        Vector x;
        if (!args->observation.empty()) {
            if (static_cast<long long>(args->observation.size()) != expected.observation_dim)
                throw Error(fmt::format("--observation has {} values; the domain theory's observations have {}",
                                        args->observation.size(), expected.observation_dim));
            x = Eigen::Map<const Vector>(args->observation.data(), static_cast<Index>(args->observation.size()));
        } else {
            x = registry.create_environment(expected.env_plugin, expected.env_params, dir.string())
                    ->reset(args->start_seed);
        }
        const DifferentiableModel& model = stored.models->model(args->action);
        const Vector y = model.predict(x);
        const Matrix J = model.jacobian_at(x);
        const double scale = stored.models->payoff_scale();
        const auto vec = [](const Vector& v) {
            return fmt::format("[{:.4f}]", fmt::join(v.begin(), v.end(), ", "));
        };
        std::cout << fmt::format("domain theory {}: environment {}, {} actions, {} observations, test RMS {:.4f}\n",
                                 dir.string(), expected.env_plugin, expected.action_count, expected.observation_dim,
                                 stored.test_rms)
                  << fmt::format("action {} at observation {}:\n", args->action, vec(x))
                  << fmt::format("  predicted next observation {}\n", vec(y.head(expected.observation_dim)))
                  << fmt::format("  predicted pay-off {:.4f} (reward units; the model's output times {})\n",
                                 y(expected.observation_dim) * scale, scale)
                  << "slopes d output / d input (the pay-off row in model units):\n"
                  << slopes_table(J);
        const fs::path out = args->out.empty() ? fs::path(fmt::format("slopes-action{}.png", args->action))
                                               : fs::path(args->out);
        const fs::path csv = args->csv.empty() ? fs::path(out).replace_extension(".csv") : fs::path(args->csv);
        write_file_atomically(csv, slopes_csv(J));
        std::cout << csv.string() << "\n";
        // A long observation does not fit the title; it is printed above and in the CSV.
        const std::string at = x.size() <= 8 ? vec(x) : fmt::format("a {}-value observation", x.size());
        const std::string title = fmt::format("slopes of action model {} ({}) at {}\nwhite: positive, black: "
                                              "negative, area: magnitude (largest {:.3g})",
                                              args->action, expected.env_plugin, at, J.cwiseAbs().maxCoeff());
        const int size = static_cast<int>(std::clamp<Index>(120 * std::max(J.rows(), J.cols()), 640, 1400));
        gnuplot::draw(hinton_script(J, title), out, size + 160, size);
        std::cout << out.string() << "\n";
        return 0;
    });
}};

}  // namespace
}  // namespace ebnn::app

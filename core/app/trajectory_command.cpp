// `ebnn trajectory RUN_DIR --variant V --seed S [--start K ...] [--condition C]`:
// the greedy policy of a unit's saved Q (`ebnn run --save-q`) rolled out
// from some of the run's test starts, and the robot's path drawn in its
// world (paper Fig. 10): the map the environment describes in reset_info
// (walls, obstacles, goal; see ebnn/environment.hpp), the start, each
// step's pose, collisions and how each episode ended. PNG or SVG by
// gnuplot, and the poses as CSV. An environment without a map gets the
// path alone; one without poses in its step info cannot be drawn.
#include <algorithm>
#include <iostream>
#include <limits>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "command.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/experiment/saved_run.hpp"
#include "ebnn/files.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/trajectory.hpp"
#include "gnuplot.hpp"

namespace ebnn::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TrajectoryArgs {
    std::string dir;
    std::string variant;
    std::string seed;
    std::vector<int> starts;
    std::string condition = "training";
    std::string conditions;
    std::string out;
    std::string csv;
};

struct Pose {
    double x = 0, y = 0, heading = 0;
};

struct Path {
    int start = 0;              ///< index among the run's test starts
    std::uint64_t reset_seed = 0;
    rl::Trajectory rollout;
    std::vector<Pose> poses;    ///< the start, then after each step
    std::string end;            ///< how it ended, for a person
};

Pose pose_of(const Info& info, const std::string& where) {
    try {
        const auto& p = info.at("pose");
        return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
    } catch (const json::exception&) {
        throw Error(where + ": the environment gives no pose (info \"pose\": [x, y, heading]), so its path cannot "
                            "be drawn");
    }
}

std::string event_of(const Info& info) {
    const auto it = info.find("event");
    return it != info.end() && it->is_string() ? it->get<std::string>() : "";
}

std::string end_text(const rl::Trajectory& t) {
    const std::string event = t.steps.empty() ? "" : event_of(t.steps.back().info);
    std::string why = t.end == std::string("max_steps") ? "the step cap" : event.empty() ? t.end : event;
    return fmt::format("{} after {} step{}", why, t.outcome.steps, t.outcome.steps == 1 ? "" : "s");
}

// The map of reset_info (ebnn/environment.hpp) as gnuplot objects; "" when
// there is none. `bounds` gets the map's bounds.
std::string map_objects(const json& map, std::array<double, 4>& bounds, int& object, const std::string& plugin) {
    std::string out;
    try {
        const auto& b = map.at("bounds");
        bounds = {b.at(0).get<double>(), b.at(1).get<double>(), b.at(2).get<double>(), b.at(3).get<double>()};
        const auto color = [](const std::string& kind) {
            return kind == "goal" ? "'#2ca02c' fs transparent solid 0.25 border lc rgb '#2ca02c'"
                   : kind == "marker" ? "'#006400' fs solid 1.0 border lc rgb '#006400'"
                                      : "'#7f7f7f' fs solid 0.8 border lc rgb '#404040'";
        };
        for (const auto& c : map.value("circles", json::array()))
            out += fmt::format("set object {} circle at {},{} size {} fc rgb {} behind\n", ++object,
                               c.at("center").at(0).get<double>(), c.at("center").at(1).get<double>(),
                               c.at("radius").get<double>(), color(c.value("kind", "obstacle")));
        for (const auto& r : map.value("boxes", json::array()))
            out += fmt::format("set object {} rectangle from {},{} to {},{} fc rgb {} behind\n", ++object,
                               r.at("min").at(0).get<double>(), r.at("min").at(1).get<double>(),
                               r.at("max").at(0).get<double>(), r.at("max").at(1).get<double>(),
                               color(r.value("kind", "obstacle")));
        out += fmt::format("set object {} rectangle from {},{} to {},{} fs empty border lc rgb 'black' lw 3 behind\n",
                           ++object, bounds[0], bounds[1], bounds[2], bounds[3]);
    } catch (const json::exception& e) {
        throw Error("environment plugin '" + plugin + "': its reset_info \"map\" is malformed: " + e.what());
    }
    return out;
}

std::string gnuplot_script(const std::vector<Path>& paths, const std::string& title, const std::string& plugin) {
    std::string script = fmt::format("set title {}\nset size ratio -1\nset key below\n"
                                     "set xlabel 'x'\nset ylabel 'y'\nset linetype cycle 8\n",
                                     gnuplot::double_quoted(title));
    // Every distinct map (a marker drawn anew per start) under the paths.
    std::set<std::string> drawn;
    std::array<double, 4> bounds{};
    bool has_bounds = false;
    int object = 0;
    for (const auto& p : paths) {
        const auto it = p.rollout.start_info.find("map");
        if (it == p.rollout.start_info.end() || !drawn.insert(it->dump()).second) continue;
        script += map_objects(*it, bounds, object, plugin);
        has_bounds = true;
    }
    if (has_bounds) {
        const double pad = 0.02 * std::max(bounds[2] - bounds[0], bounds[3] - bounds[1]);
        script += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", bounds[0] - pad, bounds[2] + pad,
                              bounds[1] - pad, bounds[3] + pad);
    }
    std::string plots, collisions, avoided;
    for (std::size_t k = 0; k < paths.size(); ++k) {
        const auto& p = paths[k];
        script += fmt::format("$path{} << EOD\n", k);
        for (const auto& pose : p.poses) script += fmt::format("{} {}\n", pose.x, pose.y);
        script += "EOD\n";
        for (std::size_t s = 0; s < p.rollout.steps.size(); ++s) {
            const auto& info = p.rollout.steps[s].info;
            const Pose& at = p.poses[s + 1];
            if (event_of(info) == "collision") collisions += fmt::format("{} {}\n", at.x, at.y);
            if (const auto a = info.find("avoided"); a != info.end() && a->is_boolean() && a->get<bool>())
                avoided += fmt::format("{} {}\n", at.x, at.y);
        }
        const int lt = static_cast<int>(k % 8) + 1;
        plots += fmt::format("{}$path{} using 1:2 with linespoints lt {} lw 2 pt 7 ps 0.6 title {}, "
                             "$path{} every ::0::0 using 1:2 with points lt {} pt 6 ps 2.5 lw 2 notitle",
                             plots.empty() ? "" : ", ", k, lt,
                             gnuplot::quoted(fmt::format("start {}: {}", p.start, p.end)), k, lt);
    }
    if (!collisions.empty()) {
        script += "$collisions << EOD\n" + collisions + "EOD\n";
        plots += ", $collisions using 1:2 with points pt 2 ps 3 lw 3 lc rgb 'red' title 'collision'";
    }
    if (!avoided.empty()) {
        script += "$avoided << EOD\n" + avoided + "EOD\n";
        plots += ", $avoided using 1:2 with points pt 8 ps 1.2 lc rgb 'orange' title 'avoidance routine'";
    }
    return script + "plot " + plots + "\n";
}

std::string csv_of(const std::vector<Path>& paths) {
    std::string out = "start,reset_seed,step,x,y,heading,action,reward,event\n";
    for (const auto& p : paths)
        for (std::size_t s = 0; s < p.poses.size(); ++s) {
            const auto& pose = p.poses[s];
            const bool step = s > 0;
            const auto& info = step ? p.rollout.steps[s - 1].info : p.rollout.start_info;
            out += fmt::format("{},{},{},{},{},{},{},{},{}\n", p.start, p.reset_seed, s, pose.x, pose.y, pose.heading,
                               step ? std::to_string(p.rollout.steps[s - 1].action) : "",
                               step ? fmt::format("{}", p.rollout.steps[s - 1].reward) : "", event_of(info));
        }
    return out;
}

int trajectory(const TrajectoryArgs& args, const GlobalOptions& global) {
    PluginRegistry registry(global.plugin_path);
    const auto run = experiment::open_saved_run(args.dir, registry);
    const std::uint64_t seed = std::stoull(args.seed);
    const auto units = experiment::select_units(run, args.variant, seed);
    const experiment::Unit& unit = *units.front();
    const auto saved = experiment::load_unit_q(run, unit, registry);
    auto worlds = experiment::worlds_of(run.plan, *unit.variant);
    if (!args.conditions.empty()) {
        const auto extra = experiment::read_conditions_file(args.conditions, run.plan, registry);
        worlds.insert(worlds.end(), extra.begin(), extra.end());
    }
    const auto& world = experiment::find_world(worlds, args.condition);
    const std::vector<int> wanted = args.starts.empty() ? std::vector<int>{0} : args.starts;
    const auto seeds = experiment::test_starts(*std::max_element(wanted.begin(), wanted.end()) + 1, unit.seed);
    const auto env = registry.create_environment(world.environment.plugin, world.environment.params,
                                                 world.environment.params_at);
    const auto& learner = unit.variant->learner;
    std::vector<Path> paths;
    for (int k : wanted) {
        Path p;
        p.start = k;
        p.reset_seed = seeds[static_cast<std::size_t>(k)];
        p.rollout = rl::greedy_trajectory(*env, saved.q, p.reset_seed, learner.max_steps, learner.success_reward);
        const std::string where = "environment plugin '" + world.environment.plugin + "'";
        p.poses.push_back(pose_of(p.rollout.start_info, where));
        for (const auto& s : p.rollout.steps) p.poses.push_back(pose_of(s.info, where));
        p.end = end_text(p.rollout);
        std::cout << fmt::format("start {} (reset seed {}): {}{}\n", k, p.reset_seed, p.end,
                                 p.rollout.outcome.success ? " (success)" : "");
        paths.push_back(std::move(p));
    }
    const std::string suffix = args.condition == "training" ? "" : "-" + experiment::slug(args.condition);
    const fs::path out = args.out.empty() ? run.dir / fmt::format("trajectory-{}{}.png", unit.id(), suffix)
                                          : fs::path(args.out);
    const fs::path csv = args.csv.empty() ? fs::path(out).replace_extension(".csv") : fs::path(args.csv);
    gnuplot::terminal_for(out, 1, 1);  // a bad --out before anything is written
    write_file_atomically(csv, csv_of(paths));
    std::cout << csv.string() << "\n";
    const std::string title = fmt::format("{}: {}, seed {}\ngreedy policy of the saved Q in '{}'\n"
                                          "o: start, x: collision; gray: walls and obstacles, green: goal",
                                          run.plan.name, unit.variant->name, unit.seed, world.name);
    gnuplot::draw(gnuplot_script(paths, title, world.environment.plugin), out, 800, 900);
    std::cout << out.string() << "\n";
    return 0;
}

const CommandRegistration registration{"trajectory", [](CLI::App& app, const GlobalOptions& global) {
    auto* cmd = app.add_subcommand(
        "trajectory", "Draw the robot's path under the greedy policy of a saved Q (ebnn run --save-q) from test "
                      "starts of its run: map, start, poses, collisions, end (paper Fig. 10); PNG/SVG and CSV");
    auto args = std::make_shared<TrajectoryArgs>();
    cmd->add_option("run_dir", args->dir, "Run folder written by `ebnn run --save-q`")->required()->type_name("RUN_DIR");
    cmd->add_option("--variant", args->variant, "Variant (its name in the config)")->required()->type_name("NAME");
    cmd->add_option("--seed", args->seed, "Run seed")
        ->required()
        ->type_name("SEED")
        ->check(CLI::Validator(experiment::seed_text_error, "SEED", "seed"));
    cmd->add_option("--start", args->starts, "Test start to roll out from, 0-based among the run's (repeatable; "
                                             "default 0); several: one picture")
        ->type_name("K")
        ->check(CLI::Range(0, 999999));
    cmd->add_option("--condition", args->condition, "World: 'training' or a test condition's name")
        ->type_name("NAME")
        ->capture_default_str();
    cmd->add_option("--conditions", args->conditions,
                    "More test worlds to choose --condition from (schemas/conditions.schema.json)")
        ->type_name("FILE")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", args->out,
                    "Picture, .png or .svg (default: RUN_DIR/trajectory-<variant>-seed<S>[-<condition>].png)")
        ->type_name("FILE");
    cmd->add_option("--csv", args->csv, "Poses as CSV (default: the picture's name with .csv)")->type_name("FILE");
    return std::function<int()>([args, &global] { return trajectory(*args, global); });
}};

}  // namespace
}  // namespace ebnn::app

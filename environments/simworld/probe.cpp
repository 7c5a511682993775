// simworld-probe [episodes] [params.json]: success rate and mean episode
// length of the random and the heading-to-goal policy over seeds 0..N-1,
// loading the environment through the plugin registry like any experiment.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include "ebnn/json_schema.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "policies.hpp"
#include "simworld.hpp"

int main(int argc, char** argv) try {
    const int episodes = argc > 1 ? std::atoi(argv[1]) : 1000;
    const nlohmann::json raw = argc > 2 ? ebnn::load_json_file(argv[2]) : nlohmann::json::object();
    ebnn::PluginRegistry registry;
    const auto params = ebnn::simworld::Params::from_json(registry.resolve_params("simworld", raw));
    auto env = registry.create_environment("simworld", raw);
    const double clearance = params.obstacle_radius + params.robot_radius + 0.3;

    for (const std::string policy : {"random", "heading"}) {
        std::map<std::string, int> events;
        long success_steps = 0;
        for (int s = 0; s < episodes; ++s) {
            ebnn::Rng rng(ebnn::derive_seed(static_cast<std::uint64_t>(s), "probe-policy"));
            ebnn::Vector obs = env->reset(static_cast<std::uint64_t>(s));
            for (int t = 1;; ++t) {
                const int a = policy == "random"
                                  ? ebnn::simworld::random_policy(rng, env->action_count())
                                  : ebnn::simworld::heading_policy(obs, params.turn_angles,
                                                                   params.distance_scale, clearance);
                auto r = env->step(a);
                obs = r.observation;
                if (r.terminated || r.truncated) {
                    const std::string e = r.info.at("event");
                    ++events[e];
                    if (e == "goal") success_steps += t;
                    break;
                }
            }
        }
        const int goals = events["goal"];
        std::printf("%-8s episodes=%d goal=%d (%.1f%%) collision=%d timeout=%d mean_steps_to_goal=%.1f\n",
                    policy.c_str(), episodes, goals, 100.0 * goals / episodes, events["collision"],
                    events["timeout"], goals ? static_cast<double>(success_steps) / goals : 0.0);
    }
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "simworld-probe: %s\n", e.what());
    return 1;
}

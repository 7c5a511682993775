// xavier-probe [episodes] [params.json]: success rate and mean episode length
// of a random and a camera-servo policy over seeds 0..N-1.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include "ebnn/json_schema.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "policies.hpp"

int main(int argc, char** argv) try {
    const int episodes = argc > 1 ? std::atoi(argv[1]) : 1000;
    const nlohmann::json raw = argc > 2 ? ebnn::load_json_file(argv[2]) : nlohmann::json::object();
    ebnn::PluginRegistry registry;
    const auto params = ebnn::xavier::Params::from_json(registry.resolve_params("xavier", raw));
    auto env = registry.create_environment("xavier", raw);
    for (const std::string policy : {"random", "servo"}) {
        std::map<std::string, int> events;
        long goal_steps = 0, avoided = 0;
        for (int s = 0; s < episodes; ++s) {
            ebnn::Rng rng(ebnn::derive_seed(static_cast<std::uint64_t>(s), "probe-policy"));
            ebnn::Vector obs = env->reset(static_cast<std::uint64_t>(s));
            for (int t = 1;; ++t) {
                const int a = policy == "random" ? static_cast<int>(rng.below(static_cast<std::uint64_t>(env->action_count())))
                                                 : ebnn::xavier::servo_policy(obs, params);
                auto r = env->step(a);
                obs = r.observation;
                avoided += r.info.at("avoided").get<bool>() ? 1 : 0;
                if (r.terminated || r.truncated) {
                    const std::string e = r.info.at("event");
                    ++events[e];
                    if (e == "goal") goal_steps += t;
                    break;
                }
            }
        }
        const int goals = events["goal"];
        std::printf("%-7s episodes=%d goal=%d (%.1f%%) lost_marker=%d timeout=%d mean_steps_to_goal=%.1f "
                    "steps_with_avoidance=%ld\n",
                    policy.c_str(), episodes, goals, 100.0 * goals / episodes, events["lost_marker"],
                    events["timeout"], goals ? static_cast<double>(goal_steps) / goals : 0.0, avoided);
    }
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "xavier-probe: %s\n", e.what());
    return 1;
}

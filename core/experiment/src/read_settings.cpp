// Stage 2 of parse_experiment, continued: the learner, exploration, replay,
// arbitration and evaluation settings of a variant, from its merged blocks
// (schema-valid, defaults filled) into typed settings, with the checks no
// schema states.
#include <string>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"

namespace ebnn::experiment::stages {

using nlohmann::json;

namespace {

rl::ExplorationSettings exploration_settings(const json& b) {
    using Policy = rl::ExplorationSettings::Policy;
    const auto policy = b.at("policy").get<std::string>();
    rl::ExplorationSettings s;
    s.policy = policy == "boltzmann" ? Policy::boltzmann : policy == "greedy" ? Policy::greedy : Policy::epsilon_greedy;
    s.epsilon = b.at("epsilon").get<double>();
    s.epsilon_decay = b.at("epsilon_decay").get<double>();
    s.epsilon_min = b.at("epsilon_min").get<double>();
    s.temperature = b.at("temperature").get<double>();
    s.temperature_decay = b.at("temperature_decay").get<double>();
    s.temperature_min = b.at("temperature_min").get<double>();
    return s;
}

ArbitrationSettings arbitration_settings(const json& b) {
    using Policy = ArbitrationSettings::Policy;
    const auto policy = b.at("policy").get<std::string>();
    ArbitrationSettings s;
    s.policy = policy == "static"      ? Policy::static_alpha
               : policy == "induction" ? Policy::induction
               : policy == "oracle"    ? Policy::oracle
                                       : Policy::lob_star;
    s.delta_max = b.at("delta_max").get<double>();
    s.alpha = b.at("alpha").get<double>();
    s.slope_error_max = b.at("slope_error_max").get<double>();
    return s;
}

rl::LearnerSettings learner_settings(const MergedVariant& v) {
    const json& l = v.config.at("learner");
    rl::LearnerSettings s;
    s.td.gamma = l.at("gamma").get<double>();
    s.td.lambda = l.at("lambda").get<double>();
    s.max_steps = checked_count<int>(l.at("max_steps"), v.at("learner", "max_steps"));
    s.exploration = exploration_settings(l.at("exploration"));
    s.replay.delta_mode = l.at("delta") == "chain" ? rl::DeltaMode::chain : rl::DeltaMode::step;
    s.replay.slope_clip = l.at("slope_clip").get<double>();
    s.success_reward = l.at("success_reward").get<double>();
    s.q_min = l.at("q_bounds").at(0).get<double>();
    s.q_max = l.at("q_bounds").at(1).get<double>();
    if (!(s.q_min < s.q_max))
        throw ConfigError(v.at("learner", "q_bounds") + ": expected [lo, hi] with lo < hi, got " +
                          l["q_bounds"].dump());
    return s;
}

}  // namespace

void read_settings(VariantPlan& plan, const MergedVariant& v) {
    plan.arbitration = arbitration_settings(v.config.at("arbitration"));
    plan.arbitration_at = v.at("arbitration");
    make_arbitration(plan.arbitration, plan.arbitration_at);  // its range checks
    plan.learner = learner_settings(v);
    plan.q_scale = v.config.at("learner").at("q_scale").get<double>();
    plan.episodes = checked_count<int>(v.config.at("learner").at("episodes"), v.at("learner", "episodes"));
    plan.evaluation.test_starts =
        checked_count<int>(v.config.at("evaluation").at("test_starts"), v.at("evaluation", "test_starts"));
}

}  // namespace ebnn::experiment::stages

#pragma once
// Small, fast settings for the cup tests (the tutorial's cup.json is larger).
#include <nlohmann/json.hpp>

#include "cup/config.hpp"

namespace ebnn::cup::test {

inline nlohmann::json small_net(nlohmann::json hidden, const char* activation, double lr, int epochs) {
    return {{"approximator", "mlp"},
            {"params",
             {{"hidden", hidden}, {"hidden_activation", activation}, {"output_activation", "sigmoid"},
              {"optimizer", "adam"}, {"learning_rate", lr}, {"batch_size", 32}, {"epochs", epochs},
              {"validation_fraction", 0}, {"scale_inputs", false}, {"scale_outputs", false}}}};
}

inline nlohmann::json small_config() {
    return {{"seed", 7},
            {"output_dir", "unused"},
            {"data", {{"positive_fraction", 0.5}, {"test_examples", 400}}},
            {"domain_theory",
             {{"network", small_net({16}, "tanh", 0.01, 300)}, {"strong_examples", 300}, {"weak_examples", 6}}},
            {"target", {{"network", small_net({8}, "sigmoid", 0.05, 400)}}},
            {"experiment",
             {{"n_values", {4, 8}},
              {"repeats", 6},
              {"scenarios",
               {{{"name", "strong-lob"}, {"theory", "strong"}, {"arbitration", {{"policy", "lob*"}, {"delta_max", 0.1}}}},
                {{"name", "weak-lob"}, {"theory", "weak"}, {"arbitration", {{"policy", "lob*"}, {"delta_max", 0.1}}}}}}}}};
}

inline CupConfig parse(const nlohmann::json& j) { return parse_config(j, EBNN_CUP_SOURCE_DIR, "test config"); }

}  // namespace ebnn::cup::test

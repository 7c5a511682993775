#pragma once
// The neural domain theory of paper Fig. 3: one network per Horn clause
// head, trained from generated data, composed into the explanation chain
//   is_cup(x) = f3(f1(x), f2(x)) = sequence({parallel({f1, f2}), f3}),
// which explains an example as an ebl domain theory (ebnn/explanation.hpp),
// in the same words as the action models of the robot tasks (ebnn/rl).
#include <cstdint>
#include <memory>

#include "cup/config.hpp"
#include "ebnn/approximator.hpp"
#include "ebnn/chain.hpp"
#include "ebnn/explanation.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::cup {

struct NeuralDomainTheory {
    std::shared_ptr<Approximator> f1;  ///< features (10) -> is_liftable
    std::shared_ptr<Approximator> f2;  ///< features (10) -> holds_liquid
    std::shared_ptr<Approximator> f3;  ///< (is_liftable, holds_liquid) -> is_cup
    ModelPtr chain;                    ///< features (10) -> is_cup, via f1, f2, f3

    /// The chain as the domain theory that explains (and analyzes) examples.
    ModelDomainTheory domain_theory() const { return ModelDomainTheory(chain); }
};

/// Trains f1, f2, f3 on `examples` objects each (seeded streams "f1-data",
/// "f2-data", "f3-data", "f1-init", ... of `seed`), drawn with
/// spec.positive_fraction of positives for each net's own concept. f3 learns
/// from the true intermediate concepts, as if from earlier, separate experience.
NeuralDomainTheory train_domain_theory(PluginRegistry& registry, const DomainTheorySpec& spec, std::size_t examples,
                                       std::uint64_t seed, const std::string& context);

}  // namespace ebnn::cup

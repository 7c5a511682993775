#pragma once
// The neural domain theory of paper Fig. 3: one network per Horn clause
// head, trained from generated data, composed into the explanation chain
//   is_cup(x) = f3(f1(x), f2(x)) = sequence({parallel({f1, f2}), f3}),
// which explains an example as an ebl domain theory (ebnn/explanation.hpp),
// in the same words as the action models of the robot tasks (ebnn/rl).
#include <cstdint>
#include <memory>

#include "cup/config.hpp"
#include "cup/features.hpp"
#include "cup/horn.hpp"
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

/// What the three networks learn: is_liftable (f1), holds_liquid (f2) and
/// is_cup of those two (f3).
struct TheoryConcepts {
    Concept is_liftable, holds_liquid, is_cup;
};

/// The true concepts of Fig. 1(b).
TheoryConcepts true_concepts();

/// The concepts a rule file defines: a head holds for an object when the
/// rules prove it from the object's features (Prover). So networks trained
/// on them learn the same defect symbolic EBL reasons with (a missing rule,
/// a wrong one). Throws ConfigError naming `context` when a head is true of
/// every object or of none (no data of both classes could be drawn).
TheoryConcepts rule_concepts(std::shared_ptr<const HornTheory> rules, const std::string& context);

/// Trains f1, f2, f3 on `examples` objects each (seeded streams "f1-data",
/// "f2-data", "f3-data", "f1-init", ... of `seed`), drawn with
/// spec.positive_fraction of positives for each net's own concept. f3 learns
/// from the intermediate concepts, as if from earlier, separate experience.
NeuralDomainTheory train_domain_theory(PluginRegistry& registry, const DomainTheorySpec& spec, std::size_t examples,
                                       std::uint64_t seed, const std::string& context,
                                       const TheoryConcepts& concepts = true_concepts());

}  // namespace ebnn::cup

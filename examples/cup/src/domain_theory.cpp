#include "cup/domain_theory.hpp"

#include <functional>

#include "cup/ebl.hpp"
#include "cup/features.hpp"
#include "ebnn/error.hpp"
#include "ebnn/random.hpp"

namespace ebnn::cup {

namespace {

std::shared_ptr<Approximator> train_net(PluginRegistry& registry, const DomainTheorySpec& spec_in,
                                        const std::string& name, std::size_t examples, std::uint64_t seed,
                                        const std::string& context,
                                        const std::function<Vector(const CupObject&)>& input, const Concept& label) {
    const NetSpec& net = spec_in.network;
    CupGenerator generator(derive_seed(seed, name + "-data"), spec_in.positive_fraction, label);
    const auto objects = generator.draw(examples);
    TrainingSet data;
    const Index dim = input(objects.front()).size();
    data.inputs.resize(dim, static_cast<Index>(examples));
    data.targets.resize(1, static_cast<Index>(examples));
    for (std::size_t i = 0; i < examples; ++i) {
        data.inputs.col(static_cast<Index>(i)) = input(objects[i]);
        data.targets(0, static_cast<Index>(i)) = encode(label(objects[i]));
    }
    ApproximatorSpec spec{dim, 1, net.params, derive_seed(seed, name + "-init")};
    auto model = registry.create_approximator(net.approximator, spec, context + ": " + name);
    model->fit(data);
    return model;
}

}  // namespace

TheoryConcepts true_concepts() { return {is_liftable, holds_liquid, is_cup}; }

TheoryConcepts rule_concepts(std::shared_ptr<const HornTheory> rules, const std::string& context) {
    const auto proves = [rules](const char* head) {
        return [rules, head](const CupObject& o) {
            const auto f = facts(o);
            return explain(*rules, head, f) != nullptr;
        };
    };
    TheoryConcepts c{proves("is_liftable"), proves("holds_liquid"), proves("is_cup")};
    // The generator draws each class by rejection: both must occur.
    CupGenerator uniform(0, std::nullopt);
    const auto objects = uniform.draw(2000);
    for (const auto& [name, concept_] : {std::pair<const char*, const Concept*>{"is_liftable", &c.is_liftable},
                                         {"holds_liquid", &c.holds_liquid}, {"is_cup", &c.is_cup}}) {
        std::size_t yes = 0;
        for (const auto& o : objects) yes += (*concept_)(o) ? 1 : 0;
        if (yes == 0 || yes == objects.size())
            throw ConfigError(context + ": the rules make '" + name + "' " + (yes ? "true of every" : "true of no") +
                              " object, so no network can be trained on it");
    }
    return c;
}

NeuralDomainTheory train_domain_theory(PluginRegistry& registry, const DomainTheorySpec& net, std::size_t examples,
                                       std::uint64_t seed, const std::string& context,
                                       const TheoryConcepts& concepts) {
    NeuralDomainTheory t;
    const auto features = [](const CupObject& o) { return encode(o); };
    const auto intermediate = [&concepts](const CupObject& o) {
        Vector z(2);
        z << encode(concepts.is_liftable(o)), encode(concepts.holds_liquid(o));
        return z;
    };
    t.f1 = train_net(registry, net, "f1", examples, seed, context, features, concepts.is_liftable);
    t.f2 = train_net(registry, net, "f2", examples, seed, context, features, concepts.holds_liquid);
    t.f3 = train_net(registry, net, "f3", examples, seed, context, intermediate, concepts.is_cup);
    t.chain = sequence({parallel({t.f1, t.f2}), t.f3});
    return t;
}

}  // namespace ebnn::cup

#include "cup/domain_theory.hpp"

#include <functional>

#include "cup/features.hpp"
#include "ebnn/random.hpp"

namespace ebnn::cup {

namespace {

std::shared_ptr<Approximator> train_net(PluginRegistry& registry, const DomainTheorySpec& spec_in,
                                        const std::string& name, std::size_t examples, std::uint64_t seed,
                                        const std::string& context,
                                        const std::function<Vector(const CupObject&)>& input, Concept label) {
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

NeuralDomainTheory train_domain_theory(PluginRegistry& registry, const DomainTheorySpec& net, std::size_t examples,
                                       std::uint64_t seed, const std::string& context) {
    NeuralDomainTheory t;
    const auto features = [](const CupObject& o) { return encode(o); };
    const auto intermediate = [](const CupObject& o) {
        Vector z(2);
        z << encode(is_liftable(o)), encode(holds_liquid(o));
        return z;
    };
    t.f1 = train_net(registry, net, "f1", examples, seed, context, features, is_liftable);
    t.f2 = train_net(registry, net, "f2", examples, seed, context, features, holds_liquid);
    t.f3 = train_net(registry, net, "f3", examples, seed, context, intermediate, is_cup);
    t.chain = sequence({parallel({t.f1, t.f2}), t.f3});
    return t;
}

}  // namespace ebnn::cup

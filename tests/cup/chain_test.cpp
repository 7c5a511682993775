// The neural domain theory: chain rule through sequence/parallel, and what
// the explanation's slopes say about relevant and irrelevant features.
#include <catch2/catch.hpp>

#include "cup/domain_theory.hpp"
#include "cup/experiment.hpp"
#include "cup/features.hpp"
#include "cup_test_support.hpp"
#include "ebnn/finite_difference.hpp"
#include "ebnn/random.hpp"

using namespace ebnn;
using namespace ebnn::cup;

namespace {
const NeuralDomainTheory& strong_theory(PluginRegistry& registry) {
    static const NeuralDomainTheory t = [&] {
        const auto c = test::parse(test::small_config());
        return train_domain_theory(registry, c.domain_theory, c.strong_examples, 11, "test");
    }();
    return t;
}
}  // namespace

TEST_CASE("the chain's slopes equal finite differences of the chain, and the chain rule") {
    PluginRegistry registry;
    const auto& t = strong_theory(registry);
    REQUIRE(t.chain->input_dim() == kInputCount);
    REQUIRE(t.chain->output_dim() == 1);
    Rng rng(5);
    std::vector<Vector> points;
    for (const auto& e : figure1_examples()) points.push_back(encode(e.object));
    for (int k = 0; k < 4; ++k) {  // off the corners too
        Vector x(kInputCount);
        for (Index j = 0; j < kInputCount; ++j) x[j] = rng.uniform(0.0, 1.0);
        points.push_back(x);
    }
    for (const auto& x : points) {
        Matrix J(1, kInputCount);
        t.chain->jacobian(x, J);
        CHECK(relative_error(J, numerical_jacobian(*t.chain, x)) < 1e-6);
        // d f3(f1, f2)/dx = df3/dz * [df1/dx; df2/dx]
        Vector z(2), v(1);
        t.f1->predict_one(x, v);
        z[0] = v[0];
        t.f2->predict_one(x, v);
        z[1] = v[0];
        Matrix j1(1, kInputCount), j2(1, kInputCount), j3(1, 2);
        t.f1->jacobian(x, j1);
        t.f2->jacobian(x, j2);
        t.f3->jacobian(z, j3);
        const Matrix by_hand = j3(0, 0) * j1 + j3(0, 1) * j2;
        CHECK(relative_error(J, by_hand) < 1e-9);
        Vector y(1);
        t.chain->predict_one(x, y);
        t.f3->predict_one(z, v);
        CHECK(y[0] == Approx(v[0]).margin(1e-12));
    }
}

TEST_CASE("a well-trained theory explains Fig. 1(a) and ignores color and is_expensive") {
    PluginRegistry registry;
    const auto& t = strong_theory(registry);
    const auto ex = figure1_examples();
    const ModelDomainTheory theory(t.chain);
    for (const auto& e : ex) {
        const Vector x = encode(e.object);
        const Explanation expl = theory.explain(x, Vector::Constant(1, encode(e.is_cup)));
        CHECK(expl.delta < 0.1);
        if (!e.is_cup) continue;
        // Positive examples: relevant features of the proof matter, the rest not.
        const Matrix analysis = theory.slope(x);
        const auto slope = [&](const char* name) {
            for (Index j = 0; j < kInputCount; ++j)
                if (input_names()[static_cast<std::size_t>(j)] == name) return std::abs(analysis(0, j));
            FAIL(name);
            return 0.0;
        };
        const double irrelevant = std::max({slope("color_red"), slope("color_green"), slope("is_expensive")});
        INFO("irrelevant " << irrelevant << ", open_vessel " << slope("open_vessel") << ", flat_bottom " << slope("flat_bottom"));
        CHECK(irrelevant < 0.05);
        CHECK(slope("open_vessel") > 4 * irrelevant);
        CHECK(slope("flat_bottom") > 4 * irrelevant);
    }
}

TEST_CASE("EBNN's analysis step: slopes from the explanation, alpha by LOB* from its error") {
    PluginRegistry registry;
    const auto& t = strong_theory(registry);
    CupGenerator generator(3, 0.5);
    TrainingSet data = values_only(generator.draw(6));
    data.targets(0, 0) = encode(!decode(data.targets(0, 0)));  // a label the theory disagrees with
    const ModelDomainTheory theory(t.chain);
    const LobStar lob(0.1);
    const double mean_alpha = add_explanation_slopes(data, theory, lob);
    REQUIRE(data.has_slopes());
    double sum = 0.0;
    for (Index i = 0; i < data.size(); ++i) {
        Vector y(1);
        t.chain->predict_one(data.inputs.col(i), y);
        const double delta = std::abs(y[0] - data.targets(0, i));
        CHECK(data.slope_weights[i] == Approx(std::max(0.0, 1.0 - delta / 0.1)));
        Matrix J(1, kInputCount);
        t.chain->jacobian(data.inputs.col(i), J);
        CHECK(relative_error(data.slope(i), J) < 1e-12);
        sum += data.slope_weights[i];
    }
    CHECK(data.slope_weights[0] == 0.0);  // the explanation erred by ~0.6
    CHECK(mean_alpha == Approx(sum / 6));
}

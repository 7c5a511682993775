// The slope oracle in the learner (rl/true_slopes.hpp, OracleArbitration):
// in a world whose true dynamics are the action models themselves (a perfect
// domain theory) the true target slopes equal the extracted ones, so the
// oracle sets alpha = 1 for every example; with a wrong theory it does not;
// and observing the slopes does not change what is learned.
#include <catch2/catch.hpp>

#include <memory>
#include <vector>

#include "ebnn/error.hpp"
#include "ebnn/oracle_arbitration.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/learner.hpp"
#include "test_models.hpp"

using namespace ebnn;

namespace {

constexpr double kOraclePayoffScale = 2.0;
constexpr int kEpisodeLength = 4;

std::vector<std::shared_ptr<const DifferentiableModel>> sine_models(double perturbation) {
    Matrix A0(3, 2), A1(3, 2);
    A0 << 0.9, 0.2, -0.3, 0.8, 0.5, -0.4;
    A1 << 0.7, -0.5, 0.4, 1.1, -0.6, 0.3;
    A0(0, 1) += perturbation;
    A1(1, 0) -= perturbation;
    Vector c0(3), c1(3);
    c0 << 0.1, -0.2, 0.05;
    c1 << -0.1, 0.3, -0.05;
    return {std::make_shared<test::SineLayer>(A0, c0), std::make_shared<test::SineLayer>(A1, c1)};
}

/// s' = f_a^sens(s); the kEpisodeLength-th step terminates with the pay-off
/// payoff_scale * f_a^pay-off(s). The observation is the state (tangent = I).
/// `derivatives` false: the same world without the optional interface.
class ModelWorld : public Environment, public DifferentiableEnvironment {
public:
    explicit ModelWorld(std::shared_ptr<const rl::ActionModels> truth) : truth_(std::move(truth)) {}
    Index observation_dim() const override { return 2; }
    int action_count() const override { return 2; }
    Vector reset(std::uint64_t seed) override {
        s_ = Vector(2);
        s_ << 0.3 + 0.05 * static_cast<double>(seed % 7), -0.6 + 0.03 * static_cast<double>(seed % 5);
        steps_ = 0;
        return s_;
    }
    StepResult step(int action) override {
        const Vector out = truth_->model(action).predict(s_);
        StepResult r;
        r.terminated = ++steps_ == kEpisodeLength;
        r.reward = r.terminated ? kOraclePayoffScale * out[2] : 0.0;
        s_ = out.head(2);
        r.observation = s_;
        return r;
    }
    TransitionDerivatives transition_derivatives(int action) const override {
        const Matrix J = truth_->model(action).jacobian_at(s_);
        TransitionDerivatives d;
        d.next_observation = J.topRows(2);
        d.reward = steps_ + 1 == kEpisodeLength ? Vector(kOraclePayoffScale * J.row(2).transpose()) : Vector::Zero(2);
        d.tangent = Matrix::Identity(2, 2);
        return d;
    }

private:
    std::shared_ptr<const rl::ActionModels> truth_;
    Vector s_;
    int steps_ = 0;
};

class WorldWithoutDerivatives : public Environment {
public:
    explicit WorldWithoutDerivatives(std::shared_ptr<const rl::ActionModels> truth) : world_(std::move(truth)) {}
    Index observation_dim() const override { return 2; }
    int action_count() const override { return 2; }
    Vector reset(std::uint64_t seed) override { return world_.reset(seed); }
    StepResult step(int action) override { return world_.step(action); }

private:
    ModelWorld world_;
};

std::shared_ptr<const rl::ActionModels> models(double perturbation) {
    return std::make_shared<rl::ActionModels>(sine_models(perturbation), 2, kOraclePayoffScale);
}

rl::QFunction nearest_q() {
    static PluginRegistry registry;
    std::vector<std::shared_ptr<Approximator>> q;
    for (std::uint64_t a = 0; a < 2; ++a) q.push_back(registry.create_approximator("nearest", {2, 1, {}, a}));
    return rl::QFunction(std::move(q), 1.0);
}

/// The records of `episodes` explore + replay rounds.
std::vector<rl::SlopeRecord> learn(Environment& world, std::shared_ptr<const rl::ActionModels> theory,
                                   const ArbitrationPolicy& arbitration, int episodes, Matrix* q_after = nullptr,
                                   bool observe = true) {
    rl::Learner learner(world, nearest_q(), std::move(theory), arbitration, {}, 7);
    std::vector<rl::SlopeRecord> records;
    if (observe) learner.observe_slopes([&](const rl::SlopeRecord& r) { records.push_back(r); }, 1);
    for (int e = 0; e < episodes; ++e) {
        learner.explore(static_cast<std::uint64_t>(e));
        learner.replay();
    }
    if (q_after) {
        Matrix S(2, 3);
        S << 0.3, 0.5, -0.2, -0.6, 0.1, 0.4;
        q_after->resize(2, 3);
        learner.q().values(S, *q_after);
    }
    return records;
}

}  // namespace

TEST_CASE("the oracle policy with a perfect domain theory reduces to alpha = 1") {
    const auto truth = models(0.0);
    ModelWorld world(truth);
    const OracleArbitration oracle(0.1);
    const auto records = learn(world, truth, oracle, 4);
    REQUIRE(records.size() == std::size_t{kEpisodeLength} * (1 + 2 + 3 + 4));  // every example of every replay
    double largest_slope = 0.0;
    for (const auto& r : records) {
        CHECK(r.slope_error < 1e-12);
        CHECK(r.alpha == Approx(1.0));
        CHECK((r.extracted - r.truth).norm() < 1e-12);
        largest_slope = std::max(largest_slope, r.truth.norm());
    }
    CHECK(largest_slope > 1e-2);  // not vacuous: Q has slopes once fitted, and pay-offs have
}

TEST_CASE("the oracle policy with a wrong domain theory lowers alpha where the slope is wrong") {
    const auto truth = models(0.0);
    ModelWorld world(truth);
    const OracleArbitration oracle(0.1);
    const auto records = learn(world, models(0.8), oracle, 4);
    int lowered = 0;
    for (const auto& r : records) {
        CHECK(r.slope_error == Approx((r.extracted - r.truth).norm()).margin(1e-12));
        CHECK(r.alpha == Approx(std::max(0.0, 1.0 - r.slope_error / 0.1)));
        lowered += r.alpha < 0.99 ? 1 : 0;
    }
    CHECK(lowered > 0);
}

TEST_CASE("observing the slopes does not change what LOB* learns") {
    const auto truth = models(0.0);
    const LobStar lob(0.5);
    Matrix with, without;
    ModelWorld a(truth), b(truth);
    const auto records = learn(a, models(0.3), lob, 4, &with, true);
    learn(b, models(0.3), lob, 4, &without, false);
    CHECK(!records.empty());
    CHECK(with == without);
}

TEST_CASE("the oracle and slope diagnostics refuse an environment without true derivatives") {
    const auto truth = models(0.0);
    WorldWithoutDerivatives world(truth);
    const OracleArbitration oracle(0.1);
    CHECK_THROWS_AS(rl::Learner(world, nearest_q(), truth, oracle, {}, 7), ConfigError);
    const LobStar lob(0.5);
    rl::Learner learner(world, nearest_q(), truth, lob, {}, 7);
    CHECK_THROWS_AS(learner.observe_slopes([](const rl::SlopeRecord&) {}, 1), ConfigError);
}

#include "optimizer.hpp"

#include <cmath>

namespace ebnn::mlp {
namespace {

/// v <- momentum v - lr g;  theta <- theta + v.
class SgdMomentum final : public Optimizer {
public:
    SgdMomentum(const OptimizerOptions& o, Index n) : o_(o), velocity_(Vector::Zero(n)) {}
    void step(Vector& theta, const Vector& grad) override {
        velocity_ = o_.momentum * velocity_ - o_.learning_rate * grad;
        theta += velocity_;
    }
    void reset() override { velocity_.setZero(); }
    Index size() const override { return velocity_.size(); }

private:
    OptimizerOptions o_;
    Vector velocity_;
};

/// Kingma & Ba (2015), with bias-corrected moments.
class Adam final : public Optimizer {
public:
    Adam(const OptimizerOptions& o, Index n) : o_(o), m_(Vector::Zero(n)), v_(Vector::Zero(n)) {}
    void step(Vector& theta, const Vector& grad) override {
        ++t_;
        m_ = o_.beta1 * m_ + (1.0 - o_.beta1) * grad;
        v_ = o_.beta2 * v_ + (1.0 - o_.beta2) * grad.cwiseAbs2();
        const double c1 = 1.0 - std::pow(o_.beta1, static_cast<double>(t_));
        const double c2 = 1.0 - std::pow(o_.beta2, static_cast<double>(t_));
        const double lr = o_.learning_rate * std::sqrt(c2) / c1;
        theta.array() -= lr * m_.array() / (v_.array().sqrt() + o_.epsilon * std::sqrt(c2));
    }
    void reset() override {
        m_.setZero();
        v_.setZero();
        t_ = 0;
    }
    Index size() const override { return m_.size(); }

private:
    OptimizerOptions o_;
    Vector m_, v_;
    long t_ = 0;
};

}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const OptimizerOptions& options, Index size) {
    if (options.kind == OptimizerOptions::Kind::sgd) return std::make_unique<SgdMomentum>(options, size);
    return std::make_unique<Adam>(options, size);
}

}  // namespace ebnn::mlp

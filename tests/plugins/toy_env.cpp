// A one-dimensional corridor: action 1 moves right, 0 left; +100 at x >= 3.
#include "ebnn/plugin.hpp"

namespace {

class Corridor final : public ebnn::Environment {
public:
    ebnn::Index observation_dim() const override { return 1; }
    int action_count() const override { return 2; }
    ebnn::Vector reset(std::uint64_t seed) override {
        x_ = static_cast<double>(seed % 3);
        return ebnn::Vector::Constant(1, x_);
    }
    ebnn::StepResult step(int action) override {
        x_ += action == 1 ? 1.0 : -1.0;
        ebnn::StepResult r;
        r.observation = ebnn::Vector::Constant(1, x_);
        r.terminated = x_ >= 3.0;
        r.reward = r.terminated ? 100.0 : 0.0;
        r.info = {{"x", x_}};
        return r;
    }

private:
    double x_ = 0.0;
};

std::unique_ptr<ebnn::Environment> create(const nlohmann::json&) { return std::make_unique<Corridor>(); }

}  // namespace

EBNN_ENVIRONMENT_PLUGIN("toy-env", "1.0", "corridor (tests only)",
                        R"({"type":"object","additionalProperties":false,"properties":{}})", create)

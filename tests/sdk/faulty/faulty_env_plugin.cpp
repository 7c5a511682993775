// A test plugin for the environment checker: a correct one-dimensional
// corridor with one switchable defect per contract clause. Each defect must
// make its check fail. Position x in [0, length]; actions 0 left, 1 stay,
// 2 right (one unit); the goal at x >= length - 0.5 (+1), the wall at x <= 0
// (-1); truncated at max_steps.
#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <ebnn/error.hpp>
#include <ebnn/plugin.hpp>
#include <ebnn/random.hpp>
#include <ebnn_plugin_schema.hpp>

namespace {

using namespace ebnn;

class Corridor final : public Environment {
public:
    explicit Corridor(const nlohmann::json& params)
        : defect_(params.at("defect").get<std::string>()), length_(params.at("length").get<double>()),
          max_steps_(params.at("max_steps").get<int>()) {}

    Index observation_dim() const override { return 2; }
    int action_count() const override { return defect_ == "no_actions" ? 0 : 3; }

    Vector reset(std::uint64_t seed) override {
        Rng rng(seed);
        x_ = defect_ == "reset_ignores_seed" ? 2.0 : rng.uniform(1.0, 0.5 * length_);
        if (defect_ == "reset_nondeterministic") x_ += 1e-9 * static_cast<double>(++resets_);
        steps_ = 0;
        done_ = false;
        return observe();
    }
    Info reset_info() const override { return {{"x", x_}}; }

    StepResult step(int action) override {
        if (done_) {
            if (defect_ == "step_after_end") throw std::out_of_range("corridor: episode over");
            throw Error("sdk-faulty-env: step() after the end of an episode; call reset() first");
        }
        if (action < 0 || action >= 3) {
            if (defect_ != "accepts_bad_action") throw DimensionError("sdk-faulty-env: no action " + std::to_string(action));
            action = std::clamp(action, 0, 2);
        }
        x_ += static_cast<double>(action - 1);
        ++steps_;
        StepResult r;
        r.reward = -0.01;
        if (x_ >= length_ - 0.5) r.reward = 1.0, r.terminated = true;
        else if (x_ <= 0.0) r.reward = -1.0, r.terminated = true;
        if (steps_ >= max_steps_ && !r.terminated && defect_ != "ignores_cap") r.truncated = true;
        if (r.terminated && defect_ == "both_flags") r.truncated = true;
        done_ = r.terminated || r.truncated;
        if (defect_ == "thread_race") {
            // The observation goes through scratch shared by every object,
            // written here and read back at the end of the step: two
            // corridors stepping in two threads read each other's position.
            // (Relaxed atomics: the same lost updates as a plain static
            // buffer, without undefined behaviour, so sanitizer builds can
            // run this test.)
            shared_[0].store(x_ / length_, std::memory_order_relaxed);
            shared_[1].store(1.0 - x_ / length_, std::memory_order_relaxed);
        }
        r.observation = observe();
        if (defect_ == "observation_size") r.observation.conservativeResize(3), r.observation[2] = 0.0;
        if (defect_ == "observation_nan" && steps_ == 2) r.observation[1] = std::numeric_limits<double>::quiet_NaN();
        r.info = {{"x", x_}};
        if (defect_ == "thread_race")
            r.observation << shared_[0].load(std::memory_order_relaxed), shared_[1].load(std::memory_order_relaxed);
        return r;
    }

private:
    Vector observe() const {
        Vector o(2);
        o << x_ / length_, 1.0 - x_ / length_;
        return o;
    }

    std::string defect_;
    double length_;
    int max_steps_;
    double x_ = 0.0;
    int steps_ = 0;
    bool done_ = true;
    static inline std::atomic<double> shared_[2] = {};
    static inline std::atomic<long> resets_{0};
};

std::unique_ptr<Environment> make(const nlohmann::json& params) { return std::make_unique<Corridor>(params); }

}  // namespace

EBNN_ENVIRONMENT_PLUGIN(SDK_TEST_PLUGIN_NAME, "1.0", "environment-checker test corridor with switchable defects",
                        ebnn_plugin_schema::text, make)

#pragma once
// The units of an experiment on the threads of one process (the default
// UnitScheduler): `threads` workers take the next unit as they finish one,
// so long and short units balance out.
#include "ebnn/experiment/scheduler.hpp"

namespace ebnn::experiment {

class ThreadScheduler final : public UnitScheduler {
public:
    /// `threads` < 1 counts as 1.
    explicit ThreadScheduler(int threads) : threads_(threads < 1 ? 1 : threads) {}

    void run(const std::vector<std::size_t>& units, const std::function<void(std::size_t)>& run_unit) override;
    bool leader() const override { return true; }
    void barrier() override {}
    int processes() const override { return 1; }

    int threads() const { return threads_; }

private:
    int threads_;
};

}  // namespace ebnn::experiment

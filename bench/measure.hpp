#pragma once
// Timing of one benchmark cell: warm up, then take samples of `reps` calls
// each until the cell's time budget is spent, and report the median time per
// example. The default clock is the process's CPU time, so that other jobs on
// a shared machine do not count (preemption does not advance it); the median
// shrugs off what remains (cache pollution, frequency changes).
#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

namespace ebnn::bench {

enum class Clock { cpu, wall };

/// Seconds on `clock` since an arbitrary origin.
inline double now(Clock clock) {
    timespec ts{};
    clock_gettime(clock == Clock::cpu ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Budget {
    double seconds = 0.2;  ///< measured time per cell (warm-up not included)
    int samples = 15;      ///< aimed-at number of samples in that time
    int min_samples = 5;   ///< taken even when that overruns the budget
    Clock clock = Clock::cpu;
};

struct Measurement {
    double median_ns = 0.0;  ///< per example
    double min_ns = 0.0;     ///< per example, the fastest sample
    int samples = 0;
    long calls = 0;          ///< timed calls of `run`
    double seconds = 0.0;    ///< timed seconds on the budget's clock
};

/// Times `run`, one call of which processes `examples` examples.
template <class F>
Measurement measure(F&& run, long examples, const Budget& budget) {
    const auto clock = [&] { return now(budget.clock); };

    // Warm-up (caches, lazily sized thread_local scratch, branch predictors),
    // which also tells how long one call takes.
    long warm = 0;
    const double w0 = clock();
    do {
        run();
        ++warm;
    } while (warm < 2 || clock() - w0 < 0.1 * budget.seconds);
    const double per_call = (clock() - w0) / static_cast<double>(warm);
    const long reps = std::max(
        1L, std::lround(budget.seconds / std::max(1, budget.samples) / std::max(per_call, 1e-9)));

    Measurement m;
    std::vector<double> ns;
    const double t0 = clock();
    while (static_cast<int>(ns.size()) < budget.min_samples || clock() - t0 < budget.seconds) {
        const double s = clock();
        for (long r = 0; r < reps; ++r) run();
        const double dt = clock() - s;
        ns.push_back(dt * 1e9 / static_cast<double>(reps * examples));
        m.calls += reps;
    }
    m.seconds = clock() - t0;
    m.samples = static_cast<int>(ns.size());
    std::sort(ns.begin(), ns.end());
    const std::size_t h = ns.size() / 2;
    m.median_ns = ns.size() % 2 ? ns[h] : 0.5 * (ns[h - 1] + ns[h]);
    m.min_ns = ns.front();
    return m;
}

}  // namespace ebnn::bench

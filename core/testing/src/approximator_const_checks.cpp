// The approximator checks of the const methods under load: no heap
// allocation after warm-up, and many threads on one object.
#include "approximator_checks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "ebnn/heap_counter.hpp"

namespace ebnn::conformance {

std::string check_no_allocation(const Approximator& model, const Problem& problem) {
    const HeapAllocationCounter count = heap_allocation_counter();
    if (!count)
        return "not measured: this program counts no heap allocations "
               "(`ebnn check-plugin` does; see ebnn/heap_counter.hpp)";
    const Matrix &probes = problem.probes, &cotangents = problem.cotangents, &batch = problem.batch;
    // The methods of the learner's inner loops, with caller-sized outputs
    // as it passes them; the first calls may grow a per-thread scratch
    // buffer, the later ones may not allocate. (jacobian() is not one of
    // them: its default, rows by VJP, allocates its two vectors.)
    Matrix Y(problem.out, batch.cols());
    Vector y(problem.out), g(problem.in);
    const std::vector<std::pair<const char*, std::function<void(Index)>>> methods = {
        {"predict_batch", [&](Index) { model.predict_batch(batch, Y); }},
        {"predict_one", [&](Index p) { model.predict_one(probes.col(p), y); }},
        {"vjp", [&](Index p) { model.vjp(probes.col(p), cotangents.col(p), g); }},
        {"predict_and_vjp", [&](Index p) { model.predict_and_vjp(probes.col(p), cotangents.col(p), y, g); }},
    };
    std::string allocating;
    constexpr int kRepeats = 5;
    for (const auto& [name, call] : methods) {
        for (Index p = 0; p < probes.cols(); ++p) call(p);  // warm-up
        const std::uint64_t before = count().calls;
        for (int r = 0; r < kRepeats; ++r)
            for (Index p = 0; p < probes.cols(); ++p) call(p);
        const std::uint64_t made = count().calls - before;
        if (made > 0)
            allocating += fmt::format("{}{} ({} allocations in {} calls)", allocating.empty() ? "" : ", ", name,
                                      made, kRepeats * probes.cols());
    }
    require(allocating.empty(), "allocates on the heap after warm-up: " + allocating);
    return fmt::format("{} calls of each after warm-up: no heap allocation", kRepeats * probes.cols());
}

namespace {

/// The const methods the thread-safety check races, each called on a probe
/// into caller-owned outputs and compared bitwise with a reference call.
class ConstMethodCalls {
public:
    static constexpr int kMethods = 5;

    struct Outputs {
        Vector y, g, y2, g2;
        Matrix J, Y;
    };

    ConstMethodCalls(const Approximator& model, const Problem& problem) : model_(model), problem_(problem) {}

    Outputs sized() const {
        const Index in = problem_.in, out = problem_.out;
        return Outputs{Vector(out), Vector(in),       Vector(out),
                       Vector(in),  Matrix(out, in), Matrix(out, problem_.batch.cols())};
    }
    static const char* name(int k) {
        static const char* const names[kMethods] = {"predict_one", "vjp", "predict_and_vjp", "jacobian",
                                                    "predict_batch"};
        return names[k];
    }
    /// Method k on probe p into r.
    void call(int k, Index p, Outputs& r) const {
        const auto x = problem_.probes.col(p);
        const auto v = problem_.cotangents.col(p);
        switch (k) {
            case 0: model_.predict_one(x, r.y); break;
            case 1: model_.vjp(x, v, r.g); break;
            case 2: model_.predict_and_vjp(x, v, r.y2, r.g2); break;
            case 3: model_.jacobian(x, r.J); break;
            default: model_.predict_batch(problem_.batch, r.Y); break;
        }
    }
    /// true if method k wrote into r what it wrote into `want`.
    static bool matches(int k, const Outputs& r, const Outputs& want) {
        switch (k) {
            case 0: return identical(r.y, want.y);
            case 1: return identical(r.g, want.g);
            case 2: return identical(r.y2, want.y2) && identical(r.g2, want.g2);
            case 3: return identical(r.J, want.J);
            default: return identical(r.Y, want.Y);
        }
    }
    /// Every method on every probe, one thread: what the racing calls must give.
    std::vector<Outputs> reference() const {
        std::vector<Outputs> outputs;
        for (Index p = 0; p < problem_.probes.cols(); ++p) {
            outputs.push_back(sized());
            for (int k = 0; k < kMethods; ++k) call(k, p, outputs.back());
        }
        return outputs;
    }

private:
    const Approximator& model_;
    const Problem& problem_;
};

}  // namespace

std::string check_thread_safety(const Approximator& model, const Problem& problem, const ConformanceOptions& options) {
    // Every const method on one shared object from many threads at once,
    // each call compared with the single-threaded result. A race in
    // shared scratch memory shows as a wrong result only when another
    // thread writes the scratch between one call's write and its read,
    // so the threads call with different arguments (each walks the
    // probes from its own offset), every method in turn (a thread
    // preempted inside one is overtaken by others calling it), more
    // threads than cores (preemption inside a method is what exposes a
    // race on a loaded machine), for a minimum time. The first wrong
    // result stops them.
    using Calls = ConstMethodCalls;
    const Calls methods(model, problem);
    const std::vector<Calls::Outputs> reference = methods.reference();
    const Index probes = problem.probes.cols();

    const int threads = std::max(2, options.threads);
    // What exposes a race is a call overtaken by another thread's call of
    // the same object (concurrently, or while it was preempted): run at
    // least race_seconds and until enough calls were overtaken, which on
    // a loaded machine takes longer (at most 20 x race_seconds).
    constexpr long kMinOvertaken = 20000;
    std::atomic<long> calls{0}, completed{0}, overtaken{0};
    const auto now = std::chrono::steady_clock::now();
    const auto until = now + std::chrono::duration<double>(options.race_seconds);
    const auto hard_until = now + std::chrono::duration<double>(20 * options.race_seconds);
    ThreadRace race;
    const std::string failure = race.run(threads, [&](int t) {
        Calls::Outputs r = methods.sized();
        long made = 0;
        for (long round = 0; !race.stopped(); ++round) {
            const auto time = std::chrono::steady_clock::now();
            if (time >= hard_until || (time >= until && overtaken.load() >= kMinOvertaken)) break;
            long overtaken_here = 0;
            for (Index q = 0; q < probes; ++q) {
                const Index p = (q + t + round) % probes;
                for (int k = 0; k < Calls::kMethods; ++k) {
                    const long before = completed.load(std::memory_order_relaxed);
                    methods.call(k, p, r);
                    overtaken_here += completed.fetch_add(1, std::memory_order_relaxed) != before;
                    ++made;
                    if (!Calls::matches(k, r, reference[static_cast<std::size_t>(p)]))
                        race.fail(fmt::format("{} at probe {} on thread {} differs from the single-threaded result",
                                              Calls::name(k), p, t));
                }
            }
            overtaken += overtaken_here;
        }
        calls += made;
    });
    require(failure.empty(), fmt::format("{} ({} threads, {} calls, {} overtaken by another thread's)", failure,
                                         threads, calls.load(), overtaken.load()));
    return fmt::format("{} threads, {} calls of the const methods on one object, {} overtaken by another "
                       "thread's: identical",
                       threads, calls.load(), overtaken.load());
}

}  // namespace ebnn::conformance

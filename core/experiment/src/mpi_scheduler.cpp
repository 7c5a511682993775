// MpiScheduler (see ebnn/experiment/mpi_scheduler.hpp). On every rank, the
// thread that calls run() is the only one that calls MPI: it asks rank 0
// for a unit whenever one of the rank's worker threads is idle and hands
// it over. Rank 0's calling thread hands out the units, to its own workers
// directly and to the other ranks by message, in the order of `units`.
//
// Messages (text, MPI_CHAR), to rank 0: "want" (one idle thread), "fail
// <failure>" (a unit failed here), "done" (this rank's threads have ended);
// to the other ranks: "unit <index>" or "stop" (one per "want"), then
// "end ok" or "end <failure>" once every rank is done.
#include "ebnn/experiment/mpi_scheduler.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "ebnn/exit_codes.hpp"
#include "mpi_runtime.hpp"

namespace ebnn::experiment {

namespace {

std::atomic<bool> failure_shared{false};

constexpr int kTagToLeader = 7101;
constexpr int kTagToRank = 7102;
/// How long the calling thread sleeps between looks for messages when
/// nothing happens on its own rank: short next to any unit.
constexpr auto kPoll = std::chrono::milliseconds(1);

/// The first failure of a run, as every rank learns it.
struct Failure {
    int rank = -1;  ///< -1: none
    int exit_code = kExitSuccess;
    std::string message;

    bool happened() const { return rank >= 0; }
    std::string encode() const { return fmt::format("{} {}\n{}", rank, exit_code, message); }
    static Failure decode(const std::string& text) {
        Failure f;
        std::istringstream in(text);
        in >> f.rank >> f.exit_code;
        in.ignore(1);  // the newline
        std::getline(in, f.message, '\0');
        return f;
    }
};

/// The exit code ebnn::run_reporting_errors gives `error`, and its message.
Failure describe(const std::exception_ptr& error, int rank) {
    try {
        std::rethrow_exception(error);
    } catch (const FailedOnAnotherRank& e) {
        return {rank, e.exit_code, e.what()};
    } catch (const Error& e) {
        return {rank, kExitUserError, e.what()};
    } catch (const std::filesystem::filesystem_error& e) {
        return {rank, kExitUserError, e.what()};
    } catch (const std::exception& e) {
        return {rank, kExitInternalError, e.what()};
    } catch (...) {
        return {rank, kExitInternalError, "unknown exception"};
    }
}

/// This rank's worker threads and what they share with the calling thread.
class Workers {
public:
    Workers(int threads, const std::function<void(std::size_t)>& run_unit) : alive_(threads) {
        for (int t = 0; t < threads; ++t) threads_.emplace_back([this, &run_unit] { work(run_unit); });
    }
    ~Workers() { join(); }
    Workers(const Workers&) = delete;
    Workers& operator=(const Workers&) = delete;

    void join() {
        for (auto& t : threads_)
            if (t.joinable()) t.join();
    }

    /// What the calling thread sees of its rank, at one moment.
    struct State {
        int wanting = 0;  ///< idle threads that no unit is waiting for
        int alive = 0;    ///< threads that have not ended
        std::exception_ptr error;
        bool stopped = false;
    };
    State state() {
        std::lock_guard lock(mutex_);
        return {idle_ - static_cast<int>(ready_.size()), alive_, error_, stop_};
    }

    void give(std::size_t unit) {
        std::lock_guard lock(mutex_);
        if (stop_) return;
        ready_.push_back(unit);
        wake_workers_.notify_one();
    }

    /// No more units: each thread ends once the ones it was given are done.
    void stop() {
        std::lock_guard lock(mutex_);
        stop_ = true;
        wake_workers_.notify_all();
    }

    /// Sleeps until a thread of this rank changes something, at most `pause`.
    void wait(std::chrono::milliseconds pause) {
        std::unique_lock lock(mutex_);
        wake_caller_.wait_for(lock, pause, [&] { return events_ != seen_; });
        seen_ = events_;
    }

private:
    void work(const std::function<void(std::size_t)>& run_unit) {
        std::unique_lock lock(mutex_);
        for (;;) {
            ++idle_;
            changed();
            wake_workers_.wait(lock, [&] { return !ready_.empty() || stop_; });
            --idle_;
            if (ready_.empty()) break;
            const std::size_t unit = ready_.front();
            ready_.pop_front();
            lock.unlock();
            try {
                run_unit(unit);
                lock.lock();
            } catch (...) {
                lock.lock();
                if (!error_) error_ = std::current_exception();
                stop_ = true;  // this rank takes no further unit
                ready_.clear();
                wake_workers_.notify_all();
            }
        }
        --alive_;
        changed();
    }
    void changed() {
        ++events_;
        wake_caller_.notify_one();
    }

    std::mutex mutex_;
    std::condition_variable wake_workers_, wake_caller_;
    std::deque<std::size_t> ready_;
    int idle_ = 0;
    int alive_;
    bool stop_ = false;
    std::exception_ptr error_;
    unsigned long events_ = 0, seen_ = 0;
    std::vector<std::thread> threads_;
};

class MpiScheduler final : public UnitScheduler {
public:
    explicit MpiScheduler(int threads) : threads_(threads < 1 ? 1 : threads), rank_(mpi::rank()), size_(mpi::size()) {}

    void run(const std::vector<std::size_t>& units, const std::function<void(std::size_t)>& run_unit) override {
        Workers workers(threads_, run_unit);
        Failure failure;
        try {
            failure = leader() ? hand_out(units, workers) : ask_for_units(workers);
        } catch (...) {
            // MPI itself failed: nothing can tell the other ranks any more.
            workers.stop();
            workers.join();
            throw;
        }
        workers.join();
        if (!failure.happened()) return;
        failure_shared = true;
        if (const auto own = workers.state().error) rethrow_naming_rank(own);
        throw FailedOnAnotherRank(fmt::format("rank {} of {}: {}", failure.rank, size_, failure.message),
                                  failure.exit_code);
    }

    bool leader() const override { return rank_ == 0; }

    void barrier() override {
        MPI_Request request;
        mpi::check(MPI_Ibarrier(MPI_COMM_WORLD, &request), "MPI_Ibarrier");
        mpi::wait(request);
    }

    int processes() const override { return size_; }

private:
    /// Rank 0: every unit to the first idle thread of any rank; returns
    /// when every rank's threads have ended, after telling them the outcome.
    Failure hand_out(const std::vector<std::size_t>& units, Workers& workers) {
        Failure failure;
        std::size_t next = 0;
        int done = 0;
        bool stopped = false;
        for (;;) {
            const auto local = workers.state();
            if (local.error && !failure.happened()) failure = describe(local.error, rank_);
            for (int i = 0; i < local.wanting && !failure.happened() && next < units.size(); ++i)
                workers.give(units[next++]);
            if ((failure.happened() || next == units.size()) && !stopped) {
                workers.stop();
                stopped = true;
            }
            std::string message;
            int from = 0;
            while (mpi::try_receive(MPI_ANY_SOURCE, kTagToLeader, message, from)) {
                if (message == "want") {
                    const bool give = !failure.happened() && next < units.size();
                    mpi::send(give ? fmt::format("unit {}", units[next++]) : std::string("stop"), from, kTagToRank);
                } else if (message == "done") {
                    ++done;
                } else if (message.rfind("fail ", 0) == 0 && !failure.happened()) {
                    failure = Failure::decode(message.substr(5));
                }
            }
            if (local.alive == 0 && done == size_ - 1) break;
            workers.wait(kPoll);
        }
        const std::string end = "end " + (failure.happened() ? failure.encode() : std::string("ok"));
        for (int r = 1; r < size_; ++r) mpi::send(end, r, kTagToRank);
        return failure;
    }

    /// The other ranks: a unit from rank 0 for every idle thread, until it
    /// says stop; returns the outcome rank 0 sends once all are done.
    Failure ask_for_units(Workers& workers) {
        int asked = 0;  // "want"s not answered yet
        bool no_more = false, reported = false;
        for (;;) {
            const auto local = workers.state();
            if (local.error && !reported) {
                mpi::send("fail " + describe(local.error, rank_).encode(), 0, kTagToLeader);
                reported = true;
            }
            for (int i = asked; i < local.wanting && !local.stopped && !no_more; ++i, ++asked)
                mpi::send("want", 0, kTagToLeader);
            std::string message;
            int from = 0;
            while (asked > 0 && mpi::try_receive(0, kTagToRank, message, from)) {
                --asked;
                if (message == "stop")
                    no_more = true;
                else
                    workers.give(std::stoull(message.substr(5)));
            }
            if (no_more && asked == 0) workers.stop();
            if (local.alive == 0 && asked == 0) break;
            workers.wait(kPoll);
        }
        mpi::send("done", 0, kTagToLeader);
        std::string end;
        int from = 0;
        for (auto pause = std::chrono::microseconds(50); !mpi::try_receive(0, kTagToRank, end, from);
             pause = std::min(pause * 2, std::chrono::microseconds(5000)))
            std::this_thread::sleep_for(pause);
        return end == "end ok" ? Failure{} : Failure::decode(end.substr(4));
    }

    int threads_;
    int rank_;
    int size_;
};

}  // namespace

std::unique_ptr<UnitScheduler> make_mpi_scheduler(int threads) {
    mpi::start();
    return std::make_unique<MpiScheduler>(threads);
}

std::string mpi_rank_prefix() {
    if (!mpi::running() || mpi::size() < 2) return "";
    return fmt::format("rank {} of {}: ", mpi::rank(), mpi::size());
}

void rethrow_naming_rank(const std::exception_ptr& error) {
    const std::string prefix = mpi_rank_prefix();
    if (prefix.empty()) std::rethrow_exception(error);
    try {
        std::rethrow_exception(error);
    } catch (const Error& e) {
        rethrow_with_prefix(e, prefix);
    } catch (const std::filesystem::filesystem_error& e) {
        throw Error(prefix + e.what());  // a path the user chose, as run_reporting_errors has it
    } catch (const std::exception& e) {
        throw std::runtime_error(prefix + e.what());
    } catch (...) {
        throw std::runtime_error(prefix + "unknown exception");
    }
}

bool failure_reached_every_rank() { return failure_shared; }

void abort_mpi_job(int exit_code) {
    if (mpi::running()) MPI_Abort(MPI_COMM_WORLD, exit_code);
}

}  // namespace ebnn::experiment

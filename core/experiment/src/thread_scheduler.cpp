#include "ebnn/experiment/thread_scheduler.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace ebnn::experiment {

void ThreadScheduler::run(const std::vector<std::size_t>& units, const std::function<void(std::size_t)>& run_unit) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex mutex;
    auto worker = [&] {
        for (std::size_t i; !failed && (i = next++) < units.size();) {
            try {
                run_unit(units[i]);
            } catch (...) {
                std::lock_guard lock(mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    const int workers = std::max(1, std::min<int>(threads_, static_cast<int>(units.size())));
    for (int t = 1; t < workers; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace ebnn::experiment

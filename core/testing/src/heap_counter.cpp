#include "ebnn/heap_counter.hpp"

#include <atomic>

namespace ebnn {
namespace {
std::atomic<HeapAllocationCounter> registered{nullptr};
}

void set_heap_allocation_counter(HeapAllocationCounter counter) noexcept { registered.store(counter); }

HeapAllocationCounter heap_allocation_counter() noexcept { return registered.load(); }

}  // namespace ebnn

#pragma once
// Counting heap allocations, for the conformance check that a model's hot
// paths allocate nothing. Only a program can count them (it must replace
// malloc, or hook a sanitizer's allocator), so the counting code is part of
// the program, not of this library: the `ebnn` program and the test
// executables that run the conformance checks link ebnn::heap_counter_hook,
// which registers its counter here at start-up. A library or program
// without it counts nothing, and the check says it could not measure.
#include <cstdint>

namespace ebnn {

/// Heap allocations made so far by the calling thread (malloc, calloc,
/// realloc, aligned allocations; operator new goes through malloc): calls
/// and bytes requested.
struct HeapAllocations {
    std::uint64_t calls = 0;
    std::uint64_t bytes = 0;
};
using HeapAllocationCounter = HeapAllocations (*)() noexcept;

void set_heap_allocation_counter(HeapAllocationCounter counter) noexcept;
/// The registered counter, or nullptr if this program counts nothing.
HeapAllocationCounter heap_allocation_counter() noexcept;

}  // namespace ebnn

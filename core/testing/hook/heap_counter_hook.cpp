// Counts this program's heap allocations per thread, for the conformance
// check "no allocation in const methods" (see ebnn/heap_counter.hpp).
//
// Without a sanitizer, the program replaces the malloc family and forwards
// to glibc's own entry points; a plugin's allocations (its operator new and
// Eigen's aligned_malloc both end in malloc) bind to these definitions too,
// because the program comes first in the global symbol scope. Under ASan,
// TSan or MSan the sanitizer owns malloc, so the count comes from its
// allocator hooks instead. The cost is one thread-local increment per call.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "ebnn/heap_counter.hpp"

namespace {

// Constant-initialised and trivially destructible: no TLS guard or
// constructor runs inside malloc.
constinit thread_local ebnn::HeapAllocations allocations;

ebnn::HeapAllocations allocations_on_this_thread() noexcept { return allocations; }

void count(std::size_t bytes) noexcept {
    ++allocations.calls;
    allocations.bytes += bytes;
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define EBNN_SANITIZED_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define EBNN_SANITIZED_MALLOC 1
#endif
#endif

#if defined(EBNN_SANITIZED_MALLOC)
#if __has_include(<sanitizer/allocator_interface.h>)
#include <sanitizer/allocator_interface.h>
#else
// GCC 12 ships the sanitizer runtimes' hook but not this header (clang does).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
void on_malloc(const volatile void*, std::size_t n) { count(n); }
void on_free(const volatile void*) {}
[[maybe_unused]] const bool registered = [] {
    __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
    ebnn::set_heap_allocation_counter(allocations_on_this_thread);
    return true;
}();
}  // namespace

#elif defined(__GLIBC__)

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
    count(n);
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
    count(n * size);
    return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
    count(n);
    return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
    count(n);
    return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
    void* p = memalign(alignment, n);
    if (!p) return 12;  // ENOMEM
    *out = p;
    return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace {
[[maybe_unused]] const bool registered = (ebnn::set_heap_allocation_counter(allocations_on_this_thread), true);
}

#endif

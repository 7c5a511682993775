#pragma once
// The benchmarks' main(): run, and turn an exception into a message and exit
// status 1 instead of std::terminate.
#include <cstdio>
#include <exception>

namespace ebnn::bench {

inline int guarded_main(const char* program, int (*run)(int, char**), int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", program, e.what());
        return 1;
    }
}

}  // namespace ebnn::bench

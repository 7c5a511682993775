# Sanitizer and fuzzer builds, for every target of the build (core, plugins,
# examples, tests), so that a host and the plugins it dlopen()s are compiled
# alike:
#   -DEBNN_SANITIZE=address,undefined   ASan + UBSan (UBSan errors are fatal)
#   -DEBNN_SANITIZE=thread              TSan (GCC: see below)
#   -DEBNN_BUILD_FUZZERS=ON             libFuzzer targets in tests/fuzz (clang
#                                       only); adds coverage instrumentation to
#                                       every target so the fuzzers see the code
#                                       of core and of the plugins they load
# .ci/sanitize and .ci/fuzz are the jobs that use them.

set(EBNN_SANITIZE "" CACHE STRING
  "Comma-separated -fsanitize= list for every target, e.g. 'address,undefined' or 'thread' (empty: none)")
option(EBNN_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(EBNN_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "EBNN_BUILD_FUZZERS needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} found: the fuzzers are skipped")
  set(EBNN_BUILD_FUZZERS OFF CACHE BOOL "" FORCE)
endif()

if(EBNN_SANITIZE)
  string(REPLACE "," ";" ebnn_sanitizers "${EBNN_SANITIZE}")
  if("thread" IN_LIST ebnn_sanitizers AND ("address" IN_LIST ebnn_sanitizers OR "leak" IN_LIST ebnn_sanitizers))
    message(FATAL_ERROR "EBNN_SANITIZE: 'thread' cannot be combined with 'address' or 'leak'")
  endif()
  set(ebnn_sanitize_flags "-fsanitize=${EBNN_SANITIZE}" -fno-omit-frame-pointer)
  if("undefined" IN_LIST ebnn_sanitizers)
    # Halt at the first report: a test that triggers UB fails instead of
    # printing a warning nobody reads.
    list(APPEND ebnn_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND "thread" IN_LIST ebnn_sanitizers)
    # The shared runtime below is what plugins need, and clang 14's shared
    # TSan runtime crashes every program at start-up (its __cxa_atexit
    # interceptor runs before the runtime is initialised). GCC's works.
    message(FATAL_ERROR "EBNN_SANITIZE=thread: use GCC (-DCMAKE_CXX_COMPILER=g++); clang's shared TSan runtime does not start")
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # One shared sanitizer runtime for the host and every plugin. Clang links
    # a static runtime into executables only, which leaves the plugins'
    # __asan_*/__tsan_* references undefined, and plugins are linked with
    # --no-undefined (GCC links its shared runtime everywhere by default).
    list(APPEND ebnn_sanitize_flags -shared-libsan)
    if("address" IN_LIST ebnn_sanitizers)
      set(ebnn_runtime_name asan)  # ASan's runtime includes UBSan's
    else()
      set(ebnn_runtime_name ubsan_standalone)
    endif()
    execute_process(COMMAND "${CMAKE_CXX_COMPILER}" -print-file-name=libclang_rt.${ebnn_runtime_name}-${CMAKE_SYSTEM_PROCESSOR}.so
                    OUTPUT_VARIABLE ebnn_sanitizer_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT EXISTS "${ebnn_sanitizer_runtime}")
      message(FATAL_ERROR "EBNN_SANITIZE: clang's ${ebnn_runtime_name} runtime is not installed (Debian: libclang-rt-<version>-dev)")
    endif()
    get_filename_component(ebnn_sanitizer_runtime_dir "${ebnn_sanitizer_runtime}" DIRECTORY)
    # The runtime first on every link line, so it is the first library loaded
    # (ASan refuses to start otherwise; libFuzzer's link puts libstdc++
    # ahead of it), and an rpath to it: it is not on the loader's path.
    add_link_options("${ebnn_sanitizer_runtime}" "-Wl,-rpath,${ebnn_sanitizer_runtime_dir}")
  endif()
  add_compile_options(${ebnn_sanitize_flags})
  add_link_options(${ebnn_sanitize_flags})
  message(STATUS "ebnn: sanitizers ${EBNN_SANITIZE} (${CMAKE_CXX_COMPILER_ID})")
endif()

if(EBNN_BUILD_FUZZERS)
  # Coverage counters and comparison tracing in every library; only the fuzz
  # executables link libFuzzer itself (-fsanitize=fuzzer, tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()

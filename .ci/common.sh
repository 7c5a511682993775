# shellcheck shell=bash disable=SC2034 # variables for the scripts that source this
# Sourced by the CI scripts: package installation and the sanitizer builds.
# Run as root on Debian 12 (or with sudo available).

# What every build needs (.ci/setup); Open MPI for distributed runs (docs/cluster.md).
base_packages=(g++ cmake ninja-build pkg-config libeigen3-dev libnanoflann-dev libboost-dev libboost-filesystem-dev
               nlohmann-json3-dev catch2 libcli11-dev libvalijson-dev libfmt-dev libbenchmark-dev
               gnuplot-nox openmpi-bin libopenmpi-dev)
# The sanitizer and fuzz jobs: clang, its runtimes (ASan, UBSan, TSan,
# libFuzzer: only recommended by clang-14, so named here) and llvm-symbolizer
# (llvm-14) for stacks with file and line.
clang_packages=(clang-14 libclang-rt-14-dev llvm-14)
clang_cxx=clang++-14
symbolizer=/usr/lib/llvm-14/bin/llvm-symbolizer

# install_missing PACKAGE...: apt-get install only those not installed yet.
install_missing() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]})) || return 0
  echo "setup: installing ${missing[*]}"
  local sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# configure_sanitized DIR SANITIZERS COMPILER DEBUG_INFO [CMAKE_ARG...]: a Debug
# build with -O1 (plain -O0 makes the learning tests several times slower
# under the sanitizers), debug info DEBUG_INFO, and the sanitizers for every
# target (cmake/Sanitizers.cmake), configured once.
configure_sanitized() {
  local dir=$1 sanitize=$2 cxx=$3 debug_info=$4
  shift 4
  [ ! -f "$dir/CMakeCache.txt" ] || return 0
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 $debug_info" \
        -DCMAKE_CXX_COMPILER="$cxx" -DEBNN_SANITIZE="$sanitize" -DEBNN_BUILD_BENCHMARKS=OFF "$@"
}

# The ASan + UBSan build, shared by .ci/sanitize (the test suite) and
# .ci/fuzz (the fuzzers are built in it).
asan_build_dir=${ASAN_BUILD_DIR:-build-asan}
tsan_build_dir=${TSAN_BUILD_DIR:-build-tsan}
# Debug info: line tables only (clang -gline-tables-only, gcc -g1), all a
# sanitizer report needs for file:line:column stacks, inlined frames
# included; full -g costs build time and has no reader in CI.
# clang: the fuzzers need it, and it compiles this code about twice as fast as gcc.
configure_asan() { configure_sanitized "$asan_build_dir" address,undefined "$clang_cxx" -gline-tables-only -DEBNN_BUILD_FUZZERS=ON; }
# The TSan build, with GCC: clang 14's shared TSan runtime, which dlopen'ed
# plugins need, crashes at start-up (cmake/Sanitizers.cmake).
configure_tsan() { configure_sanitized "$tsan_build_dir" thread g++ -g1; }

# Sanitizer run-time options (kept if already set): stop at the first
# report, with a symbolized stack; leak checks at exit (LSan, part of ASan).
export_sanitizer_options() {
  export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:strict_string_checks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
  export ASAN_SYMBOLIZER_PATH=$symbolizer TSAN_SYMBOLIZER_PATH=$symbolizer
}

JOBS=${JOBS:-$(nproc)}

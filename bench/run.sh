#!/usr/bin/env bash
# EBNN's mlp plugin vs PyTorch on the paper's network sizes, in one run.
#
#   bash bench/run.sh [--quick] [--build-dir DIR] [--out FILE] [--filter TEXT]
#                     [--clock cpu|wall] [--dtype float64|float32] [--seconds S]
#
# Builds ebnn-bench (Release) in DIR (default: build/) if needed, runs it and
# bench/torch_peer.py (Debian's /usr/bin/python3 with python3-torch, installed
# with apt-get when missing and run as root), and prints one table with the
# ratio EBNN time / PyTorch time per cell; the table is also written as CSV to
# FILE (default: DIR/bench-results.csv).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo/build"
out=""
quick=()
common=()
torch_only=()
usage() { sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=(--quick); shift ;;
    --build-dir) build=$(realpath -m "$2"); shift 2 ;;
    --out) out=$(realpath -m "$2"); shift 2 ;;
    --filter|--clock|--seconds) common+=("$1" "$2"); shift 2 ;;
    --dtype) torch_only+=("$1" "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
out=${out:-"$build/bench-results.csv"}
py=/usr/bin/python3

# PyTorch first: no point building for minutes if the peer cannot run.
if [[ ! -x $py ]] || ! "$py" -c 'import torch' 2>/dev/null; then
  if [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null; then
    echo "run.sh: installing python3-torch with apt-get" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y python3-torch >&2 ||
      { apt-get update >&2 && DEBIAN_FRONTEND=noninteractive apt-get install -y python3-torch >&2; }
  else
    echo "run.sh: $py cannot import torch; install Debian's python3-torch (as root: apt-get install python3-torch)" >&2
    exit 1
  fi
fi
torch_version=$("$py" -c 'import torch; print(torch.__version__)')

if [[ ! -f $build/CMakeCache.txt ]]; then
  gen=()
  command -v ninja >/dev/null && gen=(-G Ninja)
  cmake -S "$repo" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [[ $build_type != Release ]]; then
  echo "run.sh: warning: $build is a '$build_type' build, not Release; numbers will not be representative" >&2
fi
cmake --build "$build" --target ebnn-bench -j "${JOBS:-2}"

mkdir -p "$(dirname "$out")"
ebnn_csv="$build/bench-ebnn.csv"
torch_csv="$build/bench-torch.csv"
"$build/bin/ebnn-bench" "${quick[@]}" "${common[@]}" --csv "$ebnn_csv"
echo
"$py" "$repo/bench/torch_peer.py" "${quick[@]}" "${common[@]}" "${torch_only[@]}" --csv "$torch_csv"
echo
"$py" "$repo/bench/combine.py" --ebnn "$ebnn_csv" --torch "$torch_csv" --out "$out" \
  --note "EBNN: $(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt") $build_type, double; PyTorch $torch_version, 1 thread, ${torch_only[1]:-float64}"

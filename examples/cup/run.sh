#!/usr/bin/env bash
# The whole cup tutorial in one command: build ebnn-cup (and the mlp plugin it
# loads), then run symbolic EBL and EBNN vs backprop.
#   examples/cup/run.sh            full demo (examples/cup/cup.json)
#   examples/cup/run.sh --quick    a few seconds (examples/cup/cup-quick.json)
# Environment: BUILD_DIR (default: <repo>/build), OUTPUT (default: ./cup-results).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$repo/build}"
config="$here/cup.json"
output="${OUTPUT:-cup-results}"
if [[ "${1:-}" == "--quick" ]]; then
  config="$here/cup-quick.json"
  output="${OUTPUT:-cup-results-quick}"
fi
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2 --target ebnn-cup ebnn-mlp
exec "$build/bin/ebnn-cup" all --config "$config" --output "$output"

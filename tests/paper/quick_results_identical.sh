#!/usr/bin/env bash
# Behaviour guard: reruns examples/paper/reproduce.sh --quick with the given
# build and compares every result CSV with the committed ones in
# examples/paper/results/quick byte for byte. A refactor that claims to keep
# behaviour must pass this. Plots and RUN-INFO.txt (dates, timings) are not
# compared.
#   quick_results_identical.sh BUILD_DIR
set -euo pipefail
build=$(cd "${1:?usage: quick_results_identical.sh BUILD_DIR}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
expected=$repo/examples/paper/results/quick
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-quick.XXXXXX")
trap 'rm -rf "$work"' EXIT
# No plots: only the tables are compared (and gnuplot need not be installed).
if ! bash "$repo/examples/paper/reproduce.sh" --quick --no-plots --build "$build" \
        --runs "$work/runs" --results "$work/results" >"$work/log" 2>&1; then
    cat "$work/log" >&2
    echo "quick_results_identical: reproduce.sh --quick failed" >&2
    exit 1
fi
status=0 compared=0
for file in "$expected"/*.csv; do
    name=$(basename "$file")
    compared=$((compared + 1))
    if [[ ! -f $work/results/$name ]]; then
        echo "MISSING $name"; status=1
    elif ! cmp -s "$file" "$work/results/$name"; then
        echo "DIFF $name"; diff "$file" "$work/results/$name" | head -n 5; status=1
    fi
done
for file in "$work/results"/*.csv; do
    [[ -f $expected/$(basename "$file") ]] || { echo "NEW $(basename "$file") (not committed)"; status=1; }
done
(( compared > 0 )) || { echo "quick_results_identical: no committed CSVs in $expected" >&2; exit 1; }
(( status == 0 )) && echo "quick_results_identical: $compared result files byte-identical"
exit $status

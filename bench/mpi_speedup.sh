#!/usr/bin/env bash
# Speed-up of `ebnn run` on MPI ranks (docs/cluster.md), a benchmark, not a
# test: CONFIG (default: the shipped Fig. 15 sweep) run by one process with
# one thread, then by `mpiexec -n N` with one thread per rank for each N
# given (default: 2 4), each run with its own empty domain-theory cache, so
# that every run trains its domain theories. Prints the wall-clock seconds
# and speed-ups, and checks that each run's result files equal the
# one-process run's (all but the records of time, host and command line).
#   bash bench/mpi_speedup.sh BUILD_DIR [CONFIG [N...]]
# More ranks than cores needs Open MPI's --oversubscribe (added here).
set -euo pipefail
build=$(cd "${1:?usage: mpi_speedup.sh BUILD_DIR [CONFIG [N...]]}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
config=$(realpath "${2:-$repo/examples/paper/configs/fig15.json}")
shift $(($# > 1 ? 2 : 1))
ranks=("$@")
((${#ranks[@]})) || ranks=(2 4)
ebnn=$build/bin/ebnn
mpiexec=(mpiexec -n)
if mpiexec --version 2>/dev/null | grep -q 'Open MPI\|OpenRTE'; then
    mpiexec=(mpiexec --oversubscribe -n)
    if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
    export OMPI_MCA_btl_vader_single_copy_mechanism=${OMPI_MCA_btl_vader_single_copy_mechanism:-none}
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-mpi-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

# run NAME COMMAND...: the run folder $work/NAME/out (its cache beside it); prints the seconds.
run() {
    local name=$1 t0 t1
    shift
    mkdir -p "$work/$name"
    t0=$(date +%s.%N)
    "$@" run "$config" --out "$work/$name/out" --threads 1 -q >"$work/$name/log" 2>&1 ||
        { cat "$work/$name/log" >&2; echo "mpi_speedup: $name failed" >&2; exit 1; }
    t1=$(date +%s.%N)
    awk -v a="$t1" -v b="$t0" 'BEGIN { printf "%.2f", a - b }'
}

# The result files (as in tests/mpi/run_on_ranks.sh) of $work/$1/out equal
# those of $work/one/out, but for wall-clock seconds and the path of each
# run's own cache.
same_results() {
    local file status=0
    while IFS= read -r file; do
        cmp -s <(grep -v '"seconds": ' "$work/one/out/$file" | sed "s#$work/one/##g") \
               <(grep -v '"seconds": ' "$work/$1/out/$file" | sed "s#$work/$1/##g") ||
            { echo "  DIFF $file"; status=1; }
    done < <(cd "$work/one/out" && find . -type f ! -name '*.time.json' ! -name timings.csv ! -name status.json \
                                          ! -name provenance.json | sort)
    return $status
}

echo "mpi_speedup: $(basename "$config"), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
one=$(run one "$ebnn")
printf '  1 process   %8.1f s\n' "$one"
for n in "${ranks[@]}"; do
    seconds=$(run "ranks$n" "${mpiexec[@]}" "$n" "$ebnn")
    if same_results "ranks$n"; then same="results identical"; else same="RESULTS DIFFER"; fi
    printf '  %d ranks     %8.1f s   speed-up %.2f   %s\n' "$n" "$seconds" "$(awk -v a="$one" -v b="$seconds" 'BEGIN { print a / b }')" "$same"
done

#!/usr/bin/env bash
# Speed-up of `ebnn run` on MPI ranks (docs/cluster.md), a benchmark, not a
# test: CONFIG (default: the shipped Fig. 15 sweep) run by one process with
# one thread, then by `mpiexec -n N` with one thread per rank for each N
# given (default: 2 4), each run with its own empty domain-theory cache, so
# that every run trains its domain theories. Then, for each N, the machine's
# own limit: the seeds dealt into N parts, run as N independent one-thread
# processes at once (no MPI, each with its own cache).
#
# Per run it prints the wall-clock seconds, the speed-up over one process,
# and the units' own seconds summed (runs/*.time.json): that sum growing
# with N is the cores slowing each other down, not the scheduler. For the
# ranks, it checks that the result files equal the one-process run's (all
# but the records of time, host and command line).
#
#   bash bench/mpi_speedup.sh [--seeds S1,S2,...] BUILD_DIR [CONFIG [N...]]
#
# --seeds replaces the config's seeds. More ranks than cores needs Open
# MPI's --oversubscribe (added here).
set -euo pipefail
usage="usage: mpi_speedup.sh [--seeds S1,S2,...] BUILD_DIR [CONFIG [N...]]"
seeds=""
if [[ ${1:-} == --seeds ]]; then
    seeds=${2:?$usage}
    shift 2
fi
build=$(cd "${1:?$usage}" && pwd)
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
config=$(realpath "${2:-$repo/examples/paper/configs/fig15.json}")
shift $(($# > 1 ? 2 : 1))
ranks=("$@")
((${#ranks[@]})) || ranks=(2 4)
[[ -n $seeds ]] || seeds=$(python3 -c 'import json, sys; print(",".join(map(str, json.load(open(sys.argv[1]))["seeds"])))' "$config")
ebnn=$build/bin/ebnn
mpiexec=(mpiexec -n)
if mpiexec --version 2>/dev/null | grep -q 'Open MPI\|OpenRTE'; then
    mpiexec=(mpiexec --oversubscribe -n)
    if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
    export OMPI_MCA_btl_vader_single_copy_mechanism=${OMPI_MCA_btl_vader_single_copy_mechanism:-none}
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-mpi-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

seconds_since() { awk -v a="$(date +%s.%N)" -v b="$1" 'BEGIN { printf "%.2f", a - b }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

# unit_seconds DIR...: the units' own seconds (runs/*.time.json), summed over the run folders DIR.
unit_seconds() {
    python3 - "$@" <<'EOF'
import glob, json, os, sys
print(f"{sum(json.load(open(f))['seconds'] for d in sys.argv[1:] for f in glob.glob(os.path.join(d, 'runs', '*.time.json'))):.1f}")
EOF
}

# run NAME COMMAND...: the run folder $work/NAME/out (its cache beside it); prints the seconds.
run() {
    local name=$1 t0
    shift
    mkdir -p "$work/$name"
    t0=$(date +%s.%N)
    "$@" run "$config" --seeds "$seeds" --out "$work/$name/out" --threads 1 -q >"$work/$name/log" 2>&1 ||
        { cat "$work/$name/log" >&2; echo "mpi_speedup: $name failed" >&2; exit 1; }
    seconds_since "$t0"
}

# independent N: the seeds dealt into N parts (seed i to part i mod N), run
# as N processes at once; prints the seconds until the last one ends.
independent() {
    local n=$1 part t0 pids=() pid
    t0=$(date +%s.%N)
    for ((part = 0; part < n; part++)); do
        mkdir -p "$work/apart$n-$part"
        "$ebnn" run "$config" --seeds "$(tr , '\n' <<<"$seeds" | awk -v p="$part" -v n="$n" '(NR - 1) % n == p' | paste -sd,)" \
            --out "$work/apart$n-$part/out" --threads 1 -q >"$work/apart$n-$part/log" 2>&1 &
        pids+=($!)
    done
    for pid in "${pids[@]}"; do
        wait "$pid" || { echo "mpi_speedup: an independent process failed, see its log in $work" >&2; exit 1; }
    done
    seconds_since "$t0"
}

# same_results NAME: the result files (as in tests/mpi/run_on_ranks.sh) of
# $work/NAME/out equal those of $work/one/out, but for wall-clock seconds
# and the path of each run's own cache.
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

echo "mpi_speedup: $(basename "$config"), seeds $seeds, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '  %-26s %9s %9s %13s\n' run "wall s" speed-up "units' own s"
one=$(run one "$ebnn")
printf '  %-26s %9.1f %9s %13s\n' "1 process" "$one" "" "$(unit_seconds "$work/one/out")"
for n in "${ranks[@]}"; do
    seconds=$(run "ranks$n" "${mpiexec[@]}" "$n" "$ebnn")
    if same_results "ranks$n"; then same="results identical"; else same="RESULTS DIFFER"; fi
    printf '  %-26s %9.1f %9s %13s   %s\n' "$n ranks" "$seconds" "$(ratio "$one" "$seconds")" \
        "$(unit_seconds "$work/ranks$n/out")" "$same"
    apart=$(independent "$n")
    printf '  %-26s %9.1f %9s %13s\n' "$n independent processes" "$apart" "$(ratio "$one" "$apart")" \
        "$(unit_seconds "$work/apart$n"-*/out)"
done

#!/usr/bin/env bash
# The slope oracle (issue 14), one command per figure:
#
#   examples/oracle/run.sh fig13 [--build DIR] [--runs DIR] [--results DIR] [ebnn run options...]
#   examples/oracle/run.sh fig15 [--sizes "5 20 100 8192"] [same options]
#
# fig13: oracle-fig13.json (LOB* vs oracle vs induction, seeds 31-60) into
#        RUNS/oracle-fig13, then its summary, slope correlation and plot into RESULTS.
# fig15: oracle-fig15.json once per domain-theory size n (--set
#        domain_theory.examples_per_action=n) into RUNS/oracle-fig15-n<n>: each
#        run pairs LOB* with the oracle on the same seeds; then the tables
#        fig15-gap.csv (oracle - LOB* per size, from each summary.json) and
#        fig15-slope-correlation.csv (Spearman of delta and the slope error).
# Defaults: --build build, --runs runs, --results examples/oracle/results.
# Trained domain theories are cached in RUNS/domain-theory-cache.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
what=${1:?usage: run.sh fig13|fig15 [options]}
shift
build=build runs=runs results=$here/results sizes="5 20 100 8192"
extra=()
while (($#)); do
    case $1 in
        --build) build=$2; shift 2 ;;
        --runs) runs=$2; shift 2 ;;
        --results) results=$2; shift 2 ;;
        --sizes) sizes=$2; shift 2 ;;
        *) extra+=("$1"); shift ;;
    esac
done
ebnn=$build/bin/ebnn
mkdir -p "$runs" "$results"

case $what in
    fig13)
        out=$runs/oracle-fig13
        nice -n 10 "$ebnn" run "$here/oracle-fig13.json" --out "$out" --overwrite -q "${extra[@]}" | grep -v "^results: " | tee "$results/fig13-summary.txt"
        cp "$out/summary.csv" "$results/fig13-summary.csv"
        cp "$out/slope-correlation.csv" "$results/fig13-slope-correlation.csv"
        "$ebnn" plot "$out" --out "$results/fig13.png"
        "$ebnn" plot "$out" --metric alpha --out "$results/fig13-alpha.png"
        ;;
    fig15)
        : >"$results/fig15-summary.txt"
        first=1
        for n in $sizes; do
            out=$runs/oracle-fig15-n$n
            nice -n 10 "$ebnn" run "$here/oracle-fig15.json" --set "domain_theory.examples_per_action=$n" \
                --out "$out" --overwrite -q "${extra[@]}" | grep -v "^results: " | tee -a "$results/fig15-summary.txt"
            if ((first)); then
                head -n 1 "$out/summary.csv" | sed 's/^/examples_per_action,/' >"$results/fig15-summary.csv"
                head -n 1 "$out/slope-correlation.csv" | sed 's/^/examples_per_action,/' >"$results/fig15-slope-correlation.csv"
                first=0
            fi
            tail -n +2 "$out/summary.csv" | sed "s/^/$n,/" >>"$results/fig15-summary.csv"
            tail -n +2 "$out/slope-correlation.csv" | sed "s/^/$n,/" >>"$results/fig15-slope-correlation.csv"
            "$ebnn" plot "$out" --out "$results/fig15-n$n.png"
        done
        ;;
    *) echo "run.sh: unknown figure '$what' (fig13 or fig15)" >&2; exit 2 ;;
esac

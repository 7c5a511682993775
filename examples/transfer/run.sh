#!/usr/bin/env bash
# Domain-theory transfer experiments (see examples/transfer/README.md): for
# each world of configs/, action models trained in the paper's world
# ("transfer"), trained in that world ("native") and induction, on seeds
# 31-60; then the summaries, the learning curves and the tables in results/.
#
#   run.sh [--build DIR] [--runs DIR] [--results DIR] [--threads N] [--seeds LIST] [--only LIST] [--no-plots]
#
#   --build     build folder with bin/ebnn and the plugins (default: $EBNN_BUILD or <repo>/build)
#   --runs      where run folders go (default: <repo>/runs/transfer, git-ignored); trained
#               domain theories are cached in <runs>/domain-theory-cache, where the
#               paper-world ones are trained once for all three worlds; a run folder
#               of an earlier invocation is resumed (same config: only missing runs
#               run; another config is refused: delete the folder)
#   --results   tables and plots (default: examples/transfer/results)
#   --threads   runs in parallel per experiment (default 2)
#   --seeds     comma list of run seeds replacing the configs' (31,...,60)
#   --only      comma list of worlds (default: moved-goal,new-obstacle,moved-goal-new-obstacle)
#   --no-plots  tables only
#
# (The summaries' "results: <folder>" line is left out of the .txt copies.)
# Each world gives two run folders: <world>/ (the summary compares every
# variant with induction) and <world>-vs-native/ (the same runs, copied, with
# the summary comparing every variant with the native action models: the
# config's record gets summary.baseline, and `ebnn run --resume` finds every
# unit complete and only summarizes).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=${EBNN_BUILD:-$repo/build} runs="" results="" threads=2 seeds="" plots=1
only="moved-goal,new-obstacle,moved-goal-new-obstacle"
while [[ $# -gt 0 ]]; do
    case $1 in
        --build) build=$2; shift ;;
        --runs) runs=$2; shift ;;
        --results) results=$2; shift ;;
        --threads) threads=$2; shift ;;
        --seeds) seeds=$2; shift ;;
        --only) only=$2; shift ;;
        --no-plots) plots=0 ;;
        -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
        *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
runs=${runs:-$repo/runs/transfer}
results=${results:-$here/results}
ebnn=$build/bin/ebnn
[[ -x $ebnn ]] || { echo "run.sh: $ebnn not found; build first (cmake --build $build --target ebnn ebnn-mlp ebnn-nearest ebnn-simworld) or pass --build" >&2; exit 1; }
mkdir -p "$runs" "$results"
native='"native (LOB*)"'
for world in ${only//,/ }; do
    config=$here/configs/$world.json
    # An earlier run of the same config is resumed: only its missing units run.
    existing=""; [[ -d $runs/$world ]] && existing=--resume
    echo "== $(date -u +%H:%M:%S) ebnn run $config --out $runs/$world $existing --threads $threads ${seeds:+--seeds $seeds}"
    "$ebnn" run "$config" --out "$runs/$world" $existing --threads "$threads" ${seeds:+--seeds "$seeds"} --quiet \
        | sed '/^results: /d' | tee "$results/$world-summary.txt"
    # The same units, summarized against the native action models.
    rm -rf "$runs/$world-vs-native"
    cp -r "$runs/$world" "$runs/$world-vs-native"
    "$ebnn" run "$config" --set "summary.baseline=$native" --threads "$threads" ${seeds:+--seeds "$seeds"} --check \
        | sed '$d' > "$runs/$world-vs-native/config.resolved.json"
    "$ebnn" run "$config" --set "summary.baseline=$native" --out "$runs/$world-vs-native" --resume \
        --threads "$threads" ${seeds:+--seeds "$seeds"} --quiet | sed '/^results: /d' | tee "$results/$world-vs-native-summary.txt"
    cp "$runs/$world/summary.csv" "$results/$world-summary.csv"
    cp "$runs/$world-vs-native/summary.csv" "$results/$world-vs-native-summary.csv"
    if (( plots )); then
        "$ebnn" plot "$runs/$world" --out "$results/$world.png" || true
    fi
done
bash "$here/table.sh" "$results" ${only//,/ } > "$results/tables.md"
echo "results: $results (tables.md: the README's tables)"

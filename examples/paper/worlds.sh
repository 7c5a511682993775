#!/usr/bin/env bash
# Figs. 13 and 15 repeated in two more simworld worlds (examples/paper/worlds.md):
# for each world, configs/worlds/fig15-<world>.json on its seeds (31-60), then
# per world in results/full/worlds/<world>/ the summaries, the learning curves
# (every variant; Fig. 13's three), the greedy paths of one saved Q, and
# results/full/worlds/tables.md (worlds-table.sh).
#
#   worlds.sh [--build DIR] [--runs DIR] [--results DIR] [--threads N] [--only LIST]
#
#   --build     build folder with bin/ebnn and the plugins (default: $EBNN_BUILD or <repo>/build)
#   --runs      where run folders go (default: <repo>/runs/worlds, git-ignored); domain theories
#               are cached in <runs>/domain-theory-cache; a run folder of an earlier invocation
#               is resumed (only its missing units run; a complete one is only summarized)
#   --results   summaries and pictures (default: examples/paper/results/full/worlds)
#   --threads   runs in parallel (default 2)
#   --only      comma list of worlds (default: moved-goal-new-obstacle,top-goal-side-obstacle)
#
# summary.json names the domain-theory folders it used; they are written
# relative to the repository (the run folders' own copies keep absolute paths).
# The total wall time in summary.txt and summary.json ("seconds") is the last
# invocation's: resuming a complete run only summarizes and writes ~0 s.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
build=${EBNN_BUILD:-$repo/build} runs="" results="" threads=2
only="moved-goal-new-obstacle,top-goal-side-obstacle"
while [[ $# -gt 0 ]]; do
    case $1 in
        --build) build=$2; shift ;;
        --runs) runs=$2; shift ;;
        --results) results=$2; shift ;;
        --threads) threads=$2; shift ;;
        --only) only=$2; shift ;;
        -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
        *) echo "worlds.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
runs=${runs:-$repo/runs/worlds}
results=${results:-$here/results/full/worlds}
# Paths relative to the repository in what is printed and kept (as reproduce.sh).
rel() { local p; p=$(realpath -m "$1"); [[ $p == "$repo"/* ]] && echo "${p#"$repo"/}" || echo "$p"; }
runs=$(rel "$runs") results=$(rel "$results") build=$(rel "$build")
cd "$repo"
here=examples/paper
ebnn=$build/bin/ebnn
[[ -x $ebnn ]] || { echo "worlds.sh: $ebnn not found; build first (cmake --build $build --target ebnn ebnn-mlp ebnn-nearest ebnn-simworld) or pass --build" >&2; exit 1; }
mkdir -p "$runs" "$results"
for world in ${only//,/ }; do
    config=$here/configs/worlds/fig15-$world.json
    [[ -f $config ]] || { echo "worlds.sh: $config not found (no such world config)" >&2; exit 2; }
    run=$runs/$world out=$results/$world
    mkdir -p "$out"
    existing=""; [[ -d $run ]] && existing=--resume
    echo "== $(date -u +%H:%M:%S) ebnn run $config --out $run $existing --threads $threads --save-q"
    "$ebnn" run "$config" --out "$run" $existing --threads "$threads" --save-q --quiet \
        | sed '/^results: /d' | tee "$out/summary.txt"
    cp "$run/summary.csv" "$out/summary.csv"
    sed "s#\"$repo/#\"#g" "$run/summary.json" > "$out/summary.json"
    "$ebnn" plot "$run" --out "$out/learning-curves.png"
    # Fig. 13: the same runs, three variants (plot draws the variants a folder's episodes.csv holds).
    rm -rf "$run-fig13" && mkdir -p "$run-fig13"
    cp "$run/config.resolved.json" "$run-fig13/"
    awk -F, 'NR == 1 || $1 == "\"induction\"" || $1 == "\"induction (tuned)\"" || $1 == "\"EBNN n=8192\""' \
        "$run/episodes.csv" > "$run-fig13/episodes.csv"
    "$ebnn" plot "$run-fig13" --out "$out/fig13-learning-curves.png"
    # The first reported seed's strong-theory policy from the first four test starts (not picked).
    "$ebnn" trajectory "$run" --variant "EBNN n=8192" --seed 31 --start 0 --start 1 --start 2 --start 3 \
        --out "$out/trajectory-ebnn-n8192-seed31.png"
done
bash "$here/worlds-table.sh" "$results" ${only//,/ } > "$results/tables.md"
echo "results: $results (tables.md: the tables of worlds.md)"

#!/usr/bin/env bash
# Reproduces the paper's experiments (Thrun 1995, Figs. 13-17 and the Xavier
# runs) from the configs in examples/paper/configs, then tabulates and plots
# them (summarize.sh, plot.sh). See examples/paper/README.md.
#
#   reproduce.sh [--quick] [--build DIR] [--runs DIR] [--results DIR] [--threads N] [--only LIST] [--no-plots]
#
#   --quick     small versions (configs/quick/): a few minutes on 2 cores
#   --build     build folder with bin/ebnn and the plugins (default:
#               $EBNN_BUILD or <repo>/build)
#   --runs      where run folders go (default: <repo>/runs/paper-{quick,full},
#               git-ignored); trained domain theories are cached in
#               <runs>/domain-theory-cache and reused by every later run; a run
#               folder of an earlier invocation is replaced (ebnn run --overwrite)
#   --results   tables and plots (default: examples/paper/results/{quick,full})
#   --threads   runs in parallel (default 2)
#   --seeds     comma list of run seeds replacing every config's (e.g. 1,2,...,10
#               for tighter averages than the paper's 3 runs)
#   --only      comma list of steps: fig13,fig15,fig17,fig15-delta-max,xavier,
#               worlds,ablations,cup,tables (default: all). xavier includes the
#               generalization tests (evaluation.conditions of
#               xavier-static.json); worlds runs worlds.sh (Figs. 13 and 15 in
#               two more worlds: configs/worlds/), ablations configs/ablations/*.json,
#               cup the cup tutorial (examples/cup/cup.json; quick: cup-quick.json).
#               In full mode, tables also evaluates every claim of claims.json
#               (ebnn claims: claims.csv, claims.md)
#   --no-plots  tables only (tests/paper compares them with the committed ones)
set -euo pipefail
invocation="examples/paper/reproduce.sh $*"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
mode=full build=${EBNN_BUILD:-$repo/build} runs="" results="" threads=2 seeds="" plots=1 only="fig13,fig15,fig17,fig15-delta-max,xavier,worlds,ablations,cup,tables"
while [[ $# -gt 0 ]]; do
    case $1 in
        --quick) mode=quick ;;
        --build) build=$2; shift ;;
        --runs) runs=$2; shift ;;
        --results) results=$2; shift ;;
        --threads) threads=$2; shift ;;
        --only) only=$2; shift ;;
        --seeds) seeds=$2; shift ;;
        --no-plots) plots=0 ;;
        -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
        *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
runs=${runs:-$repo/runs/paper-$mode}
results=${results:-$here/results/$mode}
configs=$here/configs; [[ $mode == quick ]] && configs=$here/configs/quick
# Logs and RUN-INFO.txt name paths relative to the repository (commands run
# from its root), so that committed results hold no path of this machine.
rel() { local p; p=$(realpath -m "$1"); [[ $p == "$repo"/* ]] && echo "${p#"$repo"/}" || echo "$p"; }
runs=$(rel "$runs") results=$(rel "$results") configs=$(rel "$configs") build=$(rel "$build")
cd "$repo"
ebnn=$build/bin/ebnn
[[ -x $ebnn ]] || { echo "reproduce.sh: $ebnn not found; build first (cmake --build $build --target ebnn ebnn-mlp ebnn-nearest ebnn-simworld ebnn-xavier) or pass --build" >&2; exit 1; }
mkdir -p "$runs" "$results"
want() { [[ ,$only, == *,$1,* ]]; }
log=$runs/reproduce.log
run() {  # run NAME CONFIG [OPTION...]: one `ebnn run`, its output kept in the run folder's log
    local name=$1 config=$2
    shift 2
    echo "== $(date -u +%H:%M:%S) ebnn run $config --out $runs/$name --overwrite --threads $threads ${seeds:+--seeds $seeds} $*" | tee -a "$log"
    "$ebnn" run "$config" --out "$runs/$name" --overwrite --threads "$threads" ${seeds:+--seeds "$seeds"} --quiet "$@" | tee -a "$log"
}
# Fig. 9 (the slope matrix of one trained Xavier action model: action 3, straight
# ahead) and Fig. 10 (paths of one learned policy in the training world, with a
# moved marker and with an unseen obstacle), from the first seed's run of
# xavier-static (its Qs are saved).
paper_pictures() {
    local dir=$runs/xavier-static variant="with action models (nearest Q)" seed dt condition slug
    seed=${seeds%%,*}; seed=${seed:-31}
    local unit=$dir/runs/with-action-models-nearest-q-seed$seed.json
    [[ -f $unit && -d $dir/runs/with-action-models-nearest-q-seed$seed.q ]] || return 0
    dt=$(sed -n 's/^ *"domain_theory": "\(.*\)",$/\1/p' "$unit")
    "$ebnn" inspect-dt "$dt" --action 3 --out "$results/fig9.png" > /dev/null
    for condition in training "marker moved to x=6.5 y=4.5" "unseen obstacle: circle r=0.8 at x=5 y=3"; do
        slug=$(echo "$condition" | tr -c 'a-z0-9\n' '-' | tr -s '-' | sed 's/-$//')
        "$ebnn" trajectory "$dir" --variant "$variant" --seed "$seed" --start 0 --start 1 --start 2 --start 3 \
            --condition "$condition" --out "$results/fig10-$slug.png" > /dev/null
    done
}
t0=$(date +%s)
want fig13 && run fig13 "$configs/fig13.json"
want fig15 && run fig15 "$configs/fig15.json"
want fig17 && run fig17 "$configs/fig17.json"
want fig15-delta-max && run fig15-delta-max "$configs/fig15-delta-max.json"
if want xavier; then
    run xavier-static "$configs/xavier-static.json" --save-q  # saved Qs: the Fig. 10 paths
    run xavier-random "$configs/xavier-random.json"
fi
if want worlds && [[ $mode == full ]]; then  # Figs. 13 and 15 in two more worlds (worlds.md)
    echo "== $(date -u +%H:%M:%S) examples/paper/worlds.sh --runs $runs --results $results/worlds" | tee -a "$log"
    examples/paper/worlds.sh --build "$build" --runs "$runs" --results "$results/worlds" --threads "$threads" | tee -a "$log"
fi
if want ablations; then  # one run folder ablations-<config> per config (none in quick mode)
    for config in "$configs/ablations"/*.json; do
        [[ -f $config ]] && run "ablations-$(basename "$config" .json)" "$config"
    done
fi
if want cup; then
    cup_config=examples/cup/cup.json; [[ $mode == quick ]] && cup_config=examples/cup/cup-quick.json
    echo "== $(date -u +%H:%M:%S) ebnn-cup all --config $cup_config --output $runs/cup" | tee -a "$log"
    "$build/bin/ebnn-cup" all --config "$cup_config" --output "$runs/cup" > "$runs/cup.log"
fi
if want tables; then
    examples/paper/summarize.sh "$runs" "$results"
    if [[ $mode == full ]]; then  # the quick configs lack the tuned induction the claims compare with
        cup_rows=(); [[ -f $runs/cup/claims.csv ]] && cup_rows=(--rows "$runs/cup/claims.csv")
        "$ebnn" claims examples/paper/claims.json --runs "$runs" --out "$results/claims.csv" \
            --markdown "$results/claims.md" --verdicts "$results/verdicts.md" "${cup_rows[@]}" > /dev/null
    fi
    (( plots )) && { examples/paper/plot.sh "$results" "[$mode]" --runs "$runs" --ebnn "$ebnn" || true; }
    (( plots )) && paper_pictures
    {
        echo "mode: $mode"
        echo "command: $invocation"
        echo "steps: $only; threads: $threads; seeds: ${seeds:-as in the configs}"
        echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
        echo "commit: $(git -C "$repo" rev-parse --short HEAD 2> /dev/null || echo unknown)"
        echo "ebnn: $("$ebnn" --version 2> /dev/null || echo unknown)"
        echo "wall time of this invocation: $(( $(date +%s) - t0 )) s"
    } > "$results/RUN-INFO.txt"
    cp "$log" "$results/reproduce.log" 2> /dev/null || true
fi
echo "results: $results"

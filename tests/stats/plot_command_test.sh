#!/usr/bin/env bash
# `ebnn plot`: a PNG and an SVG of a hand-made run folder, two folders on one
# picture, and clear errors for a folder that is not a run folder, a bad
# --out extension and a missing gnuplot (exit code 2 each); the paper's
# plot.sh draws run folders' curves with it and refuses to plot nothing.
#   plot_command_test.sh EBNN
set -euo pipefail
ebnn=${1:?usage: plot_command_test.sh EBNN}
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-plot-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
mkdir -p "$work/run" "$work/other" "$work/empty"
{
    echo "variant,seed,episode,steps,return,test_success,test_mean_steps,mean_alpha,seconds"
    for seed in 1 2 3; do for e in 1 2 3 4; do
        echo "\"it's ebnn\",$seed,$e,10,1,0.$((e * 2)),$((40 - e * seed)),0.5,0.1"
        echo "induction,$seed,$e,10,1,0.$e,$((50 - e)),0,0.1"
    done; done
} > "$work/run/episodes.csv"
echo '{"name": "demo", "description": "a \"quoted\" description", "variants": [{"name": "induction"}, {"name": "it'"'"'s ebnn"}]}' \
    > "$work/run/config.resolved.json"
cp "$work/run/episodes.csv" "$work/other/episodes.csv"

if command -v gnuplot > /dev/null; then
    "$ebnn" plot "$work/run" > "$work/out.txt" || fail "plot of a run folder"
    [[ $(head -c 8 "$work/run/plot-test_success.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] ||
        fail "no PNG at RUN_DIR/plot-test_success.png"
    "$ebnn" plot "$work/run" "$work/other" --metric steps --out "$work/both.svg" || fail "two folders to SVG"
    grep -q "<svg" "$work/both.svg" || fail "no SVG"
    grep -q "demo: induction" "$work/both.svg" || fail "label names the experiment"
    ! ls -a "$work" | grep -q partial || fail "partial file left behind"
    plot_sh=$(dirname "${BASH_SOURCE[0]}")/../../examples/paper/plot.sh
    mkdir -p "$work/paper-runs" "$work/results"
    cp -r "$work/run" "$work/paper-runs/fig13"
    bash "$plot_sh" "$work/results" --runs "$work/paper-runs" --ebnn "$ebnn" > /dev/null || fail "plot.sh --runs"
    [[ -s $work/results/fig13-curves.png ]] || fail "plot.sh --runs drew no fig13-curves.png"
    set +e
    bash "$plot_sh" "$work/empty" --ebnn "$ebnn" 2> "$work/err"; rc=$?
    set -e
    (( rc == 1 )) && grep -q "nothing to plot" "$work/err" || fail "plot.sh of nothing: exit $rc $(cat "$work/err")"
fi
set +e
"$ebnn" plot "$work/empty" 2> "$work/err"; rc=$?
set -e
(( rc == 2 )) || fail "not a run folder: exit $rc"
grep -q "empty: not a run folder (no episodes.csv" "$work/err" || fail "message: $(cat "$work/err")"
set +e
"$ebnn" plot "$work/run" --out "$work/x.pdf" 2> "$work/err"; rc=$?
set -e
(( rc == 2 )) && grep -q "must end in .png" "$work/err" || fail "bad extension: exit $rc $(cat "$work/err")"
set +e
PATH=/nonexistent "$ebnn" plot "$work/run" --out "$work/y.png" 2> "$work/err"; rc=$?
set -e
(( rc == 2 )) && grep -q "gnuplot not found in PATH" "$work/err" || fail "no gnuplot: exit $rc $(cat "$work/err")"
set +e
"$ebnn" plot "$work/run" --metric reward 2> "$work/err"; rc=$?
set -e
(( rc == 2 )) || fail "unknown metric: exit $rc"
echo "plot_command_test: ok"

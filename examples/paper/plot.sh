#!/usr/bin/env bash
# Plots the paper's figures with gnuplot (pngcairo), next to the tables of
# summarize.sh: fig13.png ... fig17.png and xavier.png. With --runs (the run
# folders reproduce.sh wrote), also the learning curves of each run folder
# with 95% bootstrap bands, drawn by `ebnn plot` (<name>-curves.png; Xavier's
# two experiments on one picture), and Fig. 13's title names the size of the
# domain theory that run used. Given a run folder instead of a results
# folder, it draws that run's curves with `ebnn plot`. Plotting nothing is
# an error.
#
#   plot.sh RESULTS_DIR|RUN_DIR [TITLE_SUFFIX] [--runs RUNS_DIR] [--ebnn EBNN]
#
#   --ebnn  the ebnn program (default: $EBNN_BUILD/bin/ebnn, <repo>/build/bin/ebnn, or ebnn in PATH)
set -euo pipefail
dir=${1:?usage: plot.sh RESULTS_DIR|RUN_DIR [TITLE_SUFFIX] [--runs RUNS_DIR] [--ebnn EBNN]}
shift
tag="" runs="" ebnn=""
[[ $# -gt 0 && $1 != --* ]] && { tag=$1; shift; }
while [[ $# -gt 0 ]]; do
    case $1 in
        --runs) runs=$(cd "$2" && pwd); shift ;;
        --ebnn) ebnn=$2; shift ;;
        *) echo "plot.sh: unknown argument '$1'" >&2; exit 2 ;;
    esac
    shift
done
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
find_ebnn() {
    [[ -n $ebnn ]] && { echo "$ebnn"; return; }
    for candidate in ${EBNN_BUILD:+"$EBNN_BUILD/bin/ebnn"} "$here/../../build/bin/ebnn"; do
        [[ -x $candidate ]] && { echo "$candidate"; return; }
    done
    command -v ebnn || { echo "plot.sh: ebnn not found (pass --ebnn or set EBNN_BUILD)" >&2; return 1; }
}
command -v gnuplot > /dev/null || { echo "plot.sh: gnuplot not found; tables are in $dir" >&2; exit 1; }
if [[ -f $dir/episodes.csv ]]; then  # a run folder: its learning curves
    exec "$(find_ebnn)" plot "$dir"
fi
[[ -d $dir ]] || { echo "plot.sh: $dir is neither a results folder nor a run folder" >&2; exit 1; }
dir=$(cd "$dir" && pwd)
curves=0
if [[ -n $runs ]]; then
    ebnn=$(find_ebnn)
    for name in fig13 fig15 fig17 fig15-delta-max; do
        if [[ -f $runs/$name/episodes.csv ]]; then
            "$ebnn" plot "$runs/$name" --out "$dir/$name-curves.png" > /dev/null
            curves=$((curves + 1))
        fi
    done
    xavier=()
    for name in xavier-static xavier-random; do
        if [[ -f $runs/$name/episodes.csv ]]; then xavier+=("$runs/$name"); fi
    done
    if (( ${#xavier[@]} )); then
        "$ebnn" plot "${xavier[@]}" --out "$dir/xavier-curves.png" > /dev/null
        curves=$((curves + 1))
    fi
fi
# Fig. 13's domain theory size, from the config the run recorded.
examples=""
if [[ -n $runs && -f $runs/fig13/config.resolved.json ]]; then
    examples=$(grep -o '"examples_per_action": *[0-9]*' "$runs/fig13/config.resolved.json" | head -n 1 | grep -o '[0-9]*$' || true)
fi
fig13_theory=${examples:+, domain theory of $examples examples/action}
cd "$dir"
tables=0
for table in fig13-runs.csv fig14.csv ./*-smoothed.csv fig16.csv xavier.csv; do
    if [[ -f $table ]]; then tables=$((tables + 1)); fi
done
if (( tables == 0 && curves == 0 )); then
    echo "plot.sh: nothing to plot in $dir (no summarize.sh tables; pass --runs RUNS_DIR, or a run folder)" >&2
    exit 1
fi
ncols() { head -1 "$1" | awk -F, '{ print NF }'; }
term="set terminal pngcairo size 900,600 noenhanced font 'Sans,11'
set datafile separator ','
set key autotitle columnhead
set linetype 1 lc rgb '#e41a1c' lw 1
set linetype 2 lc rgb '#ff7f00' lw 1
set linetype 3 lc rgb '#c9b800' lw 1
set linetype 4 lc rgb '#4daf4a' lw 1
set linetype 5 lc rgb '#17becf' lw 1
set linetype 6 lc rgb '#377eb8' lw 1
set linetype 7 lc rgb '#984ea3' lw 1
set linetype 8 lc rgb '#a65628' lw 1
set linetype 9 lc rgb '#000000' lw 1
set linetype cycle 9"

if [[ -f fig13-runs.csv ]]; then
    n=$(ncols fig13-runs.csv)
    gnuplot <<EOF
        $term
        set output 'fig13.png'
        set title 'Fig. 13: EBNN (LOB*) vs induction$fig13_theory $tag'
        set xlabel 'episode'; set ylabel 'test success (20 starts)'; set yrange [0:1]; set key bottom right
        # One key entry per group of runs, so the key stays off the curves.
        plot for [i=2:$((1 + (n - 1) / 2))] 'fig13-runs.csv' using 1:i with lines lw 1 lc 'black' \\
                 title (i == 2 ? 'single runs, '.columnhead(2)[1:strstrt(columnhead(2), '#') - 1] : ''), \\
             for [i=$((2 + (n - 1) / 2)):$n] 'fig13-runs.csv' using 1:i with lines lw 1 lc 'gray' \\
                 title (i == $((2 + (n - 1) / 2)) ? 'single runs, '.columnhead(i)[1:strstrt(columnhead(i), '#') - 1] : ''), \\
             'fig13.csv' using 1:2 with lines dt 2 lw 3 lc 'black' title ('mean '.columnhead(2)), \\
             '' using 1:3 with lines dt 2 lw 3 lc 'gray' title ('mean '.columnhead(3))
EOF
fi
if [[ -f fig14.csv ]]; then
    gnuplot <<EOF
        $term
        set output 'fig14.png'
        set title 'Fig. 14: domain theory test RMS vs training set size $tag'
        set xlabel 'training examples per action model'; set ylabel 'RMS error (test set)'; set logscale x; set grid
        plot 'fig14.csv' using 1:2 with linespoints lw 2 pt 7 notitle
EOF
fi
for fig in fig15 fig17 fig15-delta-max; do
    [[ -f $fig-smoothed.csv ]] || continue
    n=$(ncols $fig-smoothed.csv)
    case $fig in
        fig15) what='Fig. 15: EBNN with LOB* (delta_max = 0.05)' ;;
        fig17) what='Fig. 17: EBNN with static alpha = 1' ;;
        *) what='(extra) EBNN with LOB*, delta_max = 0.2' ;;
    esac
    gnuplot <<EOF
        $term
        set output '$fig.png'
        set title '$what per domain theory vs induction (window-averaged) $tag'
        set xlabel 'episode'; set ylabel 'test success (mean of runs)'; set yrange [0:1]; set key bottom right
        plot '$fig-smoothed.csv' using 1:2 with lines lw 6 lc rgb '#aaaaaa' title columnhead(2), \\
             for [i=3:$n] '' using 1:i with lines lw 2 lc (i - 2) title columnhead(i)
EOF
done
if [[ -f fig16.csv ]]; then
    n=$(ncols fig16.csv)
    static=$([[ -f fig16-static-alpha.csv ]] && echo ", 'fig16-static-alpha.csv' using 1:$n with linespoints lw 2 dt 2 pt 6 lc 'red' title 'mean, static alpha = 1 (Fig. 17 runs)'" || true)
    static+=$([[ -f fig16-delta-max.csv ]] && echo ", 'fig16-delta-max.csv' using 1:$n with linespoints lw 2 dt 4 pt 4 lc 'blue' title 'mean, LOB* delta_max = 0.2'" || true)
    gnuplot <<EOF
        $term
        set output 'fig16.png'
        set title 'Fig. 16: speed-up (training examples to reach a test success level, induction / EBNN) $tag'
        set xlabel 'training examples per action model (domain theory)'; set ylabel 'speed-up factor'; set logscale x; set grid
        set key top left
        plot for [i=3:$((n - 1))] 'fig16.csv' using 1:i with linespoints lw 1 pt 7 title columnhead(i),  '' using 1:$n with linespoints lw 3 pt 7 lc 'black' title 'mean (LOB*)', 1 with lines dt 3 lc 'gray' notitle $static
EOF
fi
if [[ -f xavier.csv ]]; then
    plots=""
    for x in xavier-static xavier-random; do
        [[ -f $x.csv ]] || continue
        n=$(ncols $x.csv)
        dt=$([[ $x == xavier-static ]] && echo 1 || echo 2)
        plots+="${plots:+, }for [i=2:$n] '$x.csv' using 1:i with lines lw 2 dt $dt lc (i - 1) title ('${x#xavier-}: '.columnhead(i))"
    done
    if [[ -f xavier-generalization-wide.csv ]]; then
        # Clustered bars of the generalization tests under the learning curves.
        nv=$(ncols xavier-generalization-wide.csv)
        gnuplot <<EOF
            $term
            set terminal pngcairo size 1000,1150 noenhanced font 'Sans,11'
            set output 'xavier.png'
            set multiplot
            set size 1,0.5; set origin 0,0.5
            set title 'Xavier (simulated): learning curves $tag'; set xlabel 'episode'; set ylabel 'test success'
            set yrange [0:1]; set key bottom right font ',9'
            plot $plots
            set size 1,0.5; set origin 0,0
            set title 'Generalization: test success after training (training world and changed test worlds)'
            unset xlabel; set style data histograms; set style histogram clustered gap 1; set style fill solid 0.7 border -1
            set boxwidth 0.9; set xtics rotate by -20 font ',9' nomirror; set bmargin 7; set key top right font ',9'
            plot for [i=2:$nv] 'xavier-generalization-wide.csv' using i:xtic(1) title columnhead(i)
            unset multiplot
EOF
    else
        gnuplot <<EOF
            $term
            set output 'xavier.png'
            set title 'Xavier (simulated): learning curves $tag'; set xlabel 'episode'; set ylabel 'test success'
            set yrange [0:1]; set key bottom right font ',9'
            plot $plots
EOF
    fi
fi
ls "$PWD"/*.png 2> /dev/null || true

#!/usr/bin/env bash
# Exploration before and after the first goal, per variant, from the
# diagnostics.csv of `ebnn run` run folders (docs/diagnostics.md).
#
#   exploration.sh RUN_DIR...
#
# Per variant: runs; runs whose exploring episodes never reached the goal;
# the mean episode of the first goal (over the runs that reached it); over
# the episodes before each run's first goal (all episodes if none): their
# number per run, the share that ended in a time-out (the step cap: the robot
# stayed 100 steps in the arena without hitting anything, i.e. it circled)
# and in a crash, the mean Q spread (max - min over actions, mean over the
# visited states) and the share of visited states with a tied greedy action;
# the same spread after the first goal.
set -euo pipefail
(( $# > 0 )) || { echo "usage: exploration.sh RUN_DIR..." >&2; exit 2; }
for dir in "$@"; do
    echo "== $dir"
    awk -F, '
    NR == 1 { next }
    {
        v = $1; gsub(/"/, "", v); k = v SUBSEP $2
        if (!(v in vseen)) { vseen[v] = 1; vorder[++nv] = v }
        if (!(k in rseen)) { rseen[k] = 1; nruns[v]++; reached[k] = 0 }
        if (!reached[k]) {
            pre[v]++; end[v, $4]++; spre[v] += $5; tpre[v] += $6
            if ($4 == "goal") { reached[k] = $3; nreach[v]++; sfirst[v] += $3 }
        } else { post[v]++; spost[v] += $5 }
    }
    END {
        printf "%-28s %4s %7s %10s %9s %8s %7s %10s %8s %11s\n", "variant", "runs", "no goal", "first goal",
               "pre eps", "timeout", "crash", "pre spread", "pre tied", "post spread"
        for (i = 1; i <= nv; i++) {
            v = vorder[i]
            printf "%-28s %4d %7d %10s %9.1f %8.3f %7.3f %10.1f %8.3f %11s\n", v, nruns[v], nruns[v] - nreach[v],
                   nreach[v] ? sprintf("%.1f", sfirst[v] / nreach[v]) : "-", pre[v] / nruns[v],
                   end[v, "timeout"] / pre[v], end[v, "crash"] / pre[v], spre[v] / pre[v], tpre[v] / pre[v],
                   post[v] ? sprintf("%.1f", spost[v] / post[v]) : "-"
        }
    }' "$dir/diagnostics.csv"
done

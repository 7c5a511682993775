#!/usr/bin/env bash
# Turns the run folders of reproduce.sh into the small CSV tables of
# examples/paper/results/<label>/ (plain awk: no Python on CI machines).
#
#   summarize.sh RUNS_DIR RESULTS_DIR
#
# RUNS_DIR holds the `ebnn run` folders fig13/ fig15/ fig17/ xavier-static/
# xavier-random/ (each with episodes.csv and summary.json; xavier-static/ also
# with conditions.csv, the generalization tests). Missing inputs are skipped.
set -euo pipefail
runs=${1:?usage: summarize.sh RUNS_DIR RESULTS_DIR}
out=${2:?usage: summarize.sh RUNS_DIR RESULTS_DIR}
mkdir -p "$out"

# Success levels of Fig. 16, and the smoothing of the per-run curves used to
# find the episode a level is reached (trailing mean over this many episodes,
# so one lucky evaluation of 20 starts does not count as "reached").
levels="0.2 0.3 0.4 0.5 0.6 0.7 0.8"
reach_window=3
# Fig. 15/17 curves are "locally window-averaged" in the paper: centred mean
# over 2*half+1 episodes.
smooth_half=2
# Xavier: "learned" = the greedy policy succeeds from this share of the test starts.
xavier_level=0.9

# episodes.csv -> episode,<variant 1>,<variant 2>,... : test success averaged
# over seeds (variants in order of appearance). With half > 0, each column is
# then averaged over episodes [e-half, e+half] (clipped at the ends).
wide_mean() {
    awk -F, -v half="${2:-0}" '
    NR == 1 { next }
    {
        v = $1; gsub(/"/, "", v)
        if (!(v in seen)) { seen[v] = 1; order[++nv] = v }
        k = v SUBSEP $3; sum[k] += $6; cnt[k]++
        if ($3 > ne) ne = $3
    }
    END {
        printf "episode"; for (i = 1; i <= nv; i++) printf ",%s", order[i]; printf "\n"
        for (i = 1; i <= nv; i++) for (e = 1; e <= ne; e++) { k = order[i] SUBSEP e; m[k] = cnt[k] ? sum[k] / cnt[k] : 0 }
        for (e = 1; e <= ne; e++) {
            printf "%d", e
            for (i = 1; i <= nv; i++) {
                s = 0; n = 0
                for (d = e - half; d <= e + half; d++) if (d >= 1 && d <= ne) { s += m[order[i] SUBSEP d]; n++ }
                printf ",%.4f", s / n
            }
            printf "\n"
        }
    }' "$1"
}

# episodes.csv -> one column per (variant, seed): episode,<variant>#<seed>,...
wide_runs() {
    awk -F, '
    NR == 1 { next }
    {
        v = $1; gsub(/"/, "", v); k = v "#" $2
        if (!(k in seen)) { seen[k] = 1; order[++nk] = k }
        val[k SUBSEP $3] = $6; if ($3 > ne) ne = $3
    }
    END {
        printf "episode"; for (i = 1; i <= nk; i++) printf ",%s", order[i]; printf "\n"
        for (e = 1; e <= ne; e++) {
            printf "%d", e; for (i = 1; i <= nk; i++) printf ",%s", val[order[i] SUBSEP e]; printf "\n"
        }
    }' "$1"
}

# summary.json -> variant,runs,episodes,mean_success,final_success,mean_alpha,dt_rms
# (nlohmann's dump(2) sorts keys and indents a variant's own keys by 6 spaces;
# "name" comes after the others except per_run/q_function/runs/seconds).
summary_table() {
    awk '
    function val(line) { sub(/^ *"[^"]*": */, "", line); sub(/,$/, "", line); gsub(/"/, "", line); return line }
    /^      "[a-z_]+": / {
        key = $1; gsub(/[":]/, "", key); f[key] = val($0)
        if (key == "seconds") {
            printf "%s,%s,%s,%.4f,%.4f,%.4f,%s\n", f["name"], f["runs"], f["episodes"], f["mean_test_success"],
                   f["final_test_success"], f["mean_alpha"], (f["domain_theory_rms"] == "null" ? "" : f["domain_theory_rms"])
            delete f
        }
    }' "$1"
}

# episodes.csv -> variant,level,runs,reached,mean_episodes,mean_examples: per
# run the first episode whose trailing mean success reaches the level and the
# training examples (steps) seen until then; a run that never gets there is
# counted with all its episodes/steps (a lower bound) and not as "reached".
reach_table() {
    awk -F, -v levels="$levels" -v w="$reach_window" '
    NR == 1 { next }
    {
        v = $1; gsub(/"/, "", v); k = v SUBSEP $2
        if (!(v in vseen)) { vseen[v] = 1; vorder[++nv] = v }
        if (!(k in rseen)) { rseen[k] = 1; runs[v] = runs[v] " " $2 }
        succ[k SUBSEP $3] = $6; steps[k SUBSEP $3] = $4; if ($3 > ne[k]) ne[k] = $3
    }
    END {
        nl = split(levels, L, " ")
        print "variant,level,runs,reached,mean_episodes,mean_examples"
        for (i = 1; i <= nv; i++) {
            v = vorder[i]; nr = split(substr(runs[v], 2), S, " ")
            for (l = 1; l <= nl; l++) {
                se = 0; sx = 0; reached = 0
                for (r = 1; r <= nr; r++) {
                    k = v SUBSEP S[r]; cum = 0; hit = 0
                    for (e = 1; e <= ne[k]; e++) {
                        cum += steps[k SUBSEP e]; s = 0; n = 0
                        for (d = e - w + 1; d <= e; d++) if (d >= 1) { s += succ[k SUBSEP d]; n++ }
                        if (s / n >= L[l] - 1e-9) { hit = e; break }
                    }
                    if (hit) { reached++; se += hit; sx += cum } else { se += ne[k]; sx += cum }
                }
                printf "%s,%.1f,%d,%d,%.2f,%.1f\n", v, L[l], nr, reached, se / nr, sx / nr
            }
        }
    }' "$1"
}

# reach table -> n,dt_rms,<speed-up at each level>...,mean: examples of
# induction / examples of the variant. Variants named "EBNN n=<N>".
speedup_table() {
    awk -F, -v levels="$levels" '
    FNR == 1 { file++ }
    file == 1 { if ($1 ~ /^EBNN n=/) { n = $1; sub(/^EBNN n=/, "", n); rms[n] = $7 } next }
    FNR == 1 { next }
    $1 == "induction" { ind[$2] = $6; next }
    $1 ~ /^EBNN n=/ { n = $1; sub(/^EBNN n=/, "", n); if (!(n in seen)) { seen[n] = 1; order[++nn] = n }
                      ex[n SUBSEP $2] = $6; rc[n SUBSEP $2] = $4; ri[n SUBSEP $2] = $3 }
    END {
        nl = split(levels, L, " ")
        printf "examples_per_action,dt_rms"; for (l = 1; l <= nl; l++) printf ",speedup_%d", L[l] * 100; printf ",mean\n"
        for (i = 1; i <= nn; i++) {
            n = order[i]; printf "%s,%s", n, rms[n]; s = 0
            for (l = 1; l <= nl; l++) { lv = sprintf("%.1f", L[l]); q = ind[lv] / ex[n SUBSEP lv]; s += q; printf ",%.3f", q }
            printf ",%.3f\n", s / nl
        }
    }' "$1" "$2"
}

# Xavier: per variant, episodes until the test success first reaches
# xavier_level (single evaluation, the paper's "learned to navigate in less
# than N episodes"), over the runs: mean, max, reached.
xavier_table() {
    awk -F, -v lv="$xavier_level" -v exp_name="$2" '
    NR == 1 { next }
    {
        v = $1; gsub(/"/, "", v); k = v SUBSEP $2
        if (!(v in vseen)) { vseen[v] = 1; vorder[++nv] = v }
        if (!(k in rseen)) { rseen[k] = 1; nruns[v]++; runs[v, nruns[v]] = $2 }
        if (!((k) in first) && $6 >= lv - 1e-9) first[k] = $3
        if ($3 > ne) ne = $3
        last[k SUBSEP $3] = $6
    }
    END {
        for (i = 1; i <= nv; i++) {
            v = vorder[i]; reached = 0; s = 0; mx = 0; fin = 0; list = ""
            for (r = 1; r <= nruns[v]; r++) {
                k = v SUBSEP runs[v, r]
                if (k in first) { reached++; s += first[k]; if (first[k] > mx) mx = first[k]; list = list " " first[k] }
                else list = list " >" ne
                f = 0; c = 0; for (e = ne - 9; e <= ne; e++) if (e >= 1) { f += last[k SUBSEP e]; c++ }
                fin += f / c
            }
            printf "%s,%s,%d,%d,%s,%s,%s,%.3f\n", exp_name, v, nruns[v], reached,
                   reached ? sprintf("%.1f", s / reached) : "", reached == nruns[v] ? mx : "", substr(list, 2), fin / nruns[v]
        }
    }' "$1"
}

# The tables split on commas: refuse quoted names that contain one.
for f in "$runs"/*/episodes.csv "$runs"/*/conditions.csv; do
    [[ -f $f ]] || continue
    if grep -Eq '(^|,)"[^"]*,[^"]*"(,|$)' "$f"; then
        echo "summarize.sh: $f: a variant or condition name contains a comma; rename it in the config" >&2
        exit 1
    fi
done

if [[ -f $runs/fig13/episodes.csv ]]; then
    wide_mean "$runs/fig13/episodes.csv" > "$out/fig13.csv"
    wide_runs "$runs/fig13/episodes.csv" > "$out/fig13-runs.csv"
    { echo "variant,runs,episodes,mean_test_success,final_test_success,mean_alpha,dt_rms"
      summary_table "$runs/fig13/summary.json"; } > "$out/fig13-summary.csv"
fi
for fig in fig15 fig17 fig15-delta-max; do
    [[ -f $runs/$fig/episodes.csv ]] || continue
    wide_mean "$runs/$fig/episodes.csv" > "$out/$fig.csv"
    wide_mean "$runs/$fig/episodes.csv" "$smooth_half" > "$out/$fig-smoothed.csv"
    { echo "variant,runs,episodes,mean_test_success,final_test_success,mean_alpha,dt_rms"
      summary_table "$runs/$fig/summary.json"; } > "$out/$fig-summary.csv"
    reach_table "$runs/$fig/episodes.csv" > "$out/$fig-reach.csv"
done
if [[ -f $out/fig15-summary.csv ]]; then
    { echo "examples_per_action,dt_rms"
      awk -F, '$1 ~ /^EBNN n=/ { n = $1; sub(/^EBNN n=/, "", n); print n "," $7 }' "$out/fig15-summary.csv"; } > "$out/fig14.csv"
    speedup_table "$out/fig15-summary.csv" "$out/fig15-reach.csv" > "$out/fig16.csv"
fi
if [[ -f $out/fig17-summary.csv ]]; then
    speedup_table "$out/fig17-summary.csv" "$out/fig17-reach.csv" > "$out/fig16-static-alpha.csv"
fi
if [[ -f $out/fig15-delta-max-summary.csv ]]; then
    speedup_table "$out/fig15-delta-max-summary.csv" "$out/fig15-delta-max-reach.csv" > "$out/fig16-delta-max.csv"
fi
xrows=""
for x in xavier-static xavier-random; do
    [[ -f $runs/$x/episodes.csv ]] || continue
    wide_mean "$runs/$x/episodes.csv" > "$out/$x.csv"
    xrows+=$(xavier_table "$runs/$x/episodes.csv" "$x")$'\n'
done
if [[ -n $xrows ]]; then
    { echo "experiment,variant,runs,reached_${xavier_level},mean_episodes_to_${xavier_level},max_episodes_to_${xavier_level},per_run,final_test_success"
      printf '%s' "$xrows"; } > "$out/xavier.csv"
fi
if [[ -f $runs/xavier-static/conditions.csv ]]; then
    awk -F, 'NR == 1 { print "variant,condition,runs,mean_test_success,min_test_success"; next }
        { v = $1 "," $3; gsub(/"/, "", v); if (!(v in s)) { order[++n] = v; mn[v] = 1 }
          s[v] += $4; c[v]++; if ($4 < mn[v]) mn[v] = $4 }
        END { for (i = 1; i <= n; i++) printf "%s,%d,%.3f,%.3f\n", order[i], c[order[i]], s[order[i]] / c[order[i]], mn[order[i]] }' \
        "$runs/xavier-static/conditions.csv" > "$out/xavier-generalization.csv"
    # condition,<variant 1>,<variant 2>,...: mean test success, for the bar chart.
    awk -F, 'NR == 1 { next }
        { if (!($1 in vs)) { vs[$1] = 1; vo[++nv] = $1 } if (!($2 in cs)) { cs[$2] = 1; co[++nc] = $2 } m[$2, $1] = $4 }
        END { printf "condition"; for (i = 1; i <= nv; i++) printf ",%s", vo[i]; printf "\n"
              for (j = 1; j <= nc; j++) { printf "%s", co[j]; for (i = 1; i <= nv; i++) printf ",%s", m[co[j], vo[i]]; printf "\n" } }' \
        "$out/xavier-generalization.csv" > "$out/xavier-generalization-wide.csv"
fi
echo "tables written to $out:"; ls "$out"

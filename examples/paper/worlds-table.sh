#!/usr/bin/env bash
# The Markdown tables of examples/paper/worlds.md from the summaries in
# RESULTS_DIR/<world>/ (summary.csv and summary.json of `ebnn run` with
# the configs in configs/worlds/; the baseline is the config's, "induction").
# Plain awk.
#
#   worlds-table.sh RESULTS_DIR WORLD...
set -euo pipefail
results=${1:?usage: worlds-table.sh RESULTS_DIR WORLD...}
shift
(( $# )) || { echo "worlds-table.sh: name at least one world (a folder of $results)" >&2; exit 2; }

# CSV fields: variant,runs,measure,mean,ci95_lo,ci95_hi,median,never_take_off,baseline,pairs,
# difference,difference_ci95_lo,difference_ci95_hi,wilcoxon_p,wilcoxon_method,never_reach_goal
fmt_awk='
function unq(s) { gsub(/"/, "", s); return s }
function iv(m, lo, hi) { return sprintf("%.3f [%.3f, %.3f]", m, lo, hi) }
function pv(p) { return p < 0.001 ? "< 0.001" : sprintf("%.3f", p) }'

# summary.json -> "variant,dt_rms,mean_alpha" lines (nlohmann's dump(2): a
# variant's own keys are indented by 6 spaces, sorted, "name" before "seconds").
rms_alpha() {
    awk '
    function val(line) { sub(/^ *"[^"]*": */, "", line); sub(/,$/, "", line); gsub(/"/, "", line); return line }
    /^      "[a-z_]+": / {
        key = $1; gsub(/[":]/, "", key); f[key] = val($0)
        if (key == "seconds") { printf "%s,%s,%s\n", f["name"], f["domain_theory_rms"], f["mean_alpha"]; delete f }
    }' "$1"
}

for w in "$@"; do
    dir=$results/$w
    for f in summary.csv summary.json; do
        [[ -f $dir/$f ]] || { echo "worlds-table.sh: $dir/$f not found (copy the run folder's $f there)" >&2; exit 2; }
    done
    echo "World \`$w\`, per variant: mean over runs [95 % bootstrap interval]; final = last 10 episodes;"
    echo "no take-off: runs below 0.1 test success in every episode; no goal: runs whose exploring episodes never reached the goal."
    echo
    echo "| variant | DT RMS | mean α | runs | mean success | final success | no take-off | no goal |"
    echo "|---|---|---|---|---|---|---|---|"
    rms_alpha "$dir/summary.json" | awk -F, -v csv="$dir/summary.csv" "$fmt_awk"'
    { rms[$1] = ($2 == "null" ? "–" : sprintf("%.3f", $2)); alpha[$1] = sprintf("%.3f", $3) }
    END {
        FS = ","
        while ((getline line < csv) > 0) {
            if (++ln == 1) continue
            split(line, c, ","); v = unq(c[1])
            if (!(v in seen)) { seen[v] = 1; order[++n] = v }
            runs[v] = c[2]; cell[v, c[3]] = iv(c[4], c[5], c[6]); nto[v] = c[8]; nrg[v] = c[16]
        }
        for (i = 1; i <= n; i++) { v = order[i]
            printf "| %s | %s | %s | %d | %s | %s | %d/%d | %d/%d |\n", v, rms[v], alpha[v], runs[v],
                   cell[v, "mean_test_success"], cell[v, "final_test_success"], nto[v], runs[v], nrg[v], runs[v] }
    }'
    echo
    echo "World \`$w\`, paired over seeds (variant − baseline): mean difference [95 % bootstrap interval], Wilcoxon signed-rank p (two-sided)."
    echo
    echo "| variant − baseline | pairs | mean success diff | p | final success diff | p |"
    echo "|---|---|---|---|---|---|"
    awk -F, "$fmt_awk"'
    NR == 1 || $9 == "" { next }
    { v = unq($1); if (!(v in seen)) { seen[v] = 1; order[++n] = v; base[v] = unq($9) }
      pairs[v] = $10; d[v, $3] = iv($11, $12, $13); p[v, $3] = pv($14) }
    END { for (i = 1; i <= n; i++) { v = order[i]
          printf "| %s − %s | %d | %s | %s | %s | %s |\n", v, base[v], pairs[v],
                 d[v, "mean_test_success"], p[v, "mean_test_success"], d[v, "final_test_success"], p[v, "final_test_success"] } }' \
        "$dir/summary.csv"
    echo
done

# Fig. 13 in each world: the strong theory and both inductions, from the same run.
echo "Fig. 13 (the n=8192 and induction rows of the same runs): mean [95 % interval]; diff: paired vs \"induction\"."
echo
echo "| world | variant | mean success | final success | no take-off | mean success diff | p |"
echo "|---|---|---|---|---|---|---|"
for w in "$@"; do
    awk -F, -v world="$w" "$fmt_awk"'
    NR == 1 { next }
    { v = unq($1) }
    v == "induction" || v == "induction (tuned)" || v == "EBNN n=8192" {
        if (!(v in seen)) { seen[v] = 1; order[++n] = v }
        cell[v, $3] = iv($4, $5, $6); nto[v] = $8 "/" $2
        d[v, $3] = ($9 == "" ? "–" : iv($11, $12, $13)); p[v, $3] = ($9 == "" ? "–" : pv($14)) }
    END { for (i = 1; i <= n; i++) { v = order[i]; k = "mean_test_success"
          printf "| %s | %s | %s | %s | %s | %s | %s |\n", world, v, cell[v, k], cell[v, "final_test_success"],
                 nto[v], d[v, k], p[v, k] } }' \
        "$results/$w/summary.csv"
done

#!/usr/bin/env bash
# The Markdown tables of examples/transfer/README.md from the summaries
# run.sh copied into RESULTS_DIR (<world>-summary.csv: against induction;
# <world>-vs-native-summary.csv: against the native action models). Plain awk.
#
#   table.sh RESULTS_DIR [WORLD...]
set -euo pipefail
results=${1:?usage: table.sh RESULTS_DIR [WORLD...]}
shift
worlds=("$@")
(( ${#worlds[@]} )) || worlds=(moved-goal new-obstacle moved-goal-new-obstacle)

# CSV fields: variant,runs,measure,mean,ci95_lo,ci95_hi,median,never_take_off,
# baseline,pairs,difference,difference_ci95_lo,difference_ci95_hi,wilcoxon_p,wilcoxon_method
fmt_awk='
function unq(s) { gsub(/"/, "", s); return s }
function iv(m, lo, hi) { return sprintf("%.3f [%.3f, %.3f]", m, lo, hi) }
function pv(p) { return p < 0.001 ? "< 0.001" : sprintf("%.3f", p) }'

echo "Per variant: mean over runs [95 % bootstrap interval]; \"no take-off\": runs below 0.1 test success in every episode."
echo
echo "| world | variant | runs | mean success | final success (last 10) | no take-off |"
echo "|---|---|---|---|---|---|"
for w in "${worlds[@]}"; do
    awk -F, -v world="$w" "$fmt_awk"'
    NR == 1 { next }
    { v = unq($1); if (!(v in seen)) { seen[v] = 1; order[++n] = v }
      runs[v] = $2; cell[v, $3] = iv($4, $5, $6); nto[v] = $8 }
    END { for (i = 1; i <= n; i++) { v = order[i]
          printf "| %s | %s | %d | %s | %s | %d/%d |\n", world, v, runs[v],
                 cell[v, "mean_test_success"], cell[v, "final_test_success"], nto[v], runs[v] } }' \
        "$results/$w-summary.csv"
done
echo
echo "Paired over seeds (variant − baseline): mean difference [95 % bootstrap interval], Wilcoxon signed-rank p (two-sided)."
echo
echo "| world | comparison | pairs | mean success diff | p | final success diff | p |"
echo "|---|---|---|---|---|---|---|"
for w in "${worlds[@]}"; do
    # transfer - native from the vs-native summary, then both - induction.
    for file in "$results/$w-vs-native-summary.csv" "$results/$w-summary.csv"; do
        awk -F, -v world="$w" -v native="$([[ $file == *vs-native* ]] && echo 1 || echo 0)" "$fmt_awk"'
        NR == 1 || $9 == "" { next }
        { v = unq($1); b = unq($9)
          if (native && v != "transfer (LOB*)") next
          if (!(v in seen)) { seen[v] = 1; order[++n] = v; base[v] = b }
          pairs[v] = $10; d[v, $3] = iv($11, $12, $13); p[v, $3] = pv($14) }
        END { for (i = 1; i <= n; i++) { v = order[i]
              printf "| %s | %s − %s | %d | %s | %s | %s | %s |\n", world, v, base[v], pairs[v],
                     d[v, "mean_test_success"], p[v, "mean_test_success"],
                     d[v, "final_test_success"], p[v, "final_test_success"] } }' "$file"
    done
done

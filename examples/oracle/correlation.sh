#!/usr/bin/env bash
# Spearman's rho of delta and the slope error per unit, from the
# runs/*-slopes.csv files of slope-diagnostics run folders, for two error
# measures: the absolute |P g - g*| (column slope_error; the runner's
# slope-correlation.csv has the same rho) and the relative |P g - g*| / |g*|
# (examples with g* = 0 left out), which does not grow with the true slope's
# size. Plain sort + awk (ties get their mean rank).
#
#   correlation.sh LABEL RUN_DIR STEM [LABEL RUN_DIR STEM ...]
#
# STEM: the variant's file stem (runs/STEM-seed<seed>-slopes.csv, e.g.
# ebnn-lob for "EBNN (LOB*)"). Prints one line per LABEL: units, mean rho and a 95 % t-interval over units
# for both measures.
set -euo pipefail

# rank COLUMN: reads "id x y" lines, appends the mean rank of column COLUMN.
rank() {
    sort -g -k"$1","$1" | awk -v c="$1" '
    { line[NR] = $0; v[NR] = $c }
    END {
        for (i = 1; i <= NR; ) {
            j = i; while (j < NR && v[j + 1] == v[i]) j++
            for (k = i; k <= j; k++) print line[k], (i + j) / 2
            i = j + 1
        }
    }'
}

# rho of columns 2 and 3 of "id x y" lines.
spearman() {
    rank 2 | rank 3 | awk '
    { rx[NR] = $4; ry[NR] = $5; sx += $4; sy += $5 }
    END {
        if (NR < 2) { print "nan"; exit }
        mx = sx / NR; my = sy / NR
        for (i = 1; i <= NR; i++) { a += (rx[i] - mx) * (ry[i] - my); b += (rx[i] - mx) ^ 2; c += (ry[i] - my) ^ 2 }
        print (b > 0 && c > 0) ? a / sqrt(b * c) : "nan"
    }'
}

# mean and 95 % t-interval of the numbers on stdin (t quantiles for df <= 40, else 1.96).
interval() {
    awk '
    BEGIN { split("12.706 4.303 3.182 2.776 2.571 2.447 2.365 2.306 2.262 2.228 2.201 2.179 2.160 2.145 2.131 2.120 2.110 2.101 2.093 2.086 2.080 2.074 2.069 2.064 2.060 2.056 2.052 2.048 2.045 2.042 2.040 2.037 2.035 2.032 2.030 2.028 2.026 2.024 2.023 2.021", t, " ") }
    $1 != "nan" { x[++n] = $1; s += $1 }
    END {
        if (n == 0) { printf "0,,,"; exit }
        m = s / n; for (i = 1; i <= n; i++) v += (x[i] - m) ^ 2
        h = n > 1 ? (n - 1 <= 40 ? t[n - 1] : 1.96) * sqrt(v / (n - 1) / n) : 0
        printf "%d,%.4f,%.4f,%.4f", n, m, m - h, m + h
    }'
}

echo "label,units,rho_abs_mean,rho_abs_lo,rho_abs_hi,units_rel,rho_rel_mean,rho_rel_lo,rho_rel_hi"
while (($# >= 3)); do
    label=$1 dir=$2 stem=$3
    shift 3
    abs=() rel=()
    for f in "$dir"/runs/"$stem"-seed*-slopes.csv; do
        abs+=("$(awk -F, 'NR > 1 { print NR, $5, $7 }' "$f" | spearman)")
        rel+=("$(awk -F, 'NR > 1 && $8 > 0 { print NR, $5, $7 / $8 }' "$f" | spearman)")
    done
    echo "$label,$(printf '%s\n' "${abs[@]}" | interval),$(printf '%s\n' "${rel[@]}" | interval)"
done

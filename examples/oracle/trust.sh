#!/usr/bin/env bash
# Which slopes a variant trusts: from the runs/STEM-seed*-slopes.csv of a
# slope-diagnostics run folder, the share of examples with alpha > 0.5 and
# the median true slope norm |g*| and slope error e of those and of the
# examples with alpha <= 0.5 (all units pooled). Plain sort + awk.
#
#   trust.sh RUN_DIR STEM      (STEM e.g. ebnn-lob or oracle)
set -euo pipefail
dir=${1:?usage: trust.sh RUN_DIR STEM} stem=${2:?usage: trust.sh RUN_DIR STEM}
median() { sort -g | awk '{ a[NR] = $1 } END { print NR ? a[int((NR + 1) / 2)] : "nan" }'; }
rows() { tail -q -n +2 "$dir"/runs/"$stem"-seed*-slopes.csv; }
total=$(rows | wc -l)
high=$(rows | awk -F, '$6 > 0.5' | wc -l)
echo "examples,share_alpha_gt_0.5,median_true_norm_trusted,median_error_trusted,median_true_norm_other,median_error_other"
echo "$total,$(awk -v h="$high" -v t="$total" 'BEGIN { printf "%.3f", t ? h / t : 0 }')\
,$(rows | awk -F, '$6 > 0.5 { print $8 }' | median),$(rows | awk -F, '$6 > 0.5 { print $7 }' | median)\
,$(rows | awk -F, '$6 <= 0.5 { print $8 }' | median),$(rows | awk -F, '$6 <= 0.5 { print $7 }' | median)"

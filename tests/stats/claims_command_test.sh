#!/usr/bin/env bash
# `ebnn claims` end to end: a tiny real run (examples/configs/quick.json cut
# to 4 episodes, 3 seeds, a 20-example domain theory, one test world), then
# the claims command on it: the CSV (its header, one row per variant x
# baseline and per reference, ratios without p), the Markdown table, and
# exit code 2 with the file and JSON path for a bad claims file, a missing
# variant, an incomplete run folder and a missing run folder. Baselines from
# another run folder (baseline_run); the cup example's claims.csv rows
# appended by --rows, and refused rows files. The speed-up and the examples
# to a level agree with examples/paper/summarize.sh's.
#   claims_command_test.sh EBNN
set -euo pipefail
ebnn=${1:?usage: claims_command_test.sh EBNN}
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-claims-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$ebnn" run "$src/examples/configs/quick.json" --out "$work/runs/quick" --quiet --threads 1 \
    --episodes 4 --seeds 1,2,3 \
    --set domain_theory.examples_per_action=20 --set domain_theory.test_examples_per_action=20 \
    --set domain_theory.params.epochs=2 --set evaluation.test_starts=5 \
    --set 'evaluation.conditions=[{"name":"far goal","params":{"goal":{"center":[8,2]}}}]' > /dev/null ||
    fail "ebnn run"

cat > "$work/claims.json" <<'JSON'
{"claims": [
  {"id": "faster", "figure": "Fig. 13", "source": "Thrun 1995, Fig. 13", "claim": "EBNN learns faster",
   "run": "quick", "variants": ["EBNN (LOB*)"], "baselines": ["induction"],
   "measure": {"name": "mean_test_success"}, "expect": "greater"},
  {"id": "reach", "figure": "Fig. 13", "source": "Mitchell 1997, ch. 12", "claim": "fewer episodes to 50 %",
   "run": "quick", "variants": ["EBNN (LOB*)"], "baselines": ["induction"],
   "measure": {"name": "episodes_to_level", "level": 0.5, "window": 1}, "expect": "less", "margin": 1, "reference": 4},
  {"id": "speedup", "figure": "Fig. 16", "source": "Thrun 1995, Fig. 16", "claim": "speed-up > 1",
   "run": "quick", "variants": ["EBNN (LOB*)"], "baselines": ["induction"],
   "measure": {"name": "speedup", "levels": [0.2, 0.5]}, "expect": "greater"},
  {"id": "far-goal", "figure": "Sec. 4.2", "source": "Thrun 1995, Sec. 4.2", "claim": "> 10 % elsewhere",
   "run": "quick", "variants": ["EBNN (LOB*)", "induction"], "reference": 0.1,
   "measure": {"name": "condition_success", "condition": "far goal"}, "expect": "greater"}
]}
JSON
"$ebnn" claims "$work/claims.json" --runs "$work/runs" --out "$work/claims.csv" --markdown "$work/claims.md" \
    > "$work/out.txt" || fail "ebnn claims: $(cat "$work/out.txt")"
header=$(head -1 "$work/claims.csv")
[[ $header == claim_id,figure,source,claim,run,measure,expect,margin,variant,baseline,variant_runs,variant_mean,* ]] ||
    fail "CSV header: $header"
# faster 1, reach 1 + 1 reference, speedup 1, far-goal 2 references.
(( $(wc -l < "$work/claims.csv") == 7 )) || fail "rows: $(cat "$work/claims.csv")"
grep -q '^speedup,.*,ratio,3,' "$work/claims.csv" || fail "speed-up row: $(grep ^speedup "$work/claims.csv")"
grep -q '^reach,.*,"episodes_to_level(level=0.5,window=1)",less,1,' "$work/claims.csv" || fail "measure column"
grep -q '^far-goal,.*,induction,= 0.1,3,' "$work/claims.csv" || fail "reference row: $(cat "$work/claims.csv")"
awk -F, 'NR > 1 { v = $NF; if (v != "holds" && v != "does not hold" && v != "inconclusive") exit 1 }' \
    "$work/claims.csv" || fail "verdict column"
grep -q '^| figure | claim | variant | baseline | statistic \[95 % CI\] | paired difference \[95 % CI\] | p | verdict |$' \
    "$work/claims.md" || fail "Markdown header: $(head -1 "$work/claims.md")"
(( $(grep -c '^|' "$work/claims.md") == 8 )) || fail "Markdown rows: $(cat "$work/claims.md")"
grep -q 'faster' "$work/out.txt" || fail "printed table: $(cat "$work/out.txt")"
! ls -a "$work" | grep -q tmp || fail "temporary file left behind"

refused() {  # refused NEEDLE ARGS...: exit code 2 and NEEDLE on stderr
    local needle=$1; shift
    set +e
    "$ebnn" claims "$@" 2> "$work/err" > /dev/null; local rc=$?
    set -e
    (( rc == 2 )) || fail "exit $rc for $*: $(cat "$work/err")"
    grep -qF -- "$needle" "$work/err" || fail "no '$needle' in: $(cat "$work/err")"
}
sed 's/"expect": "greater"}/"expect": "bigger"}/' "$work/claims.json" > "$work/bad.json"
refused "bad.json: does not match its schema" "$work/bad.json" --runs "$work/runs" --out "$work/x.csv"
refused "at /claims/0/expect" "$work/bad.json" --runs "$work/runs" --out "$work/x.csv"
sed 's/"baselines": \["induction"\],/"baselines": ["induction (tuned)"],/' "$work/claims.json" > "$work/tuned.json"
refused "tuned.json: /claims/0/baselines/0: run folder $work/runs/quick has no variant 'induction (tuned)'" \
    "$work/tuned.json" --runs "$work/runs" --out "$work/x.csv"
refused "claims.json: /claims/0/run: $work/elsewhere/quick: not a run folder" \
    "$work/claims.json" --runs "$work/elsewhere" --out "$work/x.csv"
cp -r "$work/runs/quick" "$work/runs/half"
sed -i 's/"state": "complete"/"state": "running"/' "$work/runs/half/status.json"
sed 's/"run": "quick"/"run": "half"/' "$work/claims.json" > "$work/half.json"
refused "half: the run is not complete (status.json says 'running'" "$work/half.json" --runs "$work/runs" --out "$work/x.csv"
[[ ! -e $work/x.csv ]] || fail "a refused claims file wrote its CSV"

# The cup example's rows (examples/cup/cup-claims.csv, its claims.csv)
# follow the claims file's, unchanged, in the CSV and the Markdown table.
cup="$src/examples/cup/cup-claims.csv"
"$ebnn" claims "$work/claims.json" --runs "$work/runs" --out "$work/rows.csv" --markdown "$work/rows.md" \
    --rows "$cup" > "$work/out.txt" || fail "ebnn claims --rows: $(cat "$work/out.txt")"
cup_rows=$(( $(wc -l < "$cup") - 1 ))
(( cup_rows > 0 )) || fail "no rows in $cup"
(( $(wc -l < "$work/rows.csv") == 7 + cup_rows )) || fail "rows with --rows: $(cat "$work/rows.csv")"
[[ $(head -7 "$work/rows.csv") == "$(cat "$work/claims.csv")" ]] || fail "the claims file's rows changed"
[[ $(tail -n "$cup_rows" "$work/rows.csv") == "$(tail -n +2 "$cup")" ]] || fail "cup rows changed: $(cat "$work/rows.csv")"
(( $(grep -c '^| cup (Mitchell & Thrun 1993) |' "$work/rows.md") == cup_rows )) || fail "Markdown: $(cat "$work/rows.md")"
grep -qF "$cup_rows row(s) from $cup" "$work/out.txt" || fail "printed: $(cat "$work/out.txt")"
grep -q '^  cup-small-n ' "$work/out.txt" || fail "printed table: $(cat "$work/out.txt")"
# A rows file that is not claims.csv: exit 2, the file and the line, no output.
printf 'id,figure,source,claim,variant,measure,baseline,value\n' > "$work/old.csv"
refused "old.csv: line 1: not the claims.csv header" "$work/claims.json" --runs "$work/runs" --out "$work/x.csv" \
    --rows "$work/old.csv"
sed '3s/,holds$/,maybe/' "$cup" > "$work/bad-verdict.csv"
refused "bad-verdict.csv: line 3: column 'verdict': 'maybe' is not a verdict" "$work/claims.json" --runs "$work/runs" \
    --out "$work/x.csv" --rows "$cup" --rows "$work/bad-verdict.csv"
[[ ! -e $work/x.csv ]] || fail "a refused rows file wrote its CSV"

# Baselines from another run folder: a copy of the same runs, so the same
# variant against itself there differs by exactly 0 on every seed.
cp -r "$work/runs/quick" "$work/runs/copy"
cat > "$work/cross.json" <<'JSON'
{"claims": [
  {"id": "cross", "figure": "Fig. 17", "source": "Thrun 1995, Fig. 17", "claim": "as well as elsewhere",
   "run": "quick", "baseline_run": "copy", "variants": ["EBNN (LOB*)"], "baselines": ["EBNN (LOB*)"],
   "measure": {"name": "mean_test_success"}, "expect": "equal"}
]}
JSON
"$ebnn" claims "$work/cross.json" --runs "$work/runs" --out "$work/cross.csv" > "$work/out.txt" ||
    fail "ebnn claims cross: $(cat "$work/out.txt")"
grep -qF 'cross,Fig. 17,"Thrun 1995, Fig. 17",as well as elsewhere,quick,mean_test_success,equal,0.05,EBNN (LOB*),copy/EBNN (LOB*),3,' \
    "$work/cross.csv" || fail "cross-folder row: $(cat "$work/cross.csv")"
grep -q '^cross,.*,difference,3,0,0,0,0,1,none,holds$' "$work/cross.csv" || fail "cross-folder pairs: $(cat "$work/cross.csv")"
sed 's/"baseline_run": "copy"/"baseline_run": "nowhere"/' "$work/cross.json" > "$work/nowhere.json"
refused "nowhere.json: /claims/0/baseline_run: $work/runs/nowhere: not a run folder" "$work/nowhere.json" \
    --runs "$work/runs" --out "$work/x.csv"
sed 's/"baseline_run": "copy"/"baseline_run": "quick"/' "$work/cross.json" > "$work/same.json"
refused "same.json: /claims/0/baselines/0: 'EBNN (LOB*)' is also one of the variants" "$work/same.json" \
    --runs "$work/runs" --out "$work/x.csv"

# The same numbers as summarize.sh (fig16.csv, fig15-reach.csv) on a run
# named like the paper's, where the two variants learn differently.
"$ebnn" run "$src/examples/configs/quick.json" --out "$work/paper/fig15" --quiet --threads 1 \
    --episodes 8 --seeds 1,2,3 \
    --set domain_theory.examples_per_action=20 --set domain_theory.test_examples_per_action=20 \
    --set domain_theory.params.epochs=2 --set evaluation.test_starts=5 \
    --set 'variants=[{"name":"induction","arbitration":{"policy":"induction"}},{"name":"EBNN n=20","arbitration":{"policy":"static","alpha":1}}]' \
    > /dev/null || fail "ebnn run fig15"
bash "$src/examples/paper/summarize.sh" "$work/paper" "$work/tables" > /dev/null || fail "summarize.sh"
cat > "$work/speedup.json" <<'JSON'
{"claims": [
  {"id": "s", "figure": "Fig. 16", "source": "Fig. 16", "claim": "speed-up", "run": "fig15",
   "variants": ["EBNN n=20"], "baselines": ["induction"], "measure": {"name": "speedup"}, "expect": "greater"},
  {"id": "x", "figure": "Fig. 16", "source": "Fig. 16", "claim": "examples", "run": "fig15",
   "variants": ["EBNN n=20"], "baselines": ["induction"], "measure": {"name": "examples_to_level", "level": 0.2},
   "expect": "less"}
]}
JSON
"$ebnn" claims "$work/speedup.json" --runs "$work/paper" --out "$work/speedup.csv" > /dev/null || fail "claims speed-up"
# Counted from the end: estimate is 7th last, variant_mean 18th last (the measure column may hold commas).
ours=$(awk -F, '/^s,/ { printf "%.3f", $(NF - 6) }' "$work/speedup.csv")
theirs=$(awk -F, '$1 == 20 { print $NF }' "$work/tables/fig16.csv")
[[ -n $ours && $ours == "$theirs" ]] || fail "speed-up $ours, summarize.sh $theirs"
ours=$(awk -F, '/^x,/ { printf "%.1f", $(NF - 17) }' "$work/speedup.csv")
theirs=$(awk -F, '$1 == "EBNN n=20" && $2 == "0.2" { print $6 }' "$work/tables/fig15-reach.csv")
[[ -n $ours && $ours == "$theirs" ]] || fail "examples to 0.2: $ours, summarize.sh $theirs"
echo "claims_command_test: ok"

#!/usr/bin/env bash
# `ebnn run --save-q`, `ebnn evaluate` and `ebnn trajectory` as a user meets
# them: --help; evaluate reproduces the run's own results (exit 0) and says
# when a saved policy does not (exit 1); trajectory draws PNG/SVG and writes
# CSV for simworld and xavier; bad input (not a run folder, no saved Q, an
# unknown variant, seed or condition, a corrupt model file, a bad conditions
# file, a bad --out) exits 2 with a message naming it and writes nothing.
#   policy_commands_test.sh EBNN
set -euo pipefail
ebnn=${1:?usage: policy_commands_test.sh EBNN}
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-policies-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# expect RC PATTERN COMMAND...: COMMAND exits RC and its stderr matches PATTERN.
expect() {
    local rc=$1 pattern=$2; shift 2
    set +e; "$@" > out.txt 2> err.txt; local got=$?; set -e
    (( got == rc )) || fail "$* exited $got, not $rc: $(cat err.txt)"
    [[ -z $pattern ]] || grep -q -- "$pattern" err.txt out.txt || fail "$*: no '$pattern' in: $(cat err.txt out.txt)"
}

for command in evaluate trajectory; do
    "$ebnn" "$command" --help | grep -q RUN_DIR || fail "$command --help"
done
"$ebnn" run --help | grep -q -- --save-q || fail "run --help has no --save-q"

cat > exp.json <<'JSON'
{"name": "policies", "environment": {"plugin": "simworld"},
 "domain_theory": {"plugin": "mlp", "params": {"hidden": [6], "epochs": 5},
                   "examples_per_action": 60, "test_examples_per_action": 20},
 "q_function": {"plugin": "nearest", "params": {"neighbors": 3}},
 "arbitration": {"policy": "lob*", "delta_max": 0.05},
 "learner": {"episodes": 4, "slope_clip": 1000},
 "evaluation": {"test_starts": 6, "conditions": [{"name": "moved goal", "params": {"goal": {"center": [2, 8]}}}]},
 "seeds": [1, 2], "threads": 2,
 "variants": [{"name": "EBNN"}, {"name": "induction", "arbitration": {"policy": "induction"}}]}
JSON
"$ebnn" run exp.json --out run --save-q -q > /dev/null || fail "run --save-q"
[[ -f run/runs/ebnn-seed1.q/manifest.json ]] || fail "no saved Q in run/runs/ebnn-seed1.q"
"$ebnn" run exp.json --out plain -q > /dev/null || fail "run without --save-q"
[[ ! -e plain/runs/ebnn-seed1.q ]] || fail "a Q saved without --save-q"

expect 0 "reproduced the run's own test results in 8 of 8" "$ebnn" evaluate run --csv eval.csv
[[ $(wc -l < eval.csv) -eq 9 ]] || fail "eval.csv: $(cat eval.csv)"
expect 0 "" "$ebnn" evaluate run --variant induction --seed 2 --starts 3
grep -q "induction .* 2  training .* 3 " out.txt || fail "--variant --seed --starts: $(cat out.txt)"
echo '{"conditions": [{"name": "far goal", "params": {"goal": {"center": [9, 1]}}}]}' > far.json
expect 0 "far goal" "$ebnn" evaluate run --conditions far.json --seed 1

expect 2 "plain: unit ebnn-seed1 has no saved Q" "$ebnn" evaluate plain
expect 2 "not a run folder" "$ebnn" evaluate "$work"
expect 2 "no variant 'nope'" "$ebnn" evaluate run --variant nope
expect 2 "no seed 9 in this run (seeds: 1, 2)" "$ebnn" evaluate run --seed 9
expect 2 "" "$ebnn" evaluate run --seed -1
echo '{"conditions": [{"name": "x", "params": {"goal": {"centre": [1, 1]}}}]}' > bad.json
expect 2 "bad.json: /conditions/0/params" "$ebnn" evaluate run --conditions bad.json
echo '{"conditions": []}' > empty.json
expect 2 "empty.json" "$ebnn" evaluate run --conditions empty.json

# A saved policy that does not give what the run recorded (here: the record
# changed, as if the policy had): exit 1, naming the difference.
cp -r run changed
awk -F, -v OFS=, 'NR > 1 && $1 == 4 { $4 = 0.123 } { print }' run/runs/induction-seed1.csv > changed/runs/induction-seed1.csv
expect 1 "DIFFERS" "$ebnn" evaluate changed --variant induction --seed 1
# A corrupt model file: refused, named.
models=(changed/runs/induction-seed1.q/action*.model)
printf 'garbage' > "${models[0]}"
expect 2 "$(basename "${models[0]}")" "$ebnn" evaluate changed --variant induction --seed 1

expect 2 "no condition 'nope'" "$ebnn" trajectory run --variant EBNN --seed 1 --condition nope
expect 2 "" "$ebnn" trajectory run --seed 1
expect 2 "must end in .png" "$ebnn" trajectory run --variant EBNN --seed 1 --out t.pdf
[[ ! -e t.pdf && ! -e t.csv ]] || fail "a bad --out wrote something"
if command -v gnuplot > /dev/null; then
    expect 0 "start 0 (reset seed" "$ebnn" trajectory run --variant EBNN --seed 1 --start 0 --start 3 --start 5
    png=run/trajectory-ebnn-seed1.png
    [[ $(head -c 8 "$png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "no PNG at $png"
    head -1 run/trajectory-ebnn-seed1.csv | grep -q "^start,reset_seed,step,x,y,heading,action,reward,event$" ||
        fail "CSV header"
    cut -d, -f1 run/trajectory-ebnn-seed1.csv | sort -u | tr '\n' ' ' | grep -q "0 3 5 start" || fail "CSV starts"
    expect 0 "" "$ebnn" trajectory run --variant induction --seed 2 --condition "moved goal" --out moved.svg
    grep -q "<svg" moved.svg && [[ -s moved.csv ]] || fail "SVG and CSV of a condition"
    ! ls -a . run | grep -q partial || fail "partial file left behind"

    cat > xavier.json <<'JSON'
{"name": "xavier-policies", "environment": {"plugin": "xavier", "params": {"obstacles": {"circles": [{"center": [5, 4.5], "radius": 0.5}]}}},
 "q_function": {"plugin": "nearest", "params": {"neighbors": 3}},
 "arbitration": {"policy": "induction"}, "learner": {"episodes": 3}, "evaluation": {"test_starts": 4},
 "seeds": [1]}
JSON
    "$ebnn" run xavier.json --out xrun --save-q -q > /dev/null || fail "xavier run --save-q"
    expect 0 "reproduced the run's own test results in 1 of 1" "$ebnn" evaluate xrun
    expect 0 "" "$ebnn" trajectory xrun --variant xavier-policies --seed 1 --start 0 --start 1 --out x.png
    [[ -s x.png && -s x.csv ]] || fail "xavier trajectory"
fi
echo "policy_commands_test: ok"

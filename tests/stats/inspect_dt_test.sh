#!/usr/bin/env bash
# `ebnn inspect-dt`: a domain theory trained with the test plugins (toy-env,
# toy-linear) is printed, its slope matrix written as CSV (one row per
# output: the next observation, then the pay-off; one column per input) and
# drawn as a Hinton diagram; a folder that is not a domain theory, an action
# it does not have and an observation of the wrong size are refused (exit 2).
#   inspect_dt_test.sh EBNN TEST_PLUGIN_DIR
set -euo pipefail
ebnn=${1:?usage: inspect_dt_test.sh EBNN TEST_PLUGIN_DIR}
plugins=${2:?usage: inspect_dt_test.sh EBNN TEST_PLUGIN_DIR}
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-inspect-dt-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cat > "$work/exp.json" <<'JSON'
{"environment": {"plugin": "toy-env"},
 "domain_theory": {"plugin": "toy-linear", "examples_per_action": 20, "test_examples_per_action": 20},
 "q_function": {"plugin": "toy-linear"}}
JSON
e() { "$ebnn" --plugin-path "$plugins" "$@"; }
e train-domain-theory "$work/exp.json" --out "$work/dt" > /dev/null || fail "train-domain-theory"
dim=$(grep -o '"observation_dim": *[0-9]*' "$work/dt/manifest.json" | grep -o '[0-9]*$')
e inspect-dt "$work/dt" --action 1 --csv "$work/slopes.csv" --out "$work/slopes.png" > "$work/out.txt" ||
    fail "inspect-dt"
grep -q "predicted pay-off" "$work/out.txt" || fail "no prediction printed: $(cat "$work/out.txt")"
[[ $(wc -l < "$work/slopes.csv") -eq $((dim + 2)) ]] || fail "CSV rows: $(cat "$work/slopes.csv")"
[[ $(head -n 1 "$work/slopes.csv" | awk -F, '{ print NF }') -eq $((dim + 1)) ]] || fail "CSV columns"
[[ $(tail -n 1 "$work/slopes.csv" | cut -d, -f1) == pay-off ]] || fail "last row is not the pay-off"
if command -v gnuplot > /dev/null; then
    [[ -s $work/slopes.png ]] || fail "no Hinton diagram"
fi
obs=$(seq -s, 1 "$dim")
e inspect-dt "$work/dt" --action 0 --observation "$obs" --csv "$work/at.csv" --out "$work/at.svg" > /dev/null ||
    fail "inspect-dt --observation"
expect_error() {  # expect_error TEXT ARGS...: exit code 2 and TEXT in the message
    local text=$1 rc=0
    shift
    e "$@" 2> "$work/err" > /dev/null || rc=$?
    (( rc == 2 )) && grep -q -- "$text" "$work/err" || fail "$*: exit $rc, $(cat "$work/err")"
}
expect_error "not a domain theory folder" inspect-dt "$work" --action 0
expect_error "the domain theory has actions 0 to" inspect-dt "$work/dt" --action 99
expect_error "--observation has $((dim + 1)) values" inspect-dt "$work/dt" --action 0 --observation "$obs,0.5"
echo "inspect_dt_test: ok"

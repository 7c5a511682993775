#!/usr/bin/env bash
# `mpiexec -n 2 ebnn run` against one process (tests/mpi/CMakeLists.txt):
#   1. the run folder's result files are byte-identical to a one-process
#      run's with the same seeds (wall-clock files aside);
#   2. --resume on 2 ranks reruns only the units whose files are missing,
#      and ends with the same files;
#   3. a unit that fails ends every rank with exit code 2, the error printed
#      by the rank where it happened, naming it.
#   run_on_ranks.sh EBNN TEST_PLUGIN_DIR MPIEXEC...   (MPIEXEC: up to the rank count)
set -euo pipefail
ebnn=${1:?usage: run_on_ranks.sh EBNN TEST_PLUGIN_DIR MPIEXEC...}
test_plugins=${2:?}
shift 2
mpiexec=("$@")
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-mpi.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

cat >exp.json <<'JSON'
{
  "name": "ranks",
  "environment": {"plugin": "simworld"},
  "domain_theory": {"plugin": "mlp", "params": {"hidden": [6], "epochs": 20}, "examples_per_action": 60,
                    "test_examples_per_action": 60, "cache_dir": "cache"},
  "q_function": {"plugin": "nearest", "params": {"neighbors": 3}},
  "arbitration": {"policy": "lob*", "delta_max": 0.05},
  "learner": {"episodes": 4, "slope_clip": 1000},
  "evaluation": {"test_starts": 4},
  "seeds": [1, 2, 3],
  "threads": 2,
  "variants": [
    {"name": "EBNN"},
    {"name": "EBNN n=20", "domain_theory": {"examples_per_action": 20}},
    {"name": "induction", "arbitration": {"policy": "induction"}}
  ]
}
JSON

# The files of a run folder that must not depend on where units ran: all
# but the records of time, host, process and command line (and the
# summary's "seconds"). Each run has its own cache, at the same relative
# path ("cache_dir": "cache", from the run's working directory), so that
# each trains its domain theories and records the same path.
compare() {
    local status=0 file
    while IFS= read -r file; do
        if [[ ! -f $2/$file ]]; then echo "MISSING $2/$file"; status=1
        elif ! cmp -s <(grep -v '"seconds": ' "$1/$file") <(grep -v '"seconds": ' "$2/$file"); then
            echo "DIFF $file"; diff "$1/$file" "$2/$file" | head -n 6; status=1
        fi
    done < <(cd "$1" && find . -type f ! -name '*.time.json' ! -name timings.csv ! -name status.json \
                                       ! -name provenance.json | sort)
    local n
    n=$(cd "$1" && find . -type f | wc -l)
    [[ $n -eq $(cd "$2" && find . -type f | wc -l) ]] || { echo "different file counts"; status=1; }
    return $status
}
fail() { echo "run_on_ranks: $*" >&2; exit 1; }

mkdir one two three
(cd one && "$ebnn" run ../exp.json --out ranks --threads 1 -q) >one.log 2>&1 || { cat one.log; fail "one process failed"; }
(cd two && "${mpiexec[@]}" 2 "$ebnn" run ../exp.json --out ranks --threads 1 -q) >two.log 2>&1 ||
    { cat two.log; fail "2 ranks failed"; }
compare one/ranks two/ranks || fail "2 ranks wrote other files than one process"
# One summary on stdout, from the leader.
[[ $(grep -c '^results: ' two.log) -eq 1 ]] || { cat two.log; fail "not one summary"; }

# --resume: the files of two units go; only those two run again.
unit_files=(two/ranks/runs/induction-seed2.* two/ranks/runs/ebnn-seed3.*)
((${#unit_files[@]} >= 2)) || fail "no unit files named like induction-seed2.* in two/ranks/runs"
rm -f "${unit_files[@]}"
touch before-resume
sleep 1
(cd two && "${mpiexec[@]}" 2 "$ebnn" run ../exp.json --out ranks --threads 1 -q --resume) >resume.log 2>&1 ||
    { cat resume.log; fail "--resume on 2 ranks failed"; }
compare one/ranks two/ranks || fail "--resume on 2 ranks wrote other files than one process"
for file in two/ranks/runs/*; do
    case $file in
        */induction-seed2.* | */ebnn-seed3.*) [[ $file -nt before-resume ]] || fail "$file was not rerun" ;;
        *) [[ $file -nt before-resume ]] && fail "$file was recomputed" ;;
    esac
done

# A unit that fails: every rank ends with its exit code (2: an ebnn error).
sed 's/"variants": \[/"variants": [\n    {"name": "broken", "arbitration": {"policy": "induction"}, "q_function": {"plugin": "throwing", "params": {"fit_throws": true}}},/' \
    exp.json >broken.json
set +e
(cd three && "${mpiexec[@]}" 2 "$ebnn" --plugin-path "$test_plugins" run ../broken.json --out ranks --threads 1 -q) \
    >broken.log 2>&1
code=$?
set -e
[[ $code -eq 2 ]] || { cat broken.log; fail "a failing unit: exit code $code, not 2"; }
grep -q 'ebnn: error: rank [01] of 2: .*throwing: loss became NaN' broken.log ||
    { cat broken.log; fail "the error is not reported with its rank"; }
echo "run_on_ranks: 2 ranks wrote the files of one process, resumed, and failed as one"

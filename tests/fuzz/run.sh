#!/usr/bin/env bash
# Runs the libFuzzer targets of a fuzzer build for a bounded time each
# (tests/fuzz/README.md). Each target starts from its committed corpus
# (tests/fuzz/corpus/<target>/) plus the shipped files it reads (configs,
# rule files), which are taken from where they live so they never go stale.
#
# usage: tests/fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET] [TARGET...]
#   targets: experiment_config model_file domain_theory_manifest cup_rules (default: all)
#   EBNN_FUZZ_WORK=DIR   keep the grown corpora (DIR/corpus/<target>) and what was
#                        found (DIR/artifacts/<target>/) there; default: a temporary
#                        folder, kept only when a target failed
#   EBNN_FUZZ_ARGS="..." more libFuzzer flags, e.g. "-jobs=2 -workers=2"
# Exit status: 0 when every target ran its time without a finding, 1 otherwise.
set -euo pipefail
[[ $# -ge 1 ]] || { sed -n '2,13p' "$0"; exit 2; }
build=$(cd "$1" && pwd)
seconds=${2:-60}
shift $(($# >= 2 ? 2 : 1))
targets=("$@")
((${#targets[@]})) || targets=(experiment_config model_file domain_theory_manifest cup_rules)
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)

if [[ -n "${EBNN_FUZZ_WORK:-}" ]]; then
  work=$EBNN_FUZZ_WORK; keep=1
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-fuzz.XXXXXX"); keep=0
fi
mkdir -p "$work"

# Sanitizer settings: stop at the first report, with a symbolized stack.
symbolizer=$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)
[[ -n "$symbolizer" ]] || [[ ! -x /usr/lib/llvm-14/bin/llvm-symbolizer ]] || symbolizer=/usr/lib/llvm-14/bin/llvm-symbolizer
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
[[ -z "$symbolizer" ]] || export ASAN_SYMBOLIZER_PATH=$symbolizer
# Only the build's own plugins (the registry finds <build>/plugins by itself).
unset EBNN_PLUGIN_PATH
export EBNN_SCHEMA_DIR=$src/schemas

# shipped_seeds <target>: the files of the tree a target's input stands for.
shipped_seeds() {
  case $1 in
    experiment_config)
      find "$src/examples/configs" "$src/examples/paper/configs" "$here/seeds" -name '*.json'
      echo "$src/examples/rbf-plugin/experiment.json" ;;
    cup_rules) find "$src/examples/cup" -name '*.rules' ;;
  esac
}
# max_len: well above the largest seed, small enough to keep runs fast.
max_len() {
  case $1 in
    experiment_config) echo 16384 ;;
    model_file) echo 65536 ;;
    *) echo 8192 ;;
  esac
}

failed=()
for t in "${targets[@]}"; do
  exe=$build/bin/fuzz_$t
  [[ -x "$exe" ]] || { echo "fuzz: $exe missing (configure with -DEBNN_BUILD_FUZZERS=ON)" >&2; failed+=("$t"); continue; }
  corpus=$work/corpus/$t artifacts=$work/artifacts/$t/ shipped=$work/shipped/$t
  mkdir -p "$corpus" "$artifacts" "$shipped"
  while IFS= read -r f; do
    [[ -f "$f" ]] && cp "$f" "$shipped/$(echo "${f#"$src"/}" | tr / _)"
  done < <(shipped_seeds "$t")
  dict=()
  [[ ! -f "$here/$t.dict" ]] || dict=(-dict="$here/$t.dict")
  log=$work/$t.log
  echo "== fuzz_$t: ${seconds}s (seeds: $(find "$here/corpus/$t" -type f | wc -l) committed, $(find "$shipped" -type f | wc -l) shipped)"
  # -timeout: an input taking longer is a hang (e.g. an exponential proof);
  # -rss_limit_mb (and with it -malloc_limit_mb): memory a hostile file must not make us take.
  # ${EBNN_FUZZ_ARGS} is split into flags on purpose.
  # shellcheck disable=SC2086
  if "$exe" -max_total_time="$seconds" -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$artifacts" "${dict[@]}" ${EBNN_FUZZ_ARGS:-} \
       "$corpus" "$here/corpus/$t" "$shipped" >"$log" 2>&1; then
    grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' "$log" | tr '\n' ' '; echo
    grep -E "#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE).*cov:" "$log" | tail -n 1 || true
  else
    failed+=("$t")
    echo "fuzz_$t FOUND A PROBLEM; its log ends:"
    tail -n 80 "$log"
    echo "inputs that show it: $(ls "$artifacts")  (in $artifacts)"
  fi
done

if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]}; logs, corpora and crash inputs are in $work"
  exit 1
fi
((keep)) || rm -rf "$work"
echo "fuzz: ${#targets[@]} targets ran ${seconds}s each without a finding"

#!/usr/bin/env bash
# End-to-end speed: the shipped paper configs Fig. 13 and Fig. 15 timed on 1
# and 2 threads, and the scaling run (bench/configs/scaling-induction.json:
# induction with the nearest Q for 1,000 episodes) with the growth exponent
# of the per-episode time in the number of stored transitions (growth.py).
# With --old, the same on another build, side by side (ABAB order).
#
#   bash bench/e2e.sh [--build DIR] [--old DIR] [--only fig13,fig15,scaling] [--threads 1,2] [--out DIR]
#
# Domain theories are trained once, before the timed runs, into the output
# folder's cache (one per build), so the times are those of learning.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
new=$repo/build old="" only=fig13,fig15,scaling threads=1,2 out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) new=$(realpath "$2"); shift 2 ;;
    --old) old=$(realpath "$2"); shift 2 ;;
    --only) only=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --out) out=$(realpath -m "$2"); shift 2 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "e2e.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
out=${out:-$(mktemp -d)}
mkdir -p "$out"
sides=(new); [[ -n $old ]] && sides=(new old)
build_of() { [[ $1 == new ]] && echo "$new" || echo "$old"; }
want() { [[ ,$only, == *,$1,* ]]; }

# run SIDE NAME CONFIG THREADS [ebnn run options...]: prints "wall cpu" seconds
run() {
  local side=$1 name=$2 config=$3 t=$4; shift 4
  local ebnn dir; ebnn=$(build_of "$side")/bin/ebnn dir=$out/$side/$name-t$t
  rm -rf "$dir"
  local extra=(); "$ebnn" run --help | grep -q -- --overwrite && extra=(--overwrite)
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$ebnn" run "$config" --out "$dir" --threads "$t" --quiet "${extra[@]}" "$@" \
    > "$out/$side-$name-t$t.log" 2>&1 || { echo "e2e.sh: $side $name failed, see $out/$side-$name-t$t.log" >&2; exit 1; }
  awk '{printf "%.2f %.2f\n", $1, $2 + $3}' "$out/time"
}

configs=()
want fig13 && configs+=(fig13)
want fig15 && configs+=(fig15)
for side in "${sides[@]}"; do  # train the domain theories once per build
  for c in "${configs[@]}"; do run "$side" "warm-$c" "$repo/examples/paper/configs/$c.json" 2 --episodes 1 --seeds 1 > /dev/null; done
done
printf "%-8s %-7s %8s %9s %9s %s\n" config threads side wall_s cpu_s "(new/old wall, cpu)"
for c in "${configs[@]}"; do
  for t in ${threads//,/ }; do
    declare -A wall=() cpu=()
    for side in "${sides[@]}" "${sides[@]}"; do  # ABAB: each side twice, the faster run kept
      read -r w u < <(run "$side" "$c" "$repo/examples/paper/configs/$c.json" "$t")
      if [[ -z ${wall[$side]:-} ]] || awk "BEGIN{exit !($w < ${wall[$side]})}"; then wall[$side]=$w cpu[$side]=$u; fi
    done
    for side in "${sides[@]}"; do
      ratio=""
      [[ $side == old ]] && ratio=$(awk "BEGIN{printf \"(%.3f, %.3f)\", ${wall[new]}/${wall[old]}, ${cpu[new]}/${cpu[old]}}")
      printf "%-8s %-7s %8s %9s %9s %s\n" "$c" "$t" "$side" "${wall[$side]}" "${cpu[$side]}" "$ratio"
    done
  done
done
if want scaling; then
  for side in "${sides[@]}"; do
    read -r w u < <(run "$side" scaling "$repo/bench/configs/scaling-induction.json" 1)
    echo "scaling ($side): $w s wall, $u s CPU; $(python3 "$repo/bench/growth.py" "$out/$side/scaling-t1" --csv "$out/$side-scaling.csv")"
  done
fi
echo "run folders and logs: $out"

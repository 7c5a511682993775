#!/usr/bin/env bash
# Exact k-nearest-neighbour search: the nearest plugin's index (k-d tree,
# scan, and the plugin's automatic choice) vs scikit-learn's KDTree,
# BallTree and brute force, on the same data, side by side in one run.
#
#   bash bench/nearest_search.sh [--build-dir DIR] [--seconds S] [--sizes LIST] [--out FILE]
#
# Builds ebnn-nearest-search-bench in DIR (default build/), writes the data
# sets to a temporary folder, runs both sides (scikit-learn from Debian's
# python3-sklearn, installed with apt-get when missing and run as root) and
# prints one table: ns per query, and the ratio plugin / best scikit-learn
# method (below 1: the plugin is faster). CSV to FILE (default DIR/nearest-search.csv).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$repo/build" seconds=0.3 sizes=1000,10000,100000 out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build=$(realpath -m "$2"); shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --sizes) sizes=$2; shift 2 ;;
    --out) out=$(realpath -m "$2"); shift 2 ;;
    -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "nearest_search.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
out=${out:-$build/nearest-search.csv}
py=/usr/bin/python3
if ! "$py" -c 'import sklearn' 2>/dev/null; then
  if [[ $(id -u) -eq 0 ]]; then DEBIAN_FRONTEND=noninteractive apt-get install -y python3-sklearn >&2
  else echo "nearest_search.sh: install Debian's python3-sklearn" >&2; exit 1; fi
fi
[[ -f $build/CMakeCache.txt ]] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --target ebnn-nearest-search-bench -j "${JOBS:-2}"
data=$(mktemp -d)
trap 'rm -rf "$data"' EXIT
"$build/bin/ebnn-nearest-search-bench" --seconds "$seconds" --sizes "$sizes" --data-dir "$data" --csv "$data/ebnn.csv" >&2
"$py" "$repo/bench/knn_peer.py" "$data" --seconds "$seconds" > "$data/sklearn.csv"
"$py" - "$data/ebnn.csv" "$data/sklearn.csv" "$out" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1]))) + list(csv.DictReader(open(sys.argv[2])))
cells = {}
for r in rows:
    cells.setdefault((r["set"], int(r["dims"]), int(r["points"])), {})[r["method"]] = float(r["query_ns"])
methods = ["plugin", "tree", "scan", "sk-kdtree", "sk-balltree", "sk-brute"]
with open(sys.argv[3], "w") as f:
    f.write("set,dims,points," + ",".join(methods) + ",plugin_over_best_sklearn\n")
    print(f"{'set':<9} {'dims':>4} {'points':>7} " + " ".join(f"{m:>11}" for m in methods) + "  plugin/best-sk")
    for key in sorted(cells):
        c = cells[key]
        best = min(c[m] for m in methods if m.startswith("sk-"))
        ratio = c["plugin"] / best
        f.write(",".join(map(str, key)) + "," + ",".join(f"{c[m]:.1f}" for m in methods) + f",{ratio:.3f}\n")
        print(f"{key[0]:<9} {key[1]:>4} {key[2]:>7} " + " ".join(f"{c[m]:>11.0f}" for m in methods) + f"  {ratio:>14.2f}")
print("ns per query (median CPU time), k = 3, 1000 queries; plugin/best-sk < 1: the plugin is faster")
PY

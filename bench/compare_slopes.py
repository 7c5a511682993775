#!/usr/bin/env python3
"""Compare two builds of ebnn-slopes-bench in one session.

Runs OLD and NEW alternately (ABBA order, so drifts of the machine hit both
alike) for --rounds rounds, and prints per cell the median time per step of
each side, the median and range of the per-round ratios NEW / OLD (above 1:
NEW is slower), and the ratio of the fastest samples.

    python3 bench/compare_slopes.py OLD_BINARY NEW_BINARY [--rounds 6] [--seconds 0.5]
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile


def run(binary, seconds, extra, out):
    subprocess.run([binary, "--seconds", str(seconds), "--csv", out, *extra], check=True,
                   stdout=subprocess.DEVNULL)
    with open(out, newline="") as f:
        return {(r["world"], r["q"], r["op"]): (float(r["ns_per_step"]), float(r["min_ns_per_step"]))
                for r in csv.DictReader(f)}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--rounds", type=int, default=6)
    p.add_argument("--seconds", type=float, default=0.5)
    p.add_argument("--filter", default="")
    p.add_argument("--plugin-path", help="load both sides' plugins from this folder, so that only the core differs")
    a = p.parse_args()
    extra = (["--filter", a.filter] if a.filter else []) + (["--plugin-path", a.plugin_path] if a.plugin_path else [])
    old, new = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "rows.csv")
        for i in range(a.rounds):
            order = [("old", a.old), ("new", a.new)] if i % 2 == 0 else [("new", a.new), ("old", a.old)]
            for side, binary in order:
                (old if side == "old" else new).append(run(binary, a.seconds, extra, out))
            print(f"round {i + 1}/{a.rounds} done", file=sys.stderr)
    print("per cell: median over rounds of the median ns/step of each side; new/old = median of the per-round")
    print("ratios (min, max); fastest = the same for each round's fastest sample (least disturbed by other jobs)")
    print(f"{'cell':<30} {'old ns/step':>12} {'new ns/step':>12} {'new/old':>8} {'min':>6} {'max':>6} {'fastest':>8}")
    medians, fastest = [], []
    for cell in old[0]:
        ratios = [n[cell][0] / o[cell][0] for o, n in zip(old, new)]
        fast = statistics.median(n[cell][1] / o[cell][1] for o, n in zip(old, new))
        medians.append(statistics.median(ratios))
        fastest.append(fast)
        print(f"{'/'.join(cell):<30} {statistics.median(o[cell][0] for o in old):12.1f} "
              f"{statistics.median(n[cell][0] for n in new):12.1f} {statistics.median(ratios):8.3f} "
              f"{min(ratios):6.3f} {max(ratios):6.3f} {fast:8.3f}")
    print(f"geometric mean over cells: new/old {statistics.geometric_mean(medians):.3f}, "
          f"fastest {statistics.geometric_mean(fastest):.3f}")

if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Per-episode cost against stored transitions, from one run folder of one
variant and seed: reads each episode's steps (episodes.csv) and wall time
(timings.csv, or episodes.csv's seconds column in v0.1 run folders), and fits
seconds = c * N^b by least squares on log-log over the episodes whose memory
holds at least --from transitions (N = transitions stored before the
episode's replay: the sum of steps so far).

    growth.py RUN_DIR [--from 1000] [--csv OUT]
"""
import argparse
import csv
import math
import os


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--from", dest="start", type=int, default=1000)
    ap.add_argument("--csv")
    args = ap.parse_args()
    episodes = rows(os.path.join(args.run_dir, "episodes.csv"))
    timings_path = os.path.join(args.run_dir, "timings.csv")
    seconds = [float(r["seconds"]) for r in (rows(timings_path) if os.path.exists(timings_path) else episodes)]
    stored, points = 0, []
    for e, s in zip(episodes, seconds):
        stored += int(e["steps"])
        points.append((stored, s))
    if args.csv:
        with open(args.csv, "w") as f:
            f.write("episode,stored_transitions,seconds\n")
            for i, (n, s) in enumerate(points, 1):
                f.write(f"{i},{n},{s}\n")
    fit = [(math.log(n), math.log(s)) for n, s in points if n >= args.start and s > 0]
    if len(fit) < 10:
        raise SystemExit(f"growth.py: only {len(fit)} episodes with >= {args.start} stored transitions")
    mx = sum(x for x, _ in fit) / len(fit)
    my = sum(y for _, y in fit) / len(fit)
    b = sum((x - mx) * (y - my) for x, y in fit) / sum((x - mx) ** 2 for x, _ in fit)
    print(f"episodes {len(points)}, stored transitions {points[0][0]}..{points[-1][0]}; "
          f"fitted over {len(fit)} episodes with N >= {args.start}: seconds ~ N^{b:.2f}; "
          f"total {sum(s for _, s in points):.1f} s")


if __name__ == "__main__":
    main()

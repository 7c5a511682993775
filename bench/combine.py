#!/usr/bin/python3
"""Join ebnn-bench's and torch_peer.py's CSVs into one table with the ratio
EBNN time / PyTorch time per cell (< 1: EBNN is faster), print it, and write
it as CSV. Also prints the geometric mean of the ratio per operation."""
import argparse
import csv
import math
import os
import platform
import sys


def read(path, side):
    rows = {}
    try:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                if r.get("side") != side:
                    sys.exit(f"combine: {path}: expected side '{side}', got {r.get('side')!r}")
                rows[(r["net"], int(r["batch"]), r["op"])] = r
    except OSError as e:
        sys.exit(f"combine: cannot read {path}: {e}")
    if not rows:
        sys.exit(f"combine: {path}: no rows")
    return rows


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--ebnn", required=True, help="CSV written by ebnn-bench --csv")
    p.add_argument("--torch", required=True, help="CSV written by torch_peer.py --csv")
    p.add_argument("--out", required=True, help="combined CSV to write")
    p.add_argument("--note", action="append", default=[], help="extra header line (repeatable)")
    a = p.parse_args()

    ebnn, torch = read(a.ebnn, "ebnn"), read(a.torch, "torch")
    keys = [k for k in ebnn if k in torch]  # ebnn-bench's order
    missing = sorted(set(ebnn) ^ set(torch))
    if not keys:
        sys.exit("combine: the two CSVs share no cell")

    print(f"machine: {cpu_model()}, nproc {os.cpu_count()}, {platform.system()} {platform.release()}")
    for n in a.note:
        print(n)
    print("median ns per example; ratio = EBNN / PyTorch (< 1: EBNN faster)")
    head = f"{'net':<14} {'batch':>6} {'op':<14} {'EBNN ns/ex':>12} {'torch ns/ex':>12} {'ratio':>8}  torch method"
    print(head)
    print("-" * len(head))
    by_op = {}
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["net", "batch", "op", "ebnn_ns_per_example", "torch_ns_per_example", "ratio",
                    "ebnn_samples", "torch_samples", "ebnn_method", "torch_method"])
        last_net = None
        for k in keys:
            e, t = ebnn[k], torch[k]
            en, tn = float(e["ns_per_example"]), float(t["ns_per_example"])
            ratio = en / tn
            by_op.setdefault(k[2], []).append(ratio)
            if last_net is not None and k[0] != last_net:
                print()
            last_net = k[0]
            print(f"{k[0]:<14} {k[1]:>6} {k[2]:<14} {en:>12.1f} {tn:>12.1f} {ratio:>8.4f}  {t['method']}")
            w.writerow([k[0], k[1], k[2], f"{en:.3f}", f"{tn:.3f}", f"{ratio:.5f}", e["samples"],
                        t["samples"], e["method"], t["method"]])
    print()
    print("geometric mean of the ratio per operation:")
    for op, rs in by_op.items():
        g = math.exp(sum(math.log(r) for r in rs) / len(rs))
        print(f"  {op:<14} {g:8.4f}  (EBNN {1 / g:.1f}x faster)" if g < 1 else
              f"  {op:<14} {g:8.4f}  (PyTorch {g:.1f}x faster)")
    if missing:
        print(f"note: {len(missing)} cell(s) measured on one side only: "
              + ", ".join("/".join(map(str, m)) for m in missing[:5]))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()

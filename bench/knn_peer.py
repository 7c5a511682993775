#!/usr/bin/env python3
"""scikit-learn's exact k-nearest-neighbour queries on the data sets that
ebnn-nearest-search-bench wrote (--data-dir): KDTree, BallTree (leaf_size 40,
scikit-learn's default) and brute force, single-threaded, median CPU time
per query over repeated batch queries. Prints CSV rows like the C++ side.

    knn_peer.py DATA_DIR [--k 3] [--seconds 0.3]
"""
import argparse
import glob
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before numpy loads BLAS
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
from sklearn.neighbors import BallTree, KDTree, NearestNeighbors  # noqa: E402


def measure(run, examples, seconds):
    """Median CPU ns per example over samples filling `seconds` (>= 3 samples)."""
    run()  # warm-up
    samples, start = [], time.process_time()
    while len(samples) < 3 or time.process_time() - start < seconds:
        t = time.process_time()
        run()
        samples.append((time.process_time() - t) * 1e9 / examples)
    return float(np.median(samples))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data_dir")
    ap.add_argument("--k", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=0.3)
    args = ap.parse_args()
    print("set,dims,points,method,query_ns,build_ms")
    for path in sorted(glob.glob(os.path.join(args.data_dir, "*.points"))):
        name, d, n = os.path.basename(path)[: -len(".points")].rsplit("-", 2)
        d, n = int(d), int(n)
        points = np.fromfile(path, dtype="<f8").reshape(n, d)  # column-major d x n = row-major n x d
        queries = np.fromfile(path[: -len(".points")] + ".queries", dtype="<f8").reshape(-1, d)
        builders = {
            "sk-kdtree": lambda: KDTree(points, leaf_size=40),
            "sk-balltree": lambda: BallTree(points, leaf_size=40),
            "sk-brute": lambda: NearestNeighbors(n_neighbors=args.k, algorithm="brute").fit(points),
        }
        for method, build in builders.items():
            t = time.process_time()
            index = build()
            build_ms = (time.process_time() - t) * 1e3
            if method == "sk-brute":
                run = lambda: index.kneighbors(queries, n_neighbors=args.k)  # noqa: E731
            else:
                run = lambda: index.query(queries, k=args.k)  # noqa: E731
            ns = measure(run, len(queries), args.seconds)
            print(f"{name},{d},{n},{method},{ns:.1f},{build_ms:.3f}", flush=True)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The PyTorch peer of ebnn-bench: the same cells (bench/cases.json), the same
nets (nn.Sequential(Linear, Sigmoid, Linear)), the same timing rule (warm up,
then samples until the budget is spent; median ns per example), on one CPU
thread, in float64 like EBNN unless --dtype float32.

  forward        net(X) under torch.no_grad() on the whole batch
  vjp            one batched torch.autograd.grad(net(X), X, V): per example
                 it is v_i^T J(x_i), random v_i (the forward pass is included,
                 as EBNN's vjp recomputes it too)
  jacobian       all n Jacobians of the batch, by the fastest of (picked per
                 cell by a short trial, named in the 'method' column):
                   rows     one batched backward per output row
                   batched  autograd.grad(..., is_grads_batched=True)
                   vmap     functorch.vmap(functorch.jacrev(net)), if present
  fit_minibatch  one epoch of shuffled mini-batches: per batch the Jacobians
                 with create_graph=True (rows or batched, picked likewise),
                 loss = mean_i ||y_i - t_i||^2 + alpha_i ||J_i - S_i||_F^2,
                 loss.backward() (double backprop), one optimizer step
  fit_fullbatch  the same with one batch of the whole set
"""
import argparse
import csv
import json
import os
import sys
import time
import warnings

import torch

warnings.filterwarnings("ignore")  # functorch / is_grads_batched "beta" notices

try:
    import functorch
except ImportError:  # not every torch build ships it
    functorch = None

HERE = os.path.dirname(os.path.abspath(__file__))


CLOCKS = {"cpu": time.process_time, "wall": time.perf_counter}
clock = CLOCKS["cpu"]


def measure(run, examples, seconds, samples, min_samples):
    """Median and min ns per example on `clock`; mirrors bench/measure.hpp."""
    warm = 0
    w0 = clock()
    while warm < 2 or clock() - w0 < 0.1 * seconds:
        run()
        warm += 1
    per_call = (clock() - w0) / warm
    reps = max(1, round(seconds / max(1, samples) / max(per_call, 1e-9)))
    ns = []
    calls = 0
    t0 = clock()
    while len(ns) < min_samples or clock() - t0 < seconds:
        s = clock()
        for _ in range(reps):
            run()
        ns.append((clock() - s) * 1e9 / (reps * examples))
        calls += reps
    total = clock() - t0
    ns.sort()
    h = len(ns) // 2
    median = ns[h] if len(ns) % 2 else 0.5 * (ns[h - 1] + ns[h])
    return {"median": median, "min": ns[0], "samples": len(ns), "calls": calls, "seconds": total}


def fastest(candidates, trials):
    """Name and function of the candidate with the shortest best-of-`trials` time."""
    best = None
    for name, fn in candidates:
        fn()  # warm-up
        t = min(timed(fn) for _ in range(trials))
        if best is None or t < best[0]:
            best = (t, name, fn)
    return best[1], best[2]


def timed(fn):
    s = clock()
    fn()
    return clock() - s


def make_net(spec, seed, dtype):
    torch.manual_seed(seed)
    return torch.nn.Sequential(
        torch.nn.Linear(spec["input"], spec["hidden"]),
        torch.nn.Sigmoid(),
        torch.nn.Linear(spec["hidden"], spec["output"]),
    ).to(dtype)


def jacobian_rows(net, x, out, create_graph):
    """(n, out, in): one batched backward per output row (rows of J are
    independent across examples, so the batch sum's gradient is per example)."""
    y = net(x)
    rows = [torch.autograd.grad(y[:, k].sum(), x, retain_graph=True, create_graph=create_graph)[0]
            for k in range(out)]
    return y, torch.stack(rows, 1)


def jacobian_batched(net, x, out, create_graph):
    """(n, out, in) by one vmapped backward over the out unit cotangents."""
    y = net(x)
    eye = torch.eye(out, dtype=x.dtype).unsqueeze(1).expand(out, x.shape[0], out)
    g = torch.autograd.grad(y, x, eye, is_grads_batched=True, create_graph=create_graph)[0]
    return y, g.transpose(0, 1)


def jacobian_candidates(net, X, out):
    def with_rows():
        jacobian_rows(net, X.detach().requires_grad_(), out, False)

    def with_batched():
        jacobian_batched(net, X.detach().requires_grad_(), out, False)

    c = [("rows", with_rows), ("batched", with_batched)]
    if functorch is not None:
        vj = functorch.vmap(functorch.jacrev(net))
        c.append(("vmap", lambda: vj(X)))
    return c


def check_jacobians(net, X, out):
    """Every candidate agrees with torch.autograd.functional.jacobian on the
    first examples: a wrong but fast method must not win."""
    ref = torch.stack([torch.autograd.functional.jacobian(net, X[i]) for i in range(min(3, X.shape[0]))])
    x = X.detach().requires_grad_()
    got = {"rows": jacobian_rows(net, x, out, False)[1], "batched": jacobian_batched(net, x, out, False)[1]}
    if functorch is not None:
        got["vmap"] = functorch.vmap(functorch.jacrev(net))(X)
    for name, J in got.items():
        if not torch.allclose(J[: ref.shape[0]], ref, rtol=1e-6, atol=1e-8):
            sys.exit(f"torch_peer: the '{name}' Jacobian disagrees with autograd.functional.jacobian")


def fit_epoch_fn(net, data, out, batch_size, jac, cfg):
    X, T, S, A = data
    n = X.shape[0]
    if cfg["optimizer"] == "adam":
        opt = torch.optim.Adam(net.parameters(), lr=cfg["learning_rate"])
    else:
        opt = torch.optim.SGD(net.parameters(), lr=cfg["learning_rate"], momentum=0.9)

    def epoch():
        perm = torch.randperm(n)
        for s in range(0, n, batch_size):
            idx = perm[s:s + batch_size]
            x = X[idx].requires_grad_()
            y, J = jac(net, x, out, True)
            loss = (((y - T[idx]) ** 2).sum(1) + A[idx] * ((J - S[idx]) ** 2).sum((1, 2))).mean()
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()

    return epoch


def run_cell(spec, n, op, cases, budget, dtype, seed):
    g = torch.Generator().manual_seed(seed)
    net = make_net(spec, seed, dtype)
    i, o = spec["input"], spec["output"]
    X = torch.rand(n, i, generator=g, dtype=dtype)
    if op == "forward":
        def run():
            with torch.no_grad():
                net(X)
        return measure(run, n, *budget), "no_grad forward"
    if op == "vjp":
        V = torch.randn(n, o, generator=g, dtype=dtype)

        def run():
            x = X.detach().requires_grad_()
            torch.autograd.grad(net(x), x, V)
        return measure(run, n, *budget), "batched autograd.grad"
    if op == "jacobian":
        check_jacobians(net, X, o)
        name, fn = fastest(jacobian_candidates(net, X, o), 3)
        return measure(fn, n, *budget), name
    cfg = cases["fit"]
    data = (X, 0.5 * torch.randn(n, o, generator=g, dtype=dtype),
            0.1 * torch.randn(n, o, i, generator=g, dtype=dtype),
            torch.full((n,), float(cfg["slope_weight"]), dtype=dtype))
    bs = n if op == "fit_fullbatch" else cfg["batch_size"]
    candidates = [(name, fit_epoch_fn(net, data, o, bs, jac, cfg))
                  for name, jac in (("rows", jacobian_rows), ("batched", jacobian_batched))]
    name, fn = fastest(candidates, 1)
    return measure(fn, n, *budget), f"double backprop ({name}) + {cfg['optimizer']}, batch_size={bs}"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--cases", default=os.path.join(HERE, "cases.json"))
    p.add_argument("--csv", help="also write the rows as CSV to this file")
    p.add_argument("--quick", action="store_true", help="short budget per cell")
    p.add_argument("--seconds", type=float, help="timed seconds per cell (overrides the cases file)")
    p.add_argument("--filter", default="", help="only cells whose 'net/batch/op' contains this text")
    p.add_argument("--clock", choices=sorted(CLOCKS), default="cpu",
                   help="cpu: process CPU time (default; ignores other jobs' load), wall: wall time")
    p.add_argument("--dtype", choices=["float64", "float32"], default="float64")
    a = p.parse_args()
    global clock
    clock = CLOCKS[a.clock]

    with open(a.cases) as f:
        cases = json.load(f)
    t = cases["timing"]
    seconds = a.seconds or (t["quick_seconds_per_cell"] if a.quick else t["seconds_per_cell"])
    budget = (seconds, t["samples_per_cell"], t["min_samples"])
    dtype = getattr(torch, a.dtype)
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)

    print(f"torch_peer: torch {torch.__version__}, {torch.get_num_threads()} thread, {a.dtype}, "
          f"functorch {'yes' if functorch else 'no'}, {seconds:.3g} {a.clock} s per cell, median ns per example")
    print(f"{'net':<14} {'batch':>6} {'op':<14} {'ns/example':>12} {'min ns/ex':>12} {'samples':>8}  method")
    sys.stdout.flush()
    writer = None
    if a.csv:
        out = open(a.csv, "w", newline="")
        writer = csv.writer(out)
        writer.writerow(["side", "net", "batch", "op", "ns_per_example", "min_ns_per_example", "samples",
                         "calls", "seconds", "method"])
    for k, spec in enumerate(cases["nets"]):
        for n in cases["batches"]:
            for op in cases["ops"]:
                key = f"{spec['name']}/{n}/{op}"
                if a.filter not in key:
                    continue
                m, method = run_cell(spec, n, op, cases, budget, dtype, cases["seed"] + 1000 * k + n)
                print(f"{spec['name']:<14} {n:>6} {op:<14} {m['median']:>12.1f} {m['min']:>12.1f} "
                      f"{m['samples']:>8}  {method}", flush=True)
                if writer:
                    writer.writerow(["torch", spec["name"], n, op, f"{m['median']:.3f}", f"{m['min']:.3f}",
                                     m["samples"], m["calls"], f"{m['seconds']:.4f}", method])
                    out.flush()


if __name__ == "__main__":
    main()

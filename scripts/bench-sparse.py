#!/usr/bin/env python3
"""One exact evaluation (V and d) of pglab against SciPy's splu on identical systems.

    pip install numpy scipy        # once
    scripts/bench-sparse.py [--budget SECONDS]

For open fields and perfect mazes of 10 x 10, 20 x 20, 50 x 50 and 100 x 100 (gamma 0.99, a
seeded tabular policy), `examples/dump_system.rs` writes M = I - gamma P_pi over the live
cells, r_pi and e_start, and pglab's V and d; this script times `splu(M)` plus the two
solves M V = r and M^T d = e (median over repeats; building the matrix is not timed), checks
SciPy's V and d against pglab's, and `examples/bench_solve.rs` times pglab's whole
`evaluate` (assembly, factorisation, both solves, Q and A) the same way. It prints the
table, the ratio, the issue's targets and the exponent b of time ~ n^b fitted from 10 x 10
to 100 x 100 (n = live cells). Timings, not tests: nothing here fails on a slow machine.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    import scipy
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla
except ImportError:
    sys.exit("bench-sparse: needs NumPy and SciPy: pip install numpy scipy")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGETS_MS = {20: 0.15, 50: 2.0, 100: 10.0}


def cargo_example(name, *args):
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "pglab-core", "--example", name, "--", *args],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return out.stdout


def median_ms(fn, budget):
    fn()
    times = []
    start = time.perf_counter()
    while len(times) < 7 or (time.perf_counter() - start < budget and len(times) < 20000):
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def fit_exponent(ns, ts):
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=float, default=1.0, help="seconds of repeats per world and solver")
    args = ap.parse_args()
    subprocess.run(
        ["cargo", "build", "--quiet", "--release", "-p", "pglab-core",
         "--example", "dump_system", "--example", "bench_solve"],
        cwd=ROOT, check=True,
    )
    scipy_ms = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path in cargo_example("dump_system", tmp).split():
            with open(path) as f:
                s = json.load(f)
            n = s["n"]
            m = sp.csc_matrix((s["x"], (s["i"], s["j"])), shape=(n, n))
            r, e = np.array(s["r"]), np.array(s["e"])

            def solve():
                lu = spla.splu(m)
                return lu.solve(r), lu.solve(e, trans="T")

            v, d = solve()
            for what, ours, theirs in (("V", s["v"], v), ("d", s["d"], d)):
                rel = np.linalg.norm(np.array(ours) - theirs) / np.linalg.norm(theirs)
                if not rel < 1e-10:
                    sys.exit(f"bench-sparse: {s['world']}: SciPy's {what} differs from pglab's by {rel:.2e}")
            scipy_ms[s["world"]] = median_ms(solve, args.budget)
    ours = [json.loads(line) for line in cargo_example("bench_solve").splitlines() if line.strip()]

    print(f"numpy {np.__version__}, scipy {scipy.__version__} (splu, default COLAMD order); "
          f"pglab `evaluate` (release build), medians of >= 7 runs over ~{args.budget:g} s")
    head = f"{'world':<14}{'live n':>8}{'pglab ms':>10}{'band ms':>10}{'splu ms':>10}{'splu/pglab':>12}{'target':>9}"
    print(head)
    print("-" * len(head))
    for row in ours:
        k = int(row["world"].split()[1].split("x")[0])
        target = TARGETS_MS.get(k)
        mark = "" if target is None else f"< {target:g}" + (" ok" if row["evaluate_ms"] < target else " MISS")
        ratio = scipy_ms[row["world"]] / row["evaluate_ms"]
        print(f"{row['world']:<14}{row['live']:>8}{row['evaluate_ms']:>10.3f}{row['banded_ms']:>10.3f}"
              f"{scipy_ms[row['world']]:>10.3f}{ratio:>11.1f}x{mark:>9}")
    for kind in ("open", "maze"):
        rows = [r for r in ours if r["world"].startswith(kind)]
        ns = [r["live"] for r in rows]
        b_ours = fit_exponent(ns, [r["evaluate_ms"] for r in rows])
        b_band = fit_exponent(ns, [r["banded_ms"] for r in rows])
        b_scipy = fit_exponent(ns, [scipy_ms[r["world"]] for r in rows])
        print(f"{kind}: time ~ n^b from 10x10 to 100x100: pglab b = {b_ours:.2f}, "
              f"band b = {b_band:.2f}, splu b = {b_scipy:.2f}")


if __name__ == "__main__":
    main()

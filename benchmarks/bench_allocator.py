"""Algorithm 1 at the paper's size: the LP route (HiGHS) against the Hungarian algorithm.

    .venv/bin/python benchmarks/bench_allocator.py [--instances 200]
"""
import argparse
import timeit

import numpy as np

from uavdc_core.sim.allocator import allocate, random_weights

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--instances", type=int, default=200)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    for n, m in [(100, 10), (10, 10), (20, 10)]:
        ws = [random_weights(rng, n, m) for _ in range(args.instances)]
        t = {meth: min(timeit.repeat(lambda: [allocate(w, meth) for w in ws], number=1, repeat=3)) / len(ws)
             for meth in ("hungarian", "lp")}
        print(f"N={n:3d} M={m}: hungarian {1e3 * t['hungarian']:.4f} ms, lp {1e3 * t['lp']:.3f} ms, "
              f"hungarian is {t['lp'] / t['hungarian']:.0f}x faster")

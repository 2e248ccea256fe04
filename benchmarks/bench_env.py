"""Environment speed: env steps/s at Table I, random actions, for each scheduler.

    .venv/bin/python benchmarks/bench_env.py [--steps 20000]
"""
import argparse
import time

import numpy as np

from uavdc_core import SystemConfig, UAVDataCollectionEnv


def steps_per_second(scheduler: str, method: str, steps: int, cfg: SystemConfig) -> float:
    env = UAVDataCollectionEnv(cfg, scheduler=scheduler, method=method)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(steps, 3)).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        *_, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20_000)
    args = ap.parse_args()
    cfg = SystemConfig()
    for scheduler, method in [("optimal", "hungarian"), ("optimal", "lp"), ("random", "hungarian"),
                              ("data_aware", "hungarian"), ("gain_aware", "hungarian")]:
        n = args.steps if method == "hungarian" else max(1000, args.steps // 10)
        print(f"{scheduler:>10} ({method:>9}): {steps_per_second(scheduler, method, n, cfg):8.0f} env steps/s")

"""The job graph's executors on the smoke grid, and the cost of planning a cached book.

Computes every job of the smoke book (about 120 models and 150 evaluations) from an empty cache
with the local process pool and with a local Ray instance of the same number of CPUs, checks that
the two caches hold the same numbers, then times ``uavdc jobs plan`` on the filled cache.

    .venv/bin/python benchmarks/bench_jobs.py --workers 2
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from uavdc_core.pipeline import jobs


def fill(executor: str, root: Path, workers: int) -> float:
    env = dict(os.environ, UAVDC_CACHE=str(root), UAVDC_WORKER_STORE=str(root.parent / f"{executor}-store"))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "uavdc_core.pipeline.cli", "jobs", "run", "--profile", "smoke", "--executor",
                    executor, "--workers", str(workers)], env=env, check=True, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        walls = {ex: fill(ex, tmp / ex, args.workers) for ex in ("local", "ray")}
        same = jobs.numbers(tmp / "local") == jobs.numbers(tmp / "ray")
        env = dict(os.environ, UAVDC_CACHE=str(tmp / "local"))
        t0 = time.perf_counter()
        plan = subprocess.run([sys.executable, "-m", "uavdc_core.pipeline.cli", "jobs", "plan", "--profile", "smoke", "--json"],
                              env=env, check=True, capture_output=True, text=True)
        plan_s = time.perf_counter() - t0
    total = json.loads(plan.stdout)[-1]
    print(json.dumps({"workers": args.workers, "local_s": round(walls["local"], 1), "ray_s": round(walls["ray"], 1),
                      "ray_over_local": round(walls["ray"] / walls["local"], 2), "same_numbers": same,
                      "plan_cached_s": round(plan_s, 2), "plan_to_run": total["to_run"], "jobs": total["jobs"]},
                     indent=1))


if __name__ == "__main__":
    main()

"""bf16 autocast against fp32 for the decision transformers: speed, and loss curves that agree.

Trains one method on the profile's SAC dataset with ``precision`` fp32 and bf16 for the same
seeds and steps, and reports the wall time and the action loss L_DT averaged over windows of
the run. bf16 is worth using when it is faster and its loss curve lies within the spread that
the training seed alone causes in fp32.

Run: ``.venv/bin/python benchmarks/bench_dt_precision.py [--method llm_crdt] [--steps 300] [--seeds 0,1]``
(needs the profile's SAC dataset, which page 02 collects). One thread, as every job runs. It names
the CPU family it ran on, and skips bf16 with a message where that CPU only emulates it (40-60x
slower than fp32: no gain to measure).
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

from uavdc_core.pipeline import experiments as ex
from uavdc_core import load_profile, provenance
from uavdc_core.learn.crdt import DTConfig, train_dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--method", default="llm_crdt", choices=("dt", "llm_dt", "llm_crdt"))
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--windows", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(1)
    prof = load_profile(args.profile)
    data = ex.full_dataset(prof, "sac")
    base = prof.section("dt", DTConfig, variant=args.method).replace(steps=args.steps, eval_every=0)
    report: dict[str, dict] = {}
    print(f"CPU family {provenance.cpu_family()}", flush=True)
    precisions = ("fp32", "bf16")
    if not provenance.native_bf16():
        print(f"skipped bf16: {provenance.cpu_family()} only emulates it "
              f"({provenance.bf16_slowdown():.0f}x slower than fp32 per matmul, measured now)", flush=True)
        precisions = ("fp32",)
    for precision in precisions:
        for seed in map(int, args.seeds.split(",")):
            t = time.perf_counter()
            model = train_dt(args.method, data, base.replace(precision=precision), seed=seed,
                             horizon=prof.system.horizon)
            wall = time.perf_counter() - t
            loss = np.array(model.log["losses/action_mse"])
            windows = [round(float(w.mean()), 4) for w in np.array_split(loss, args.windows)]
            report[f"{precision} seed {seed}"] = {"s_per_step": round(wall / args.steps, 3),
                                                  "action_mse by window": windows}
            print(json.dumps(report, indent=1), flush=True)
    fp = [v for k, v in report.items() if k.startswith("fp32")]
    bf = [v for k, v in report.items() if k.startswith("bf16")]
    if not bf:
        return
    last = lambda rs: [r["action_mse by window"][-1] for r in rs]  # noqa: E731
    print(json.dumps({"speed-up": round(np.mean([r["s_per_step"] for r in fp]) / np.mean([r["s_per_step"] for r in bf]), 2),
                      "last-window loss fp32": last(fp), "last-window loss bf16": last(bf)}, indent=1))


if __name__ == "__main__":
    main()

"""SAC-N at other settings on the cpu SAC dataset, scored on validation seeds (the top of training
seed 0's range, never the evaluation seeds): its curve, and its diagnostics at the last step.

    .venv/bin/python benchmarks/bench_sac_n_settings.py                      # the profile's setting
    .venv/bin/python benchmarks/bench_sac_n_settings.py '{"n_critics": 10, "steps": 6000}'
"""
from __future__ import annotations

import argparse
import json
import time

from uavdc_core.pipeline import experiments as ex
from uavdc_core import load_profile
from uavdc_core.learn.agents import validation_seeds
from uavdc_core.learn.baselines import BaselineConfig, train_baseline
from uavdc_core.sim.evaluation import curve_fn, fixed_threads


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("overrides", nargs="?", default="{}", help="baselines fields, as JSON")
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    prof = load_profile(args.profile)
    overrides = json.loads(args.overrides)
    cfg = prof.section("baselines", BaselineConfig, variant="sac_n").replace(**overrides)
    score = curve_fn(prof.system, prof.evaluation.layout_seed, validation_seeds(args.seed, 5))
    t0 = time.perf_counter()
    with fixed_threads(cfg.torch_threads):
        model = train_baseline("sac_n", ex.full_dataset(prof, "sac"), cfg, seed=args.seed, eval_fn=score)
    steps, returns = model.curve
    print(json.dumps({"overrides": overrides, "steps": steps.tolist(), "validation_returns": [round(float(r), 3) for r in returns],
                      "wall_s": round(time.perf_counter() - t0), **{k: round(float(v[-1]), 3) for k, v in model.log.items()}},
                     indent=1))


if __name__ == "__main__":
    main()

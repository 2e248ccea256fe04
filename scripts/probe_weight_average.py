"""Why the decision transformers are scored on averaged weights (dt.ema): train one of them on the
seed-s SAC dataset and score, every ``--every`` steps, both its last iterate and moving averages of its
weights on validation reset seeds (the top of seed s's training range; the book's evaluation episodes
are never touched).

    python scripts/probe_weight_average.py --method llm_dt --seed 2 --steps 1600
    python scripts/probe_weight_average.py --method dt --seed 1 --lr-scale 2

The averages ride along one training run as a callback of its loop (averaging does not change the
training path, see tests/test_dt.py), so each row compares them on the same iterates. Each run is one record of ``--out``
(default book/tuning/weight_average_<profile>.json), replaced atomically after every row, with the
commit, CPU family and precision that made it; a finished run is not repeated.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch

from uavdc_core import load_profile, provenance
from uavdc_core.learn.agents import validation_seeds
from uavdc_core.learn.crdt import Callback, DTConfig, WeightAverage, train_dt
from uavdc_core.pipeline import experiments as ex
from uavdc_core.pipeline.tuning import write_records
from uavdc_core.sim.evaluation import evaluate, fixed_threads, make_env

ROOT = Path(__file__).resolve().parents[1]
VAL_EPISODES = 10


class AverageScores(Callback):
    """The probe as a callback of the training loop (:func:`uavdc_core.learn.crdt.train_dt`): one
    moving average per decay, and every ``every`` steps the scores of the last iterate and of each
    average on validation episodes, written to ``out`` at once."""

    def __init__(self, prof, seed: int, decays: list[float], every: int, out: Path, records: list[dict]):
        self.decays, self.every, self.out, self.records = decays, every, out, records
        self.env = make_env(prof.system, prof.evaluation.layout_seed)
        self.seeds = validation_seeds(seed, VAL_EPISODES)
        self.record: dict = {"rows": []}

    def on_start(self, run) -> None:
        self.averages = {str(d): WeightAverage(run.learner.model, d) for d in self.decays}

    def score(self, run) -> float:
        run.learner.model.eval()
        with fixed_threads(1):
            r = float(np.mean(evaluate(run.trained.controller(), self.env, self.seeds)))
        run.learner.model.train()
        return r

    def on_step(self, run, step: int) -> None:
        for a in self.averages.values():
            a.update()
        if step % self.every:
            return
        row = {"step": step, "last iterate": self.score(run)}
        for name, a in self.averages.items():
            with a.swapped():
                row[f"average {name}"] = self.score(run)
        self.record["rows"].append(row)
        write_records(self.out, self.records)
        print(f"[probe] {run.learner.method} seed {run.trained.seed} step {step}: " +
              ", ".join(f"{k} {v:.3f}" for k, v in row.items() if k != "step"), flush=True)


def probe(profile_name: str, method: str, seed: int, steps: int | None, lr_scale: float, every: int,
          decays: list[float], out: Path, records: list[dict]) -> dict:
    torch.set_num_threads(1)
    prof = load_profile(profile_name)
    cfg = prof.section("dt", DTConfig, method).replace(ema=0.0)  # the probe keeps its own averages
    cfg = cfg.replace(steps=steps or cfg.steps, lr=cfg.lr * lr_scale,
                      lr_backbone=(cfg.lr_backbone or cfg.lr) * lr_scale)
    scores = AverageScores(prof, seed, decays, every, out, records)
    scores.record = {"method": method, "seed": seed, "steps": cfg.steps, "lr_scale": lr_scale, "decays": decays,
                     "validation_seeds": scores.seeds, "dt": cfg.to_dict(), "commit": provenance.commit(),
                     "cpu_family": provenance.cpu_family(), "precision": cfg.precision, "rows": []}
    records.append(scores.record)
    train_dt(method, ex.full_dataset(prof, "sac", seed), cfg, seed, horizon=prof.system.horizon, callbacks=[scores])
    scores.record["done"] = True
    write_records(out, records)
    return scores.record


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--method", choices=("dt", "llm_dt", "llm_crdt"), default="llm_dt")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--steps", type=int, default=None, help="default: the profile's")
    ap.add_argument("--lr-scale", type=float, default=1.0, help="both learning rates times this")
    ap.add_argument("--every", type=int, default=200)
    ap.add_argument("--decays", type=float, nargs="+", default=[0.99, 0.998])
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    if args.every < 1:
        ap.error(f"--every must be a positive number of steps, got {args.every}")
    bad = [d for d in args.decays if not 0 < d < 1]
    if bad:
        ap.error(f"--decays must lie in (0, 1), got {bad}")
    out = args.out or ROOT / "book" / "tuning" / f"weight_average_{args.profile}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    records = json.loads(out.read_text()) if out.is_file() else []
    same = lambda r: (r["method"], r["seed"], r["lr_scale"], r["decays"]) == (args.method, args.seed, args.lr_scale,
                                                                            args.decays)
    if any(same(r) and r.get("done") and (args.steps is None or r["steps"] == args.steps) for r in records):
        print(f"[probe] already in {out}", flush=True)
        return 0
    records = [r for r in records if not (same(r) and not r.get("done"))]  # an interrupted run starts again
    probe(args.profile, args.method, args.seed, args.steps, args.lr_scale, args.every, args.decays, out, records)
    return 0


if __name__ == "__main__":
    sys.exit(main())

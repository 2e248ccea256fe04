"""What the heading seam costs the regression learners (BC, and DT on demand).

The same episodes are written in two action maps: ours, theta = pi a_0 (seam at west), and the
alternative theta = pi (a_0 + 1) (seam at east, where the UAV's start corner needs its headings).
A learner is trained on each version of the profile's SAC dataset, with the same seed and budget,
and evaluated on the fixed evaluation episodes in an environment that uses the matching map. Only
the parametrisation of the heading differs, so the gap is what the seam costs the learner.

Run: ``.venv/bin/python benchmarks/bench_heading_seam.py [--methods bc,dt] [--seeds 0,1,2]``
(needs the profile's SAC dataset, which page 02 collects; about 1 min per BC run, 3-5 per DT run).
"""
from __future__ import annotations

import argparse
import copy
import json
import tempfile
from pathlib import Path
from unittest import mock

import numpy as np
import torch

from uavdc_core.sim import env as env_module
from uavdc_core.pipeline import experiments as ex
from uavdc_core import load_profile
from uavdc_core.sim.evaluation import evaluate, fixed_threads, make_env


def east_seam_control(action, cfg):
    """The alternative map theta = pi (a_0 + 1): east at both ends of a_0."""
    a = np.clip(np.asarray(action, dtype=float).reshape(3), -1.0, 1.0)
    return float((a[0] + 1.0) * np.pi), float((a[1] + 1) / 2 * cfg.v_max), float((a[2] + 1) / 2 * cfg.slot_s)


def to_east_seam(data):
    """The same episodes with a_0 re-expressed in the east-seam map (same heading)."""
    out = copy.copy(data)
    theta = np.mod(data.actions[:, 0].astype(float) * np.pi, 2 * np.pi)
    out.actions = data.actions.copy()
    out.actions[:, 0] = (theta / np.pi - 1.0).astype(np.float32)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--methods", default="bc")
    ap.add_argument("--seeds", default="0,1,2")
    args = ap.parse_args()
    prof = load_profile(args.profile)
    data = ex.full_dataset(prof, "sac")
    ev = prof.evaluation
    report = {}
    for method in args.methods.split(","):
        learner = ex.LEARNERS[method]
        cfg = learner.config(prof, ex.Job(method))
        for seam, d in (("west (ours)", data), ("east", to_east_seam(data))):
            scores = []
            for seed in map(int, args.seeds.split(",")):
                inputs = ex.JobInputs(prof, seed, dataset=d, horizon=prof.system.horizon)
                with fixed_threads(1), mock.patch.object(env_module, "action_to_control",
                                                        east_seam_control if seam == "east" else env_module.action_to_control):
                    with tempfile.TemporaryDirectory() as tmp:
                        learner.impl().train_job(method, cfg, inputs, Path(tmp))
                        policy = learner.impl().load_job(Path(tmp))
                        env = make_env(prof.system, layout_seed=ev.layout_seed)
                        scores.append(float(np.mean(evaluate(policy, env, ev.seeds))))
            report[f"{ex.LABELS[method]}, seam at {seam}"] = {"per seed": [round(s, 3) for s in scores],
                                                             "mean": round(float(np.mean(scores)), 3)}
            print(json.dumps(report, indent=1), flush=True)


if __name__ == "__main__":
    torch.set_num_threads(1)
    main()

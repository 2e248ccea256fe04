"""Tune LLM-CRDT's critic on validation seeds (issue 21): train variants of the profile's LLM-CRDT on
each seed's SAC dataset, score them on reset seeds of the training range that no training, collection
or evaluation ever uses, and record what each critic knows of the returns.

    python scripts/tune_critic.py --profile cpu --seeds 0 1 --workers 2
    python scripts/tune_critic.py --list                      # the variants

Each (variant, seed) is one record of ``--out`` (default book/tuning/critic_<profile>.json), written
atomically as soon as it is done, so an interrupted run resumes where it stopped. Every record names
the commit, the CPU family and the precision that made it. The evaluation seeds of the book are never
touched: the scores come from :func:`uavdc_core.learn.agents.validation_seeds`, the top of each
training seed's range.

Besides the critic's settings, each trained model is flown with four returns asked for (R^_1 of
Algorithm 3): the data's mean, its max (the paper's), 1.1 x its max and the planner's level on the same
validation seeds; the lambda = 0 variant is LLM-DT's model exactly (tests/test_dt.py), so its row is
LLM-DT's.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# name -> the critic's settings (every field named, so a record keeps its meaning when the profile changes)
_PAPER = {"critic_warmup": 0, "critic_precision": "same", "critic_reward_scale": 1.0, "critic_updates": 1, "lam": 1.0}
_WARM = {**_PAPER, "critic_warmup": 2000}
_FP32 = {**_WARM, "critic_precision": "fp32"}
_SCALED = {**_FP32, "critic_reward_scale": 100.0}
VARIANTS: dict[str, dict] = {
    "Algorithm 2": _PAPER,                           # random critics, the DT's precision, rewards as they are
    "warm-up": _WARM,
    "warm-up, fp32 critic": _FP32,
    "warm-up, fp32, rewards x100": _SCALED,
    "warm-up, fp32, x100, lambda 0 (= LLM-DT)": {**_SCALED, "lam": 0.0},
    "warm-up, fp32, x100, lambda 0.3": {**_SCALED, "lam": 0.3},
    "warm-up, fp32, x100, lambda 3": {**_SCALED, "lam": 3.0},
    "warm-up, fp32, x100, 4 critic updates": {**_SCALED, "critic_updates": 4},
}
VAL_EPISODES = 10


def _one(profile_name: str, name: str, seed: int) -> dict:
    import numpy as np
    import torch

    from uavdc_core import HoverPlanner, load_profile, provenance
    from uavdc_core.learn.agents import validation_seeds
    from uavdc_core.learn.crdt import DTConfig, train_dt
    from uavdc_core.pipeline import critic, experiments as ex
    from uavdc_core.sim.evaluation import evaluate, fixed_threads, make_env

    torch.set_num_threads(1)
    prof = load_profile(profile_name)
    cfg = prof.section("dt", DTConfig, "llm_crdt").replace(**VARIANTS[name], eval_every=0)
    data = ex.full_dataset(prof, "sac", seed)
    t0 = time.perf_counter()
    trained = train_dt("llm_crdt", data, cfg, seed=seed, horizon=prof.system.horizon)
    wall = time.perf_counter() - t0
    env = make_env(prof.system, prof.evaluation.layout_seed)
    seeds = validation_seeds(seed, VAL_EPISODES)
    with fixed_threads(1):
        planner = float(np.mean(evaluate(HoverPlanner(), env, seeds)))
        asks = {"mean": float(data.returns.mean()), "max": float(data.returns.max()),
                "1.1 max": 1.1 * float(data.returns.max()), "planner": planner}
        scores = {k: float(np.mean(evaluate(trained.controller(v), env, seeds))) for k, v in asks.items()}
    held = critic.held_out_dataset(prof, "sac", seed)
    evidence = critic.critic_evidence(trained, held)
    trend = critic.critic_trend(trained.log, float(critic.discounted_returns(data, cfg.gamma).mean()))
    return {"variant": name, "seed": seed, "overrides": VARIANTS[name], "dt": cfg.to_dict(), "validation_seeds": seeds,
            "validation_return": scores["max"], "by_target_return": scores, "target_returns": asks,
            "dataset_return": float(data.returns.mean()), "critic": evidence, "critic_trend": trend,
            "train_wall_s": wall, "commit": provenance.commit(), "cpu_family": provenance.cpu_family(),
            "precision": cfg.precision}


def _describe(r: dict) -> str:
    c = r["critic"]
    return (f"validation {r['validation_return']:.3f} (data {r['dataset_return']:.3f}), Q/G {c['q_over_return']:.2f}, "
            f"corr {c['correlation']:.2f}, pull {c['pull']:+.3f}, {r['train_wall_s']:.0f} s")


def main(argv=None) -> int:
    from uavdc_core.pipeline.tuning import run_variants, variant_parser

    ap = variant_parser(__doc__.split("\n\n")[0], VARIANTS, [0, 1])
    args = ap.parse_args(argv)
    out = args.out or ROOT / "book" / "tuning" / f"critic_{args.profile}.json"
    return run_variants(ap, args, VARIANTS, _one, out, "tune_critic", _describe)


if __name__ == "__main__":
    sys.exit(main())

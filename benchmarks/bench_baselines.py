"""Speed and sanity of the offline baselines (BC, TD3+BC, SAC-N) at the cpu profile.

1. Wall time per 1000 gradient steps of each method at the cpu profile's dimensions
   (Table I: obs_dim 202, the profile's batch size and network widths).
2. A sanity figure: each baseline trained on HoverPlanner episodes (the full-knowledge planner,
   ~1.66 MB/J on Table I) and evaluated with ``evaluation.evaluate`` on seeds >= 1_000_000.
   BC should move towards the planner; nothing here is a result of the paper.

Run: ``.venv/bin/python benchmarks/bench_baselines.py [--episodes 150] [--eval-seeds 3]``.
Single-threaded on purpose (a shared 2-core machine); a few minutes in all.
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from uavdc_core import HoverPlanner, load_profile
from uavdc_core.learn.baselines import BASELINES, BaselineConfig, train_baseline
from uavdc_core.pipeline.datasets import OfflineDataset, policy_dataset
from uavdc_core.sim.evaluation import evaluate, make_env


def planner_episodes(env, seeds) -> OfflineDataset:
    """One HoverPlanner episode per reset seed."""
    return policy_dataset(env, HoverPlanner(), seeds, {"behaviour": "HoverPlanner"})


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--episodes", type=int, default=150, help="planner episodes in the dataset")
    ap.add_argument("--timing-steps", type=int, default=300)
    ap.add_argument("--eval-seeds", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--methods", default=",".join(BASELINES))
    args = ap.parse_args()
    torch.set_num_threads(1)

    profile = load_profile(args.profile)
    cfg = profile.section("baselines", BaselineConfig)
    env = make_env(profile.system, profile.evaluation.layout_seed)
    t = time.perf_counter()
    ds = planner_episodes(env, range(args.episodes))
    print(f"dataset: {ds.n_episodes} planner episodes, {len(ds.rewards)} transitions, obs_dim "
          f"{ds.obs_dim}, mean return {ds.returns.mean():.3f} MB/J ({time.perf_counter() - t:.1f} s)")
    seeds = [profile.evaluation.seed_base + i for i in range(args.eval_seeds)]
    planner = evaluate(HoverPlanner(), env, seeds)
    print(f"HoverPlanner on eval seeds {seeds}: {planner.mean():.3f} MB/J")
    methods = args.methods.split(",")

    print(f"\n-- timing: batch {cfg.batch_size}, actor {cfg.actor_layers}x{cfg.actor_hidden}, "
          f"critics {cfg.critic_layers}x{cfg.critic_hidden} {cfg.critic_activation}")
    for name in methods:
        res = train_baseline(name, ds, cfg.replace(steps=args.timing_steps), seed=args.seed)
        print(f"{name:7s} {1000 * res.wall_s / args.timing_steps:6.1f} s / 1000 steps   "
              f"{res.n_trainable:>9,d} trainable parameters")

    print(f"\n-- sanity: {cfg.steps} steps, evaluated every {cfg.eval_every}")
    for name in methods:
        res = train_baseline(name, ds, cfg, seed=args.seed,
                             eval_fn=lambda pol: float(evaluate(pol, env, seeds).mean()))
        steps, returns = res.curve
        mse = res.log["losses/action_mse"]
        print(f"{name:7s} final {returns[-1]:.3f} MB/J (planner {planner.mean():.3f}); "
              f"train {res.wall_s:.1f} s; action MSE {mse[:5].mean():.3f} -> {mse[-5:].mean():.3f}")
        print("        curve " + " ".join(f"{s}:{r:.2f}" for s, r in zip(steps, returns)))


if __name__ == "__main__":
    main()

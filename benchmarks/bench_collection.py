"""Dataset collection rate (env steps/s) of a trained behaviour agent, batched vs one env at a time.

Usage: ``python benchmarks/bench_collection.py [--profile smoke|cpu] [--algo sac|td3] [--episodes N]``.
Trains (or loads from the cache) the profile's behaviour agent, then times
:func:`uavdc_core.pipeline.datasets.rollout` on fresh collection seeds.
"""
from __future__ import annotations

import argparse
import time

import torch

from uavdc_core import load_profile
from uavdc_core.learn.agents import make_behaviour_env, train_behaviour
from uavdc_core.pipeline.datasets import DatasetConfig, collection_seeds, rollout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--profile", default="smoke")
    parser.add_argument("--algo", default="sac", choices=["sac", "td3"])
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    profile = load_profile(args.profile)
    agent = train_behaviour(profile, args.algo)
    cfg = profile.section("dataset", DatasetConfig)
    seeds = collection_seeds(profile, cfg, 0)[: args.episodes]
    mode = "sample" if args.algo == "sac" else "gaussian"
    print(f"profile={profile.name} algo={args.algo} episodes={len(seeds)} agent={agent.cache_key}")
    for batch in sorted({1, cfg.batch_envs}):
        start = time.perf_counter()
        episodes = rollout(agent.model, make_behaviour_env(profile), seeds, mode, cfg.td3_sigma,
                           batch_envs=batch, progress=False)
        wall = time.perf_counter() - start
        steps = sum(len(e["actions"]) for e in episodes)
        print(f"batch_envs={batch:4d}: {steps} steps in {wall:.2f} s = {steps / wall:,.0f} env steps/s")


if __name__ == "__main__":
    main()

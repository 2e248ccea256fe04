"""What a behaviour agent's training costs on each backend: the lean SAC and TD3
(:mod:`uavdc_core.learn.online_rl`) against stable-baselines3's (``behaviour.backend: sb3``).

For each backend and algorithm at a profile's behaviour settings (default ``cpu``), two short
trainings in a throw-away cache, ``learning_starts + short`` and ``learning_starts + long`` env
steps, give the process CPU seconds of one env step of the training phase (their difference over
the steps between them: the random warm-up and the fixed costs cancel), and from it the gradient
phase of one agent at the profile's budget. A cProfile of the longer run splits it between the
gradient steps, the environment and the policy's action. The real agents' CPU seconds, learning
curve evaluations included, are in each job's record.

    .venv/bin/python benchmarks/bench_agents.py                      # cpu profile, 1 thread
    .venv/bin/python benchmarks/bench_agents.py --algos sac --backends lean
"""
from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import time

import torch

from bench_cost import throwaway_folder
from uavdc_core import load_profile, provenance
from uavdc_core.learn import agents

SHARES = {"lean": {"gradient steps": ("online_rl.py:update",), "environment": ("env.py:step",),
                   "policy action": ("online_rl.py:explore",)},
          "sb3": {"gradient steps": ("sac.py:train", "td3.py:train"), "environment": ("env.py:step",),
                  "policy action": ("off_policy_algorithm.py:_sample_action",)}}


def trained_cpu_s(prof, backend: str, algo: str, timesteps: int, profiler: cProfile.Profile | None = None) -> float:
    """CPU seconds of training ``algo`` for ``timesteps`` env steps (no curve points but the first
    and the last), in a throw-away cache."""
    key = "behaviour.sac.total_timesteps" if algo == "sac" else "behaviour.total_timesteps"
    short = load_profile(prof.name, {key: timesteps, "behaviour.eval_every": 10 * timesteps,
                                     "behaviour.backend": backend})
    with throwaway_folder("UAVDC_CACHE"):
        c = time.process_time()
        if profiler is not None:
            profiler.enable()
        agents.train_behaviour(short, algo, seed=0)
        if profiler is not None:
            profiler.disable()
        return time.process_time() - c


def agent_cost(prof, backend: str, algo: str, short: int, long: int) -> dict:
    cfg = prof.section("behaviour", agents.BehaviourConfig, variant=algo)
    start = cfg.learning_starts
    first = trained_cpu_s(prof, backend, algo, start + short)
    pr = cProfile.Profile()
    second = trained_cpu_s(prof, backend, algo, start + long, pr)
    per_step = (second - first) / (long - short)
    cum = {f"{fn[0].rsplit('/', 1)[-1]}:{fn[2]}": v[3] for fn, v in pstats.Stats(pr).stats.items()}
    share = {name: round(sum(v for k, v in cum.items() if any(k.endswith(n) for n in names)) / second, 3)
             for name, names in SHARES[backend].items()}
    return {"cpu_ms_per_env_step": round(1e3 * per_step, 3),
            "gradient_phase_cpu_s": round(per_step * (cfg.total_timesteps - start), 1),
            "total_timesteps": cfg.total_timesteps, "share_of_cpu": share}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--algos", nargs="+", default=list(agents.ALGOS), choices=agents.ALGOS)
    ap.add_argument("--backends", nargs="+", default=list(agents.BACKENDS), choices=agents.BACKENDS)
    ap.add_argument("--short", type=int, default=1000, help="training-phase env steps of the first run")
    ap.add_argument("--long", type=int, default=5000, help="training-phase env steps of the second run")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    prof = load_profile(args.profile)
    report = {"cpu_family": provenance.cpu_family(), "profile": args.profile, "threads": args.threads,
              "agents": {f"{b}/{a}": agent_cost(prof, b, a, args.short, args.long)
                         for a in args.algos for b in args.backends}}
    for a in args.algos:
        if all(f"{b}/{a}" in report["agents"] for b in ("lean", "sb3")):
            lean, sb3 = report["agents"][f"lean/{a}"], report["agents"][f"sb3/{a}"]
            report[f"sb3_over_lean_{a}"] = round(sb3["cpu_ms_per_env_step"] / lean["cpu_ms_per_env_step"], 2)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()

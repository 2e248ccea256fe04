"""Cost of the evaluation protocol: lockstep DT episodes, the keys kept between slots, and the direct
SB3 policy call.

* A decision transformer evaluated on E seeds one episode at a time makes E x T forward passes;
  in lockstep (:func:`uavdc_core.sim.evaluation.evaluate` with a batched controller) it makes T, each
  on E contexts. Both give the same returns.
* With a one-block Llama backbone (the cpu profile's) the controller keeps the block's keys and
  values from slot to slot (:class:`uavdc_core.learn.crdt.sliding.SlidingContext`): timed on the
  budget check's batch of 200 episodes against the full pass every slot, in process CPU seconds.
* A stable-baselines3 agent is evaluated through its policy's ``_predict``; SB3's ``predict``
  re-sets the training mode of every module on each call. Both give the same actions.

    .venv/bin/python benchmarks/bench_evaluation.py               # cpu profile, 1 thread
    .venv/bin/python benchmarks/bench_evaluation.py --episodes 10 --layers 2
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

from uavdc_core import RandomPolicy, load_profile, provenance
from uavdc_core.learn.crdt import train_dt
from uavdc_core.pipeline.datasets import OfflineDataset, policy_dataset
from uavdc_core.sim.evaluation import evaluate, make_env, run_episode


class _PlainPredict:
    """SB3's own ``predict``, hidden behind a wrapper so the evaluation cannot bypass it."""

    def __init__(self, model):
        self.model = model

    def predict(self, obs, deterministic: bool = True):
        return self.model.predict(obs, deterministic=deterministic)


def timed(fn) -> tuple[float, object]:
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--layers", type=int, default=None, help="SmolLM2 blocks (default: the profile's)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--check-episodes", type=int, default=200, help="the lockstep batch of the keys-kept timing")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)

    prof = load_profile(args.profile)
    env = make_env(prof.system, layout_seed=prof.evaluation.layout_seed)
    seeds = [prof.evaluation.seed_base + i for i in range(args.episodes)]
    out: dict[str, object] = {"profile": prof.name, "episodes": args.episodes, "horizon": prof.system.horizon}

    # A DT of the profile's shape (two training steps: evaluation cost does not depend on weights).
    data = policy_dataset(env, RandomPolicy(env.action_space, seed=0), [1, 2])
    from uavdc_core.pipeline.experiments import LEARNERS, Job
    cfg = LEARNERS["llm_crdt"].config(prof, Job("llm_crdt")).replace(steps=2, eval_every=0)
    if args.layers is not None:
        cfg = cfg.replace(n_layers=args.layers)
    dt = train_dt("llm_crdt", data, cfg, seed=0, horizon=prof.system.horizon)
    t_one, one = timed(lambda: [run_episode(env, dt.controller(), s, record=False).episode_return for s in seeds])
    t_lock, lock = timed(lambda: evaluate(dt.controller(), env, seeds))
    out["dt"] = {"layers": dt.backbone_info.n_layers, "context_len": cfg.context_len,
                 "one_at_a_time_s": round(t_one, 2), "lockstep_s": round(t_lock, 2),
                 "speedup": round(t_one / t_lock, 2), "max_return_gap": float(np.max(np.abs(np.subtract(one, lock))))}

    # The budget check's batch in lockstep, process CPU seconds: a one-block backbone's keys and values
    # kept from slot to slot (DTController.keep_keys) against the full pass every slot.
    check = [prof.evaluation.seed_base - 1000 - i for i in range(args.check_episodes)]   # any reset seeds

    def flown(keep: bool):
        ctrl = dt.controller()
        ctrl.keep_keys = keep
        cpu = time.process_time()
        returns = evaluate(ctrl, env, check)
        return time.process_time() - cpu, returns
    t_keep, kept = flown(True)
    t_full, full = flown(False)
    out["dt_keys_kept"] = {"episodes": len(check), "kept_cpu_s": round(t_keep, 2), "full_pass_cpu_s": round(t_full, 2),
                           "speedup": round(t_full / t_keep, 2),
                           "max_return_gap": float(np.max(np.abs(kept - full))),
                           "cpu_family": provenance.cpu_family()}

    from stable_baselines3 import SAC
    from uavdc_core.learn.agents import make_behaviour_env
    sac = SAC("MlpPolicy", make_behaviour_env(prof), seed=0, device="cpu")
    t_plain, plain = timed(lambda: evaluate(_PlainPredict(sac), env, seeds))
    t_direct, direct = timed(lambda: evaluate(sac, env, seeds))
    out["sb3"] = {"predict_s": round(t_plain, 2), "direct_s": round(t_direct, 2),
                  "speedup": round(t_plain / t_direct, 2),
                  "max_return_gap": float(np.max(np.abs(plain - direct)))}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

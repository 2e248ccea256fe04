"""Cost of page 06's contention count along LLM-CRDT's own flights (studies.rb_contention): the
main comparison's models flown on the evaluation episodes in lockstep, as their evaluations fly
(:func:`uavdc_core.pipeline.studies.covered_counts`), against one episode at a time, as the count
flew before (``batch=1``, so that one env held every slot's count).

The models must be in the cache (``$UAVDC_CACHE``): a benchmark of the count, not of training.
Process CPU seconds, ``--threads`` torch threads. ``same_counts``: whether both ways count the same
slots; a bf16 DT's actions move in their last bits with the batch's size, so the flights can part
(the lockstep ones are those its evaluations score).

    UAVDC_CACHE=/path/to/cpu/cache .venv/bin/python benchmarks/bench_contention.py          # cpu, Table I
    UAVDC_CACHE=... .venv/bin/python benchmarks/bench_contention.py --contended             # at M = studies.contended_rbs
"""
from __future__ import annotations

import argparse
import json
import time

import torch

from uavdc_core import load_profile, provenance
from uavdc_core.pipeline import experiments as ex
from uavdc_core.pipeline import studies
from uavdc_core.pipeline.registry import is_cached, tasks


class _OneAtATime:
    """A decision transformer's controller with its batched interface hidden: run_episodes then flies
    its episodes one at a time on the one env."""

    def __init__(self, ctrl):
        self.ctrl = ctrl

    def begin_episode(self, env):
        self.ctrl.begin_episode(env)

    def act(self, obs):
        return self.ctrl.act(obs)

    def observe(self, reward):
        self.ctrl.observe(reward)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--method", default="llm_crdt")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--contended", action="store_true", help="fly at studies.contended_rbs RBs (Fig. 7's second point)")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    p = load_profile(args.profile)
    jobs = [job for _, job in tasks(p, [args.method])]
    missing = [job.seed for job in jobs if not is_cached(p, job, ())]
    if missing:
        raise SystemExit(f"the {args.method} models of seeds {missing} are not in the cache: train the profile first")
    fly = studies.contended_profile(p) if args.contended else p
    policies = [ex.load_policy(ex.train(p, job)) for job in jobs]
    out = {"cpu_family": provenance.cpu_family(), "profile": p.name, "method": args.method, "threads": args.threads,
           "models": len(jobs), "episodes": len(p.evaluation.seeds), "n_rbs": fly.system.n_rbs}
    counts = {}
    for name, wrap in (("one_at_a_time", _OneAtATime), ("lockstep", lambda c: c)):
        t0 = time.process_time()
        counts[name] = studies.covered_counts(fly, [wrap(c) for c in policies])
        out[f"{name}_cpu_s"] = round(time.process_time() - t0, 2)
    out["ratio"] = round(out["one_at_a_time_cpu_s"] / out["lockstep_cpu_s"], 2)
    out["same_counts"] = counts["one_at_a_time"] == counts["lockstep"]
    out["counts"] = counts
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

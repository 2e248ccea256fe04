"""What one plateau model costs, and where a training step's time goes (issue 30's measurements).

For each decision transformer at a profile's settings (default ``cpu``, its per-method budgets):

* the process CPU seconds of one step (median of ``--rounds`` timings of ``--repeats`` steps) and,
  from it, of one whole model: ``steps`` x step + the critics' warm-up (LLM-CRDT) + the compilation
  (``dt.compile``, with a cold Inductor cache);
* the step's FLOPs (the backbone's blocks, the encoder and decoder, and for LLM-CRDT the target DT's
  last-token pass and the critics) against this machine's matmul roofline at the backbone's shapes;
* a ``torch.profiler`` breakdown of the step by phase of Algorithm 2 (sampling, the target DT, the
  critics, the DT's forward, its backward, the optimiser, the soft updates, the weight average) and
  by kind of operator (matmuls, attention, elementwise and casts, optimiser kernels, the rest).

The behaviour agents' cost (SAC, TD3, on either backend) is ``benchmarks/bench_agents.py``'s.

    .venv/bin/python benchmarks/bench_cost.py                       # cpu profile, 1 thread
    .venv/bin/python benchmarks/bench_cost.py --methods dt --rounds 3
    .venv/bin/python benchmarks/bench_cost.py --methods llm_crdt --dt n_layers=8 context_len=20  # a Fig. 8 point

The ``--dt`` shapes measure what a deeper backbone or a longer context costs against the main point's
(registry.ONE_BLOCK_UNITS, the plan's units, is fitted on them).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import tempfile
import time
from collections import defaultdict
from contextlib import contextmanager

import numpy as np
import torch
import yaml

from bench_dt_train import backbone_flops, matmul_flops_per_s, synthetic_dataset, timed
from uavdc_core import load_profile, provenance
from uavdc_core.learn.crdt import CRDTLearner, DTConfig, WeightAverage, returns_to_go, sample_segments

PHASES = ("sample", "td_targets", "critic_update", "dt_actions", "dt_update", "soft_update", "average")
KINDS = {
    "matmul": ("aten::mm", "aten::addmm", "aten::bmm", "aten::matmul", "aten::linear", "aten::baddbmm",
               "mkldnn", "onednn"),
    "attention": ("scaled_dot_product", "aten::_softmax", "aten::softmax", "flash_attention"),
    "optimizer": ("_foreach", "aten::lerp", "adamw", "Optimizer"),
    "casts and copies": ("aten::to", "aten::_to_copy", "aten::copy_", "aten::clone", "aten::contiguous"),
    "elementwise": ("aten::mul", "aten::add", "aten::sub", "aten::div", "aten::silu", "aten::tanh", "aten::pow",
                    "aten::rsqrt", "aten::mean", "aten::sum", "aten::neg", "aten::cat", "aten::where",
                    "aten::layer_norm", "aten::native_layer_norm", "aten::mish", "aten::relu", "aten::exp",
                    "aten::sqrt", "aten::fill_", "aten::zero_", "aten::square", "aten::cumsum", "aten::clamp"),
}


def step_flops(learner: CRDTLearner, tokens: int, B: int) -> float:
    """FLOPs of one training step: the backbone's blocks forward and backward (:func:`backbone_flops`,
    the last block at the K state tokens the decoder reads), the encoder and decoder (2 per weight and
    token forward, 4 backward), and for LLM-CRDT the target DT's pass (forward only, its last block at
    the last state token) and both critics (forward and backward on B x K rows, the target critics
    forward on B)."""
    model, rows = learner.model, tokens // 3   # tokens: B x 3K; the decoder reads B x K
    seen = tokens - B                           # no state token sees a window's last action
    flops = backbone_flops(model, seen, rows=rows)
    heads = sum(p.numel() for p in model.encoder_parameters() + model.decoder_parameters() if p.dim() == 2)
    flops += 6.0 * heads * tokens / 3
    if learner.regularised:
        flops += backbone_flops(model, seen, rows=B, backward=False)
        critic = sum(p.numel() for p in learner.critics.parameters() if p.dim() == 2)
        flops += 6.0 * critic * rows * (learner.cfg.critic_updates + 1) + 2.0 * critic * B
    return flops


@contextmanager
def phases_recorded(learner: CRDTLearner):
    """Wrap the learner's steps of Algorithm 2 in profiler ranges named after them (the learner's own
    code is not touched: the wrappers live on this instance for the block only)."""
    from torch.profiler import record_function
    names = [p for p in PHASES if hasattr(learner, p)]
    held = {p: getattr(learner, p) for p in names}

    def wrap(name, fn):
        def inner(*a, **k):
            with record_function(f"phase::{name}"):
                return fn(*a, **k)
        return inner

    for p in names:
        setattr(learner, p, wrap(p, held[p]))
    try:
        yield
    finally:
        for p in names:
            delattr(learner, p)


def profile_step(learner: CRDTLearner, data, cfg: DTConfig, rng, steps: int) -> dict[str, dict[str, float]]:
    """Self CPU time per step by operator kind, and total CPU time per step by phase (milliseconds)."""
    from torch.profiler import ProfilerActivity, profile, record_function
    rtg = returns_to_go(data)
    average = WeightAverage(learner.model, cfg.ema) if cfg.ema else None

    def one() -> None:
        with record_function("phase::sample"):
            b = learner.batch(sample_segments(data, rtg, cfg.batch_size, cfg.context_len, rng))
        learner.update(b)
        if average:
            with record_function("phase::average"):
                average.update()

    one()
    with phases_recorded(learner), profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(steps):
            one()
    events = prof.key_averages()
    kinds: dict[str, float] = defaultdict(float)
    phases: dict[str, float] = {}
    total = 0.0
    for e in events:
        if e.key.startswith("phase::"):
            phases[e.key.removeprefix("phase::")] = e.cpu_time_total / 1e3 / steps
            continue
        total += e.self_cpu_time_total
        kind = next((k for k, keys in KINDS.items() if any(s in e.key for s in keys)), "other (autograd, python, views)")
        kinds[kind] += e.self_cpu_time_total / 1e3 / steps
    return {"by_kind_ms": {k: round(v, 2) for k, v in sorted(kinds.items(), key=lambda kv: -kv[1])},
            "by_phase_ms": {p: round(phases[p], 2) for p in PHASES if p in phases},
            "profiled_self_ms": round(total / 1e3 / steps, 2)}


@contextmanager
def throwaway_folder(variable: str):
    """The environment variable ``variable`` names a fresh temporary folder inside the block (a cold
    cache); its own value comes back afterwards, also when the block raises."""
    held = os.environ.get(variable)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ[variable] = tmp
        try:
            yield tmp
        finally:
            if held is None:
                os.environ.pop(variable, None)
            else:
                os.environ[variable] = held


def first_steps_cpu_s(step, n: int = 2) -> float:
    """CPU seconds of a compiled learner's first ``n`` steps beyond ``n`` warm steps' cost: the
    compilation, with Inductor's C++ compiler processes counted and its cache cold (a build's first
    job of a method pays it; the later ones find the kernels in the project's cache)."""
    def cpu() -> float:
        kids = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.process_time() + kids.ru_utime + kids.ru_stime

    with throwaway_folder("TORCHINDUCTOR_CACHE_DIR"):
        t = cpu()
        for _ in range(n):
            step()
        first = cpu() - t
    return max(0.0, first - n * timed(step, n, time.process_time))


def method_cost(prof, method: str, repeats: int, rounds: int, profile_steps: int, roofline: dict,
                overrides: dict | None = None) -> dict:
    cfg = prof.section("dt", DTConfig, variant=method).replace(**(overrides or {}))
    system = prof.system
    data = synthetic_dataset(2 + 2 * system.n_devices, system.horizon)
    learner = CRDTLearner(method, cfg, data.obs_dim, 3, system.horizon, rtg_scale=2.0)
    rng, rtg = np.random.default_rng(0), returns_to_go(data)
    average = WeightAverage(learner.model, cfg.ema) if cfg.ema else None

    def step() -> None:
        learner.update(learner.batch(sample_segments(data, rtg, cfg.batch_size, cfg.context_len, rng)))
        if average:
            average.update()

    compile_s = first_steps_cpu_s(step) if cfg.compile else 0.0
    step_s = float(np.median([timed(step, repeats, time.process_time) for _ in range(rounds)]))
    warmup_s = 0.0
    if learner.regularised and cfg.critic_warmup:  # its rate on a few steps: it does not grow with the budget
        n = min(cfg.critic_warmup, 20 * repeats)
        short = CRDTLearner(method, cfg.replace(critic_warmup=n), data.obs_dim, 3, system.horizon, rtg_scale=2.0)
        t = time.process_time()
        short.warm_up_critics(data, np.random.default_rng(1))
        warmup_s = (time.process_time() - t) / n * cfg.critic_warmup
    B, K = cfg.batch_size, cfg.context_len
    flops = step_flops(learner, B * 3 * K, B)
    out = {"steps": cfg.steps, "step_cpu_s": round(step_s, 4), "critic_warmup_cpu_s": round(warmup_s, 1),
           "compile_cpu_s": round(compile_s, 1), "compile": cfg.compile,
           "model_cpu_s": round(cfg.steps * step_s + warmup_s + compile_s, 1), "step_GFLOP": round(flops / 1e9, 1),
           **{f"fraction_of_{k}_roofline": round(flops / step_s / v, 3) for k, v in roofline.items()}}
    if profile_steps:
        out["profile"] = profile_step(learner, data, cfg, rng, profile_steps)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--methods", nargs="+", default=["dt", "llm_dt", "llm_crdt"], choices=("dt", "llm_dt", "llm_crdt"))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=5, help="steps per timing")
    ap.add_argument("--rounds", type=int, default=3, help="timings per method; the median is reported")
    ap.add_argument("--profile-steps", type=int, default=5, help="steps under torch.profiler (0: none)")
    ap.add_argument("--dt", nargs="*", default=[], metavar="FIELD=VALUE",
                    help="DT config fields to override, e.g. n_layers=8 context_len=20 (a study point's shape)")
    args = ap.parse_args()
    if any("=" not in a for a in args.dt):
        ap.error(f"--dt takes FIELD=VALUE pairs (fields of the profile's dt section), got {args.dt}")
    overrides = {k: yaml.safe_load(v) for k, v in (a.split("=", 1) for a in args.dt)}
    torch.set_num_threads(args.threads)
    prof = load_profile(args.profile)
    roofline = {"fp32": matmul_flops_per_s(torch.float32)}
    if provenance.native_bf16():
        roofline["bf16"] = matmul_flops_per_s(torch.bfloat16)
    report = {"cpu_family": provenance.cpu_family(), "profile": args.profile, "threads": args.threads, "dt": overrides,
              "precision": prof.section("dt", DTConfig).precision,
              **{f"matmul_roofline_{k}_TFLOP_per_s": round(v / 1e12, 3) for k, v in roofline.items()},
              "methods": {m: method_cost(prof, m, args.repeats, args.rounds, args.profile_steps, roofline, overrides)
                          for m in args.methods}}
    report["peak_rss_MiB"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()

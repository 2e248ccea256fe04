"""Throughput of one LLM-CRDT training step against the bare backbone's forward + backward.

The ratio shows what Algorithm 2 adds around the LLM: the data encoder and action decoder, the
target-DT forward pass, the twin critics and their targets, two optimisers and the soft updates.
For LLM-CRDT the step is also timed in those parts, each against the bare backbone.
Also reports the peak resident memory of the process, the CPU family and precision it ran with,
and the bare pass against the matmul roofline of this machine at the same FLOPs (an fp32 matmul of
one MLP's shapes, and a bf16 one where the CPU computes bf16 natively), measured in the same run.
bf16 where the CPU only emulates it (40-60x slower than fp32) is refused unless asked for with
``--allow-emulated-bf16``.

    .venv/bin/python benchmarks/bench_dt_train.py                # cpu profile, 1 thread
    .venv/bin/python benchmarks/bench_dt_train.py --threads 2 --method llm_dt
"""
from __future__ import annotations

import argparse
import re
import json
import resource
import time

import numpy as np
import torch

from uavdc_core import load_profile, provenance
from uavdc_core.learn.crdt import CRDTLearner, DTConfig, returns_to_go, sample_segments
from uavdc_core.learn.torch_support import autocast
from uavdc_core.data.offline_data import OfflineDataset


def synthetic_dataset(obs_dim: int, horizon: int, n_episodes: int = 20, seed: int = 0) -> OfflineDataset:
    """Random episodes of the profile's shapes: throughput does not depend on the values."""
    rng = np.random.default_rng(seed)
    eps = [{"observations": rng.random((horizon + 1, obs_dim)), "actions": rng.uniform(-1, 1, (horizon, 3)),
            "rewards": rng.random(horizon) * 5e-3, "terminations": np.zeros(horizon, bool),
            "truncations": np.r_[np.zeros(horizon - 1, bool), True]} for _ in range(n_episodes)]
    return OfflineDataset.from_episodes(eps)


def timed(fn, repeats: int, clock=time.perf_counter) -> float:
    """Seconds per call of ``fn`` on ``clock`` (wall time; ``time.process_time`` for CPU time),
    after one call of warm-up."""
    fn()
    t = clock()
    for _ in range(repeats):
        fn()
    return (clock() - t) / repeats


def breakdown(learner: CRDTLearner, b: dict, repeats: int) -> dict[str, float]:
    """LLM-CRDT's step in its parts (Algorithm 2): the target DT's forward pass (line 7), the
    critics' update (lines 8-9 with their targets) and the DT's forward + backward with the Q
    term (lines 10-11), each timed alone on the same batch."""
    cfg, model, critics = learner.cfg, learner.model, learner.critics
    amp = autocast(cfg.precision, learner.device)
    inputs = (b["returns_to_go"], b["states"], b["actions"], b["timesteps"], b["mask"])

    def target_forward() -> None:
        with torch.no_grad(), amp:
            learner.target_dt.last_action(*inputs)

    def critic_update() -> None:
        with torch.no_grad(), amp:
            a_t = b["actions"][:, -1]
            learner.target_critics(b["states"][:, -1], a_t)
        with amp:
            q = critics(b["states"][:, :-1], b["actions"][:, :-1]).float()
        learner.critic_optim.zero_grad(set_to_none=True)
        q.square().mean().backward()
        learner.critic_optim.step()

    def dt_with_q_term() -> None:
        with amp:
            a_hat = model(*inputs).float()
            q_pi = critics.critics[0](b["states"], a_hat).float()
        loss = (a_hat - b["actions"]).square().mean() - q_pi.mean()
        learner.optim.zero_grad(set_to_none=True)
        loss.backward()
        critics.zero_grad(set_to_none=True)

    return {"target_dt_forward": timed(target_forward, repeats), "critic_update": timed(critic_update, repeats),
            "dt_fwd_bwd_with_q_term": timed(dt_with_q_term, repeats)}


def matmul_flops_per_s(dtype: torch.dtype, repeats: int = 5) -> float:
    """This machine's matmul rate at one SmolLM2 MLP's shapes (1920 x 576 @ 576 x 1536 @ 1536 x 576,
    the cpu profile's B 64 x 3K 30 tokens): the roofline the backbone's pass is measured against."""
    gen = torch.Generator().manual_seed(0)
    x, w1, w2 = (torch.randn(*s, generator=gen).to(dtype) for s in ((1920, 576), (576, 1536), (1536, 576)))
    seconds = timed(lambda: (x @ w1) @ w2, repeats)
    return 2 * 2 * 1920 * 576 * 1536 / seconds


def backbone_flops(model, tokens: int, rows: int | None = None, backward: bool = True) -> float:
    """FLOPs of the backbone's blocks at ``tokens`` tokens: per weight and token 2 forward and, with
    ``backward``, 2 for the gradient of its input and 2 more for its own gradient if it trains (a
    frozen LoRA backbone: about 4; the plain DT, trained in full: 6). A Llama backbone's last block
    runs at the ``rows`` positions the DT reads (:func:`uavdc_core.learn.backbones.hidden_at`; None:
    all of them), but for its key and value projections, which every position needs."""
    named = [(n, p) for n, p in model.transformer.named_parameters()
             if p.dim() == 2 and "embed" not in n and "wte" not in n and "wpe" not in n]
    llama = getattr(model.backbone_info, "family", "") == "llama"
    last = max(int(m.group(1)) for n, _ in named if (m := re.search(r"layers\.(\d+)\.", n))) if llama else None

    def positions(name: str) -> int:
        in_last = llama and f"layers.{last}." in name
        return tokens if rows is None or not in_last or "k_proj" in name or "v_proj" in name else rows

    def per_token(p) -> float:
        return 2.0 + ((4.0 if p.requires_grad else 2.0) if backward else 0.0)

    return float(sum(per_token(p) * p.numel() * positions(n) for n, p in named))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--method", default="llm_crdt", choices=("dt", "llm_dt", "llm_crdt"))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=10, help="steps per timing")
    ap.add_argument("--rounds", type=int, default=5,
                    help="alternate step and bare timings this often; the ratio is the rounds' median")
    ap.add_argument("--precision", default=None, choices=("fp32", "bf16"), help="default: the profile's")
    ap.add_argument("--batch-size", type=int, default=None)
    ap.add_argument("--n-layers", type=int, default=None)
    ap.add_argument("--critic-hidden", type=int, default=None, help="default: the profile's")
    ap.add_argument("--critic-layers", type=int, default=None, help="default: the profile's")
    ap.add_argument("--allow-emulated-bf16", action="store_true",
                    help="time bf16 even where this CPU only emulates it (minutes a step)")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)

    prof = load_profile(args.profile)
    cfg = prof.section("dt", DTConfig)
    changes = {k: v for k, v in {"precision": args.precision, "batch_size": args.batch_size,
                                 "n_layers": args.n_layers, "critic_hidden": args.critic_hidden,
                                 "critic_layers": args.critic_layers}.items() if v is not None}
    cfg = cfg.replace(**changes)
    if cfg.precision == "bf16" and cfg.device != "cuda" and not provenance.native_bf16() and not args.allow_emulated_bf16:
        raise SystemExit(f"skipped: bf16 on {provenance.cpu_family()} is emulated "
                         f"({provenance.bf16_slowdown():.0f}x slower than fp32 per matmul); use --precision fp32, "
                         "or --allow-emulated-bf16 to time it anyway")
    system = prof.system
    data = synthetic_dataset(2 + 2 * system.n_devices, system.horizon)
    learner = CRDTLearner(args.method, cfg, data.obs_dim, 3, system.horizon, rtg_scale=2.0)
    batch = learner.batch(sample_segments(data, returns_to_go(data), cfg.batch_size, cfg.context_len,
                                          np.random.default_rng(0)))

    # The bare backbone (same truncation and adapters) on a batch of the same token shape.
    model = learner.model
    B, K = batch["mask"].shape
    embeds = torch.randn(B, 3 * K, model.hidden, device=learner.device)
    tok_mask = batch["mask"].long().repeat_interleave(3, dim=1)
    position_ids = (tok_mask.cumsum(1) - 1).clamp(min=0)

    def bare() -> None:
        embeds.requires_grad_(True)  # a frozen backbone still back-propagates to its inputs
        with torch.autocast(learner.device.type, dtype=torch.bfloat16, enabled=cfg.precision == "bf16"):
            out = model.transformer(inputs_embeds=embeds, attention_mask=tok_mask,
                                    position_ids=position_ids).last_hidden_state.float()
        out.square().mean().backward()
        model.zero_grad(set_to_none=True)
        embeds.grad = None

    # Step and bare pass alternate, so a slow spell of the machine hits both alike.
    rounds = [(timed(lambda: learner.update(batch), args.repeats), timed(bare, args.repeats))
              for _ in range(args.rounds)]
    step_s = float(np.median([s for s, _ in rounds]))
    bare_s = float(np.median([b for _, b in rounds]))
    ratios = [s / b for s, b in rounds]
    parts = breakdown(learner, batch, args.repeats) if learner.regularised else {}
    info = model.backbone_info
    flops = backbone_flops(model, B * 3 * K)
    roofline = {"fp32": matmul_flops_per_s(torch.float32)}
    if provenance.native_bf16():
        roofline["bf16"] = matmul_flops_per_s(torch.bfloat16)
    report = {
        "cpu_family": provenance.cpu_family(),
        "profile": args.profile, "method": args.method, "threads": args.threads, "precision": cfg.precision,
        "backbone": f"{info.name} {info.n_layers}/{info.n_layers_full} layers, d={info.hidden}",
        "critics": f"{cfg.critic_layers} x {cfg.critic_hidden}",
        "batch": {"B": B, "K": K, "tokens": 3 * K},
        "step_s": round(step_s, 4), "samples_per_s": round(B / step_s, 1),
        "bare_backbone_fwd_bwd_s": round(bare_s, 4), "bare_samples_per_s": round(B / bare_s, 1),
        "overhead_ratio": round(float(np.median(ratios)), 2),
        "overhead_ratio_range": [round(min(ratios), 2), round(max(ratios), 2)],
        **{f"{k}_s": round(v, 4) for k, v in parts.items()},
        **{f"{k}_over_bare": round(v / bare_s, 2) for k, v in parts.items()},
        "bare_backbone_GFLOP": round(flops / 1e9, 1),
        **{f"matmul_roofline_{k}_TFLOP_per_s": round(v / 1e12, 3) for k, v in roofline.items()},
        **{f"bare_backbone_fraction_of_{k}_roofline": round(flops / bare_s / v, 2) for k, v in roofline.items()},
        "peak_rss_MiB": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
    }
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()

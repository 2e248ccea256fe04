"""Which critics can be trusted to rank actions away from the data (issue 33, item 2): train each
critic variant of :data:`uavdc_core.pipeline.critic_trust.TRUST_VARIANTS` alone on each training seed's
SAC dataset and fly its critic-greedy policy around that seed's SAC agent on validation episodes
(:func:`uavdc_core.pipeline.critic_trust.trust_probe`).

    python scripts/probe_critic_trust.py --profile cpu --seeds 0 1 2 --workers 2
    python scripts/probe_critic_trust.py --list                      # the variants

Each (variant, seed) is one record of ``--out`` (default book/tuning/critic_trust_<profile>.json),
written atomically as soon as it is done, so an interrupted run resumes where it stopped; every record
names the commit and the CPU family that made it. The behaviour agents and datasets come from the
cache (trained first if missing); no DT trains and no evaluation episode is flown.
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _one(profile_name: str, name: str, seed: int) -> dict:
    import torch

    from uavdc_core import load_profile, provenance
    from uavdc_core.pipeline.critic_trust import TRUST_VARIANTS, trust_probe

    torch.set_num_threads(1)
    prof = load_profile(profile_name)
    probe = trust_probe(prof, seed, TRUST_VARIANTS[name])
    return {"variant": name, "seed": seed, "overrides": TRUST_VARIANTS[name], "probe": probe,
            "commit": provenance.commit(), "cpu_family": provenance.cpu_family()}


def _describe(r: dict) -> str:
    p = r["probe"]
    flown = ", ".join(f"{sp}: {v:.3f}" for sp, v in p["returns"].items())
    return (f"{flown}; Q/G {p['q_over_return']:.2f}, TD loss {p['td_loss_last']:.2e}, critics {p['critic_cpu_s']:.0f} "
            "CPU s")


def main(argv=None) -> int:
    from uavdc_core.pipeline.critic_trust import TRUST_VARIANTS
    from uavdc_core.pipeline.tuning import run_variants, variant_parser

    ap = variant_parser(__doc__.split("\n\n")[0], TRUST_VARIANTS, [0, 1, 2])
    args = ap.parse_args(argv)
    out = args.out or ROOT / "book" / "tuning" / f"critic_trust_{args.profile}.json"
    return run_variants(ap, args, TRUST_VARIANTS, _one, out, "critic_trust", _describe, seeds_first=True)


if __name__ == "__main__":
    sys.exit(main())

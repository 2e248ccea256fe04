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

import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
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


def _write(path: Path, records: list[dict]) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(records, indent=1))
    os.replace(tmp, path)


def main(argv=None) -> int:
    from uavdc_core.pipeline.critic_trust import TRUST_VARIANTS

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--variants", nargs="+", default=list(TRUST_VARIANTS), metavar="NAME")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args(argv)
    if args.list:
        for k, v in TRUST_VARIANTS.items():
            print(f"{k!r}: {v}")
        return 0
    unknown = [v for v in args.variants if v not in TRUST_VARIANTS]
    if unknown:
        ap.error(f"--variants: unknown {unknown}; allowed: {list(TRUST_VARIANTS)}")
    out = args.out or ROOT / "book" / "tuning" / f"critic_trust_{args.profile}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    records = json.loads(out.read_text()) if out.is_file() else []
    done = {(r["variant"], r["seed"]) for r in records}
    todo = [(v, s) for s in args.seeds for v in args.variants if (v, s) not in done]
    print(f"[critic_trust] {len(todo)} runs to do, {len(done)} done; writing {out}", flush=True)
    with ProcessPoolExecutor(max(1, args.workers)) as pool:
        futures = {pool.submit(_one, args.profile, v, s): (v, s) for v, s in todo}
        for f in as_completed(futures):
            r = f.result()
            records.append(r)
            _write(out, records)
            p = r["probe"]
            flown = ", ".join(f"{sp}: {v:.3f}" for sp, v in p["returns"].items())
            print(f"[critic_trust] {r['variant']!r} seed {r['seed']}: {flown}; Q/G {p['q_over_return']:.2f}, "
                  f"TD loss {p['td_loss_last']:.2e}, critics {p['critic_cpu_s']:.0f} CPU s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

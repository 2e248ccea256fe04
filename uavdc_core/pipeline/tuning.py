"""The loop that the tuning scripts share (scripts/tune_critic.py, scripts/probe_critic_trust.py):
each (variant, training seed) of a grid is one record of a JSON file in book/tuning/, computed in a
process pool and written atomically as soon as it is done, so an interrupted run resumes where it
stopped. The book reads the records with :func:`~uavdc_core.pipeline.critic.tuning_records`."""
from __future__ import annotations

RESULT_NEUTRAL = True  # runs scripts' grids; no cache entry is computed here

import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any, Callable

__all__ = ["variant_parser", "run_variants", "write_records"]


def variant_parser(description: str, variants: dict[str, dict], seeds: list[int]) -> argparse.ArgumentParser:
    """The scripts' common options: --profile, --seeds, --variants (names of ``variants``), --workers,
    --out, --list."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--profile", default="cpu")
    ap.add_argument("--seeds", type=int, nargs="+", default=seeds)
    ap.add_argument("--variants", nargs="+", default=list(variants), metavar="NAME")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--list", action="store_true")
    return ap


def write_records(path: Path, records: list[dict]) -> None:
    """Replace ``path`` by ``records`` atomically."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(records, indent=1))
    os.replace(tmp, path)


def run_variants(ap: argparse.ArgumentParser, args: argparse.Namespace, variants: dict[str, dict],
                 one: Callable[[str, str, int], dict], out: Path, tag: str, describe: Callable[[dict], str],
                 seeds_first: bool = False) -> int:
    """Every (variant, seed) of ``args`` not yet in ``out``: ``one(profile, variant, seed)`` in a pool
    of ``args.workers`` processes, each record appended to ``out`` as it lands and announced as
    ``[tag] <variant> seed <s>: describe(record)``. ``seeds_first``: all variants of a seed before
    the next seed (so that a stopped run leaves whole seeds)."""
    if args.list:
        for k, v in variants.items():
            print(f"{k!r}: {v}")
        return 0
    unknown = [v for v in args.variants if v not in variants]
    if unknown:
        ap.error(f"--variants: unknown {unknown}; allowed: {list(variants)}")
    out.parent.mkdir(parents=True, exist_ok=True)
    records: list[dict[str, Any]] = json.loads(out.read_text()) if out.is_file() else []
    done = {(r["variant"], r["seed"]) for r in records}
    grid = ([(v, s) for s in args.seeds for v in args.variants] if seeds_first else
            [(v, s) for v in args.variants for s in args.seeds])
    todo = [key for key in grid if key not in done]
    print(f"[{tag}] {len(todo)} runs to do, {len(done)} done; writing {out}", flush=True)
    with ProcessPoolExecutor(max(1, args.workers)) as pool:
        futures = [pool.submit(one, args.profile, v, s) for v, s in todo]
        for f in as_completed(futures):
            r = f.result()
            records.append(r)
            write_records(out, records)
            print(f"[{tag}] {r['variant']!r} seed {r['seed']}: {describe(r)}", flush=True)
    return 0

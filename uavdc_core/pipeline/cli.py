"""The ``uavdc`` command: the book's job graph and its cache, from a shell.

    uavdc jobs plan --profile cpu                      # per method: jobs, cached, core-hours left
    uavdc jobs run --profile cpu                       # compute what is missing, here
    uavdc jobs run --profile full --executor ray --address auto   # ... or on a Ray cluster
    uavdc cache verify                                 # full SHA-256 check of every entry
    uavdc cache gc --keep-profile cpu --keep-profile smoke         # drop what no kept profile uses

``make book PROFILE=<name>`` afterwards finds every job in the cache and only renders.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import argparse
import json
import shutil
import sys
import time
from typing import Sequence

__all__ = ["main"]

_GRAPH_KINDS = ("job-", "eval-", "dataset-", "behaviour-")
"""Entry kinds the job graph accounts for; ``gc`` never touches others (the backbone weights)."""


def _parser() -> argparse.ArgumentParser:
    from .jobs import EXECUTORS

    ap = argparse.ArgumentParser(prog="uavdc", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="group", required=True)

    jobs = sub.add_parser("jobs", help="the job graph of a profile's book").add_subparsers(dest="cmd", required=True)
    plan = jobs.add_parser("plan", help="how many jobs per method, how many cached, core-hours left")
    plan.add_argument("--profile", default="cpu", help="a built-in profile name or a YAML file (default: cpu)")
    plan.add_argument("--json", action="store_true", help="the table as JSON")
    plan.add_argument("--by", default="method", choices=("method", "part"),
                      help="a row per method (default) or per part of the book (the main comparison, each study)")
    run = jobs.add_parser("run", help="compute every missing job")
    run.add_argument("--profile", default="cpu")
    run.add_argument("--executor", default="local", choices=EXECUTORS)
    run.add_argument("--address", default=None,
                     help="Ray cluster address ('auto': the cluster this machine joined); default: a local "
                          "Ray instance")
    run.add_argument("--max-jobs", type=int, default=None, help="stop after this many jobs (with their agents)")
    run.add_argument("--workers", type=int, default=None,
                     help="local processes (default: one per core, at most 4), or CPUs of a local Ray instance")

    c = sub.add_parser("cache", help="the experiment cache ($UAVDC_CACHE)").add_subparsers(dest="cmd", required=True)
    c.add_parser("verify", help="check every entry's files against its manifest")
    gc = c.add_parser("gc", help="delete job-graph entries that no kept profile references")
    gc.add_argument("--keep-profile", action="append", required=True, metavar="PROFILE",
                    help="a profile whose book's entries stay (repeatable)")
    gc.add_argument("--dry-run", action="store_true", help="list what would go, delete nothing")
    return ap


def _jobs_plan(args) -> int:
    from . import jobs

    from .experiments import default_workers

    t0 = time.perf_counter()
    nodes = jobs.book_graph(args.profile)
    rows = jobs.plan(nodes) if args.by == "method" else jobs.plan_by_part(args.profile, nodes)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(jobs.format_plan(rows, f"profile {args.profile}: the jobs of every page of its book "
                                     f"(planned in {time.perf_counter() - t0:.1f} s)"))
        print(jobs.estimate_line([n for n in nodes.values() if not n.cached], default_workers()))
    return 0


def _jobs_run(args) -> int:
    from . import jobs

    nodes = jobs.book_graph(args.profile)
    t0 = time.perf_counter()
    n = jobs.run(nodes, args.executor, workers=args.workers, address=args.address, max_jobs=args.max_jobs)
    left = jobs.plan(nodes)[-1]["to_run"]  # run() marks what it computed
    print(f"ran {n} jobs with the {args.executor} executor in {time.perf_counter() - t0:.0f} s; {left} left to run")
    return 0


def _size(path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def _cache_verify(args) -> int:
    from .. import cache

    root = cache.cache_root()
    names = sorted(cache.entry_names(root))
    bad = [n for n in names if not cache.verify(root / n)]
    for n in bad:
        print(f"corrupt or incomplete: {root / n}")
    print(f"{len(names) - len(bad)} of {len(names)} entries in {root} match their manifests")
    return 1 if bad else 0


def _cache_gc(args) -> int:
    import os

    from .. import cache
    from . import jobs

    keep: set[str] = set()
    for profile in args.keep_profile:
        keep |= jobs.book_keys(profile)
    root = cache.cache_root()
    drop = sorted(n for n in cache.entry_names(root) if n.startswith(_GRAPH_KINDS) and n not in keep)
    freed = 0
    for name in drop:
        freed += _size(root / name)
        if args.dry_run:
            print(f"would delete {name}")
            continue
        gone = root / f".tmp-{name}-{os.getpid()}-gc"  # renamed first: no reader sees half an entry
        os.replace(root / name, gone)
        shutil.rmtree(gone, ignore_errors=True)
    verb = "would free" if args.dry_run else "freed"
    print(f"{len(drop)} entries no profile of {args.keep_profile} references: {verb} {freed / 2**20:.1f} MiB")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    handler = {("jobs", "plan"): _jobs_plan, ("jobs", "run"): _jobs_run,
               ("cache", "verify"): _cache_verify, ("cache", "gc"): _cache_gc}[(args.group, args.cmd)]
    try:
        return handler(args)
    except ValueError as e:  # a bad profile, executor or budget: the message names the field
        print(f"uavdc: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

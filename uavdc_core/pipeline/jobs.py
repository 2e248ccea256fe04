"""The book's job graph: every job of every page (:func:`book_graph`), and :func:`run`, the
executors of :mod:`uavdc_core.pipeline.jobgraph` with the experiments' worker task.

The graph, its costs, its plan and its executors are :mod:`~uavdc_core.pipeline.jobgraph`'s, named
here too; ``uavdc jobs plan`` / ``uavdc jobs run`` (:mod:`uavdc_core.pipeline.cli`) and the pages
use them from here. This module sits on top of the others: it imports the experiments (their
worker task) and the studies (their points), which import the graph's module, not this one.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from . import experiments as ex
from . import jobgraph
from .jobgraph import (EXECUTORS, RATES_FILE, Node, estimate_line, format_plan, graph, numbers, plan,  # noqa: F401
                       rates, record_rate, referenced_keys, run_order, wall_estimate)
from ..profiles import Profile

__all__ = ["Node", "graph", "book_graph", "plan", "plan_by_part", "PART_NAMES", "format_plan", "run", "rates", "EXECUTORS", "referenced_keys",
           "numbers", "wall_estimate", "estimate_line", "RATES_FILE", "record_rate", "run_order"]


def book_graph(profile: str | Profile) -> dict[str, Node]:
    """Every job of every page of the book at ``profile`` (:func:`uavdc_core.pipeline.studies.book_work`)."""
    from .studies import book_work
    return graph(book_work(profile))


PART_NAMES = {"main": "main comparison (pages 02-03)", "sweeps": "system sweeps (Fig. 5)",
              "dataset": "dataset quality and amount (Fig. 6)", "schedulers": "schedulers (Fig. 7)",
              "lora": "LoRA rank (Table II)", "context": "context and backbone (Fig. 8)"}


def plan_by_part(profile: str | Profile, nodes: dict[str, Node] | None = None) -> list[dict]:
    """:func:`plan`'s rows by part of the book (:func:`~uavdc_core.pipeline.studies.book_parts`) and a
    total: each job counts in the first part that asks for it (the main comparison's models are not a
    study's cost), so the parts add up to the plan. An offline job's agent is some part's job too (the
    main comparison trains the main point's agents, each sweep point lists its own), so no node of the
    graph is left out."""
    from ..profiles import load_profile
    from .studies import book_parts
    prof = load_profile(profile)
    nodes = book_graph(prof) if nodes is None else nodes
    owner: dict[str, str] = {}
    for part, items in book_parts(prof).items():
        for item in items:
            owner.setdefault(ex.job_key(load_profile(item[0]), item[1]), part)
    rows = [jobgraph.plan_row("part", PART_NAMES[part], [n for k, n in nodes.items() if owner.get(k) == part])
            for part in PART_NAMES]  # a part whose jobs are all another's reads 0 (the schedulers fly page 03's models)
    return rows + [jobgraph.total_row("part", rows)]


def book_keys(profile: str | Profile) -> set[str]:
    """Every cache entry the book at ``profile`` reads: its graph's (:func:`referenced_keys`) and the
    evaluations its pages add beyond the graph (page 03's Q-guided inference, its candidates' spread and the critic-greedy probe;
    page 06's contended point)."""
    from ..profiles import load_profile
    from .critic import greedy_keys, q_guided_keys
    from .q_candidates import spread_keys
    from .studies import contended_keys
    prof = load_profile(profile)
    return (referenced_keys(book_graph(prof)) | q_guided_keys(prof) | greedy_keys(prof) | spread_keys(prof)
            | contended_keys(prof))


def run(nodes: dict[str, Node], executor: str = "local", workers: int | None = None, address: str | None = None,
        max_jobs: int | None = None, progress: bool = True) -> int:
    """Compute every missing node of ``nodes`` (at most ``max_jobs``; an offline job only with its
    agent) and return how many ran: :func:`uavdc_core.pipeline.jobgraph.run` with the worker task
    :func:`uavdc_core.pipeline.experiments.worker_task`. ``local``: ``workers`` processes of this machine
    (default :func:`uavdc_core.pipeline.experiments.default_workers`; 1 computes them in this
    process, in order); ``ray``: the cluster at ``address`` (None: a local instance with ``workers`` CPUs)."""
    return jobgraph.run(nodes, executor, workers, address, max_jobs, progress, work=ex.worker_task)

"""The book's work as one job graph, and the executors that compute what is missing.

Every point of every figure is a pure, cached job (:mod:`uavdc_core.pipeline.experiments`): a behaviour
agent (TD3 or SAC; the seed-s agent of a profile also collects that profile's seed-s dataset), an
offline learner trained on a dataset, and the job's evaluations under each scheduler. The graph
has one :class:`Node` per distinct job key (a study point whose config equals the main
comparison's is the same node), with

* ``deps``: the agent node that collects the dataset an offline job trains on (none once that
  dataset is cached);
* ``cached``: whether the model, every evaluation it needs and every dataset it collects are in
  the cache;
* ``seconds``: its estimated time on one core, training and the evaluations still missing, from
  the seconds per unit that earlier runs and evaluations recorded (:func:`rates`, :func:`eval_rates`;
  the constants of :mod:`registry` before any).

Two executors compute the missing nodes: ``local`` (a process pool of this machine, the default,
what ``make book`` runs) and ``ray`` (a Ray cluster: each node one task with its resource
request; a worker builds its entries in a private folder and sends them back as an archive, and
only the driver writes the cache). ``uavdc jobs plan`` / ``uavdc jobs run`` (:mod:`uavdc_core.pipeline.cli`)
are their command line.

An executor runs a worker task given to it, ``work(profile, job, evals, collects)``
(:func:`uavdc_core.pipeline.experiments.worker_task`), so that this module sits below the experiments,
whose :func:`~uavdc_core.pipeline.experiments.prefetch` runs the graph; :mod:`uavdc_core.pipeline.jobs`
binds the two for the book.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from .. import cache
from . import registry as reg
from ..profiles import Profile, load_profile
from .rates import (RATE_SCALE, RATES_FILE, EVAL_RATES_FILE, eval_rates, median_rate, rate_rows, rates,  # noqa: F401
                    record_rate)  # (named here too)

__all__ = ["Node", "graph", "plan", "plan_row", "total_row", "format_plan", "run", "rates", "RATE_SCALE", "EXECUTORS", "referenced_keys", "numbers",
           "wall_estimate", "duration_words", "estimate_line", "default_workers", "Work", "RATES_FILE", "record_rate", "run_order"]

EXECUTORS = ("local", "ray")
"""Per-job measured training seconds per unit of budget, appended by the driver (cache root)."""
Work = Callable[..., Any]
"""A worker task, ``work(profile, job, evals, collects)``: train the job, run its evaluations and
collect its datasets (:func:`uavdc_core.pipeline.experiments.worker_task`)."""


@dataclass
class Node:
    """One job of the graph: train ``job`` of ``profile``, run its ``evals`` ((scheduler,
    checkpoint, episode set) triples), and collect the datasets ``collects`` names (dataset key -> the profile
    whose dataset section it follows)."""

    key: str
    profile: Profile
    job: reg.Job
    evals: reg.Evals = ()
    collects: dict[str, Profile] = field(default_factory=dict)
    dataset: str | None = None
    """The key of the dataset an offline job trains on (None for an online job)."""
    deps: set[str] = field(default_factory=set)
    cached: bool = False
    """Whether the model, its evaluations and its datasets are all in the cache."""
    _eval_keys: dict = field(default_factory=dict, repr=False, compare=False)
    trained: bool = False
    """Whether the model is (its evaluations may still be missing: they cost no training)."""
    seconds: float = 0.0
    """Estimated seconds still to spend on one core: its training (none once it is trained) and its
    evaluations not yet in the cache."""

    @property
    def method(self) -> str:
        return self.job.method

    @property
    def checkpoints(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(c for _, c, _ in self.evals))

    def merge(self, schedulers: Iterable[str], checkpoints: Iterable[str]) -> None:
        """Add every scheduler at every checkpoint (two items of one job add their own pairs only)."""
        self.evals = tuple(dict.fromkeys(self.evals + reg.eval_pairs(schedulers, checkpoints)))

    def eval_keys(self) -> list[str]:
        return list(dict.fromkeys(self.keys_by_eval().values()))

    def keys_by_eval(self) -> dict[tuple[str, str, str], str]:
        """Each evaluation's cache key, computed once per evaluation (the plan asks for them three times,
        and each costs a hash of the job's config)."""
        for ev in self.evals:
            if ev not in self._eval_keys:
                self._eval_keys[ev] = reg.eval_keys(self.profile, self.job, self.key, [ev])[0]
        return {ev: self._eval_keys[ev] for ev in self.evals}

    def is_cached(self) -> bool:
        return all(cache.lookup_key(k) is not None for k in [self.key, *self.eval_keys(), *self.collects])


def graph(work: Iterable[tuple], schedulers: Iterable[str] = ("optimal",),
          checkpoints: Iterable[str] = ("last",)) -> dict[str, Node]:
    """The nodes of ``work``: (profile, job[, schedulers[, checkpoints]]) items, as
    :func:`uavdc_core.pipeline.studies.book_work` lists them; the agent of every dataset an
    offline job needs is added (it collects that dataset: the agent of the job's seed, see
    :func:`~uavdc_core.pipeline.experiments.dataset_seed`). Nothing is loaded or trained."""
    from .datasets import dataset_key

    schedulers, checkpoints = tuple(schedulers), tuple(checkpoints)
    nodes: dict[str, Node] = {}

    def add(profile: Profile, job: reg.Job, sched: Iterable[str], ckpt: Iterable[str]) -> Node:
        key = reg.job_key(profile, job)
        if key not in nodes:
            nodes[key] = Node(key, profile, job)
        nodes[key].merge(sched, ckpt)
        return nodes[key]

    for item in work:
        profile, job = load_profile(item[0]), item[1]
        node = add(profile, job, item[2] if len(item) > 2 else schedulers, item[3] if len(item) > 3 else checkpoints)
        if job.method not in reg.ONLINE:
            seed = reg.dataset_seed(job)
            node.dataset = dataset_key(profile, job.dataset, seed)
            agent = add(profile, reg.Job(job.dataset, seed), ("optimal",), ("last",))
            agent.collects.setdefault(node.dataset, profile)
            node.deps.add(agent.key)
    measured, measured_eval = rate_rows(None, None), rate_rows(None, None, EVAL_RATES_FILE)
    for node in nodes.values():
        node.cached = node.is_cached()
        node.trained = node.cached or cache.lookup_key(node.key) is not None
        node.seconds = (0.0 if node.trained else _seconds(node, measured)) + _eval_seconds(node, measured_eval)
    for node in nodes.values():  # a cached dataset is all an offline job needs of its agent
        if node.dataset is not None and cache.lookup_key(node.dataset) is not None:
            node.deps = set()
    return nodes


# -- costs ---------------------------------------------------------------------------------------
def _seconds(node: Node, measured: dict[str, list[tuple[float | None, float, bool]]]) -> float:
    """A node's training seconds: its budget units at the rate measured here (:func:`~.rates.median_rate`),
    else the built-in one."""
    units = reg.budget_units(node.profile, node.job)
    rate = median_rate(measured.get(reg.rate_key(node.profile, node.job), []), units) or reg.builtin_rate(node.profile, node.job)
    return rate * units


def _eval_seconds(node: Node, measured: dict[str, list[tuple[float | None, float, bool]]]) -> float:
    """The seconds of a node's evaluations not yet in the cache: each one's units (:func:`~.registry.eval_units`)
    at the rate measured here on evaluations of about its size (:func:`~.rates.median_rate`: 5 episodes in
    lockstep cost about 4 times as much an episode as 200), else the built-in one."""
    missing: dict[str, int] = {}  # by key: two episode sets may be one entry (a profile without check_episodes)
    for ev, key in node.keys_by_eval().items():
        if key not in missing and cache.lookup_key(key) is None:
            missing[key] = reg.eval_units(node.profile, node.job, len(reg.episode_seeds(node.profile, node.job, ev[2])))
    rows = measured.get(node.method, [])
    return sum(units * (median_rate(rows, units) or reg.SECONDS_PER_EVAL_UNIT[node.method]) for units in missing.values())


# -- the plan ------------------------------------------------------------------------------------
def plan(nodes: dict[str, Node]) -> list[dict[str, Any]]:
    """One row per method (in the paper's order) and a total: jobs, cached, to run, evaluations
    to run, datasets to collect, estimated core-hours remaining."""
    rows = [plan_row("method", reg.LABELS[m], ns) for m in reg.METHODS
            if (ns := [n for n in nodes.values() if n.method == m])]
    return rows + [total_row("method", rows)]


def plan_row(column: str, label: str, ns: list[Node]) -> dict[str, Any]:
    """A plan's row of the nodes ``ns``, named ``label`` in its first ``column``."""
    todo = [n for n in ns if not n.cached]
    return {column: label, "jobs": len(ns), "cached": len(ns) - len(todo), "to_run": len(todo),
            "evaluations": sum(cache.lookup_key(k) is None for n in todo for k in n.eval_keys()),
            "datasets": sum(cache.lookup_key(k) is None for n in todo for k in n.collects),
            "core_hours": sum(n.seconds for n in todo) / 3600}


def total_row(column: str, rows: list[dict[str, Any]]) -> dict[str, Any]:
    return {column: "total", **{k: sum(r[k] for r in rows) for k in
                                ("jobs", "cached", "to_run", "evaluations", "datasets", "core_hours")}}


def format_plan(rows: list[dict[str, Any]], title: str = "") -> str:
    """A plan's rows as a table, grouped by the rows' first column (a method, or a part of the book)."""
    column = next(iter(rows[0])) if rows else "method"
    width = max([10, len(column)] + [len(str(r[column])) for r in rows])
    head = (f"{column:<{width}} {'jobs':>6} {'cached':>7} {'to run':>7} {'evals':>6} {'datasets':>9} "
            f"{'core-h left':>12}")
    lines = [title, head, "-" * len(head)] if title else [head, "-" * len(head)]
    for r in rows:
        if r[column] == "total":
            lines.append("-" * len(head))
        lines.append(f"{r[column]:<{width}} {r['jobs']:>6} {r['cached']:>7} {r['to_run']:>7} {r['evaluations']:>6} "
                     f"{r['datasets']:>9} {r['core_hours']:>12.2f}")
    return "\n".join(lines)


def referenced_keys(nodes: dict[str, Node]) -> set[str]:
    """Every cache entry the graph's jobs read or write: models, evaluations, datasets and the
    behaviour agents behind the online jobs (not the backbone weights, which no profile owns)."""
    from ..learn.agents import behaviour_key
    keys: set[str] = set()
    for n in nodes.values():
        keys |= {n.key, *n.eval_keys(), *n.collects}
        if n.method in reg.ONLINE:
            keys.add(behaviour_key(n.profile, n.method, n.job.seed))
    return keys


def numbers(root: Path) -> dict[str, Any]:
    """What the cache at ``root`` holds, timings aside: every evaluation's returns and every job's
    record (less its wall and CPU times), by entry name. Two executors, or two machines, agree when these do."""
    import pickle
    out: dict[str, Any] = {}
    for entry in sorted(cache.entry_names(root)):
        if entry.startswith("eval-"):
            out[entry] = pickle.loads((root / entry / "value.pkl").read_bytes()).tolist()
        elif entry.startswith("job-"):
            record = json.loads((root / entry / "record.json").read_text())
            record.pop("wall_s", None)
            record.pop("cpu_s", None)
            out[entry] = record
    return out


def wall_estimate(todo: list[Node], workers: int) -> float:
    """Seconds the local pool would take: each node, in :func:`_priority` order, goes to the worker
    that frees first (dependencies aside: an agent's dataset gates only a few seconds of work)."""
    import heapq
    free = [0.0] * max(1, workers)
    for n in sorted(todo, key=_priority):
        heapq.heappush(free, heapq.heappop(free) + n.seconds)
    return max(free)


def duration_words(seconds: float) -> str:
    """A wall time as a reader takes it in: minutes up to two hours, hours beyond."""
    if seconds > 2 * 3600:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 60:.0f} min"


def estimate_line(todo: list[Node], workers: int, executor: str = "local") -> str:
    """What a run will cost, said before it starts: core-hours (training and evaluations), wall time
    at ``workers``, and the CPU family and rates it assumes."""
    from .. import provenance
    core_s = sum(n.seconds for n in todo)
    measured, measured_eval = rates(), eval_rates()
    methods = {key.split("/")[0] for key in measured}  # an agent's rates are kept by backend
    source = (f"rates measured on this family ({len(methods)} of {len(reg.METHODS)} methods)" if measured
              else "built-in rates")
    source += (f", evaluations' for {len(measured_eval)} of {len(reg.METHODS)}" if measured_eval
               else ", built-in evaluation rates")
    wall = f", about {duration_words(wall_estimate(todo, workers))} on {workers} workers" if executor == "local" else ""
    return (f"[jobs] {len(todo)} jobs to run: {core_s / 3600:.2f} core-hours{wall} "
            f"(CPU family {provenance.cpu_family()}; {source})")


# -- running -------------------------------------------------------------------------------------
def default_workers() -> int:
    """Parallel training processes: ``$UAVDC_WORKERS``, else one per core (at most 4) on a CPU
    machine and 1 with a GPU."""
    if "UAVDC_WORKERS" in os.environ:
        return max(1, int(os.environ["UAVDC_WORKERS"]))
    try:
        import torch
        if torch.cuda.is_available():
            return 1
    except ImportError:
        pass
    return max(1, min(4, os.cpu_count() or 1))


def _die_with_parent() -> None:
    """Pool-worker initialiser: the kernel kills the worker when its parent dies (Linux), so a
    killed build leaves no worker behind."""
    import ctypes
    import signal
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _priority(n: Node) -> tuple:
    """Agents that collect first (their datasets gate other jobs), then the longest first."""
    return not n.collects, n.method not in reg.ONLINE, -n.seconds


def run_order(nodes: dict[str, Node], max_jobs: int | None) -> list[Node]:
    """The nodes to run in :func:`_priority` order; with ``max_jobs``, the first that many whose
    dependencies are among them."""
    todo = sorted((n for n in nodes.values() if not n.cached), key=_priority)
    if max_jobs is None:
        return todo
    chosen: list[Node] = []
    for n in todo:
        if len(chosen) >= max_jobs:
            break
        if n.deps <= {c.key for c in chosen}:
            chosen.append(n)
    return chosen


def run(nodes: dict[str, Node], executor: str = "local", workers: int | None = None, address: str | None = None,
        max_jobs: int | None = None, progress: bool = True, *, work: Work) -> int:
    """Compute every missing node of ``nodes`` with the worker task ``work`` (at most ``max_jobs``;
    an offline job only with its agent) and return how many ran. ``local``: ``workers`` processes
    of this machine (default :func:`default_workers`; 1 computes them in this process, in order);
    ``ray``: the cluster at ``address`` (None: a local instance with ``workers`` CPUs)."""
    if executor not in EXECUTORS:
        raise ValueError(f"executor must be one of {EXECUTORS}, got {executor!r}")
    if max_jobs is not None and (isinstance(max_jobs, bool) or not isinstance(max_jobs, int) or max_jobs < 0):
        raise ValueError(f"max_jobs must be an integer >= 0, got {max_jobs!r}")
    todo = run_order(nodes, max_jobs)
    if not todo:
        return 0
    if progress:
        print(estimate_line(todo, default_workers() if workers is None else workers, executor), flush=True)
    bar = None
    if progress:
        from tqdm.auto import tqdm
        bar = tqdm(total=len(todo), desc=f"jobs ({executor})")
    try:
        if executor == "ray":
            _run_ray(todo, address, workers, bar, work)
        else:
            _run_local(todo, default_workers() if workers is None else workers, bar, work)
    finally:
        if bar is not None:
            bar.close()
    return len(todo)


def _done(node: Node, bar) -> None:
    if not node.trained:  # a model found in the cache was timed when it was trained
        record_rate(node)
    node.cached = node.trained = True
    if bar is not None:
        bar.update(1)


def _run_local(todo: list[Node], workers: int, bar, work: Work) -> None:
    """A process pool; a free worker takes the longest job whose dependencies are done."""
    import concurrent.futures as cf
    import heapq
    import itertools
    import multiprocessing as mp

    waiting = {n.key: n for n in todo}
    ready: list[tuple] = []
    seq = itertools.count()
    done_keys: set[str] = set()

    def release() -> None:
        for key, n in list(waiting.items()):
            if n.deps <= done_keys:
                del waiting[key]
                heapq.heappush(ready, (_priority(n), next(seq), n))

    release()
    if workers <= 1:
        while ready:
            n = heapq.heappop(ready)[2]
            work(n.profile, n.job, n.evals, list(n.collects.values()))
            done_keys.add(n.key)
            _done(n, bar)
            release()
        return
    pool = cf.ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"), initializer=_die_with_parent)
    pending: dict[cf.Future, Node] = {}
    try:
        while ready or pending:
            while ready and len(pending) < workers:
                n = heapq.heappop(ready)[2]
                pending[pool.submit(work, n.profile, n.job, n.evals, list(n.collects.values()))] = n
            finished, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for f in finished:
                n = pending.pop(f)
                f.result()
                done_keys.add(n.key)
                _done(n, bar)
            release()
    except BaseException:
        # An interrupt (or a failed job) stops at once: what finished is in the cache, running
        # jobs are killed and leave only temporary folders, swept by the next build.
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.kill()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _resources(node: Node) -> dict[str, float]:
    """A job's Ray resource request: its torch threads, and a GPU when its config asks for one."""
    cfg = reg.LEARNERS[node.method].config(node.profile, node.job)
    gpu = getattr(cfg, "device", "cpu") == "cuda"
    return {"num_cpus": max(1, int(getattr(cfg, "torch_threads", 1) or 1)), "num_gpus": 1 if gpu else 0}


def _run_ray(todo: list[Node], address: str | None, workers: int | None, bar, work: Work) -> None:
    """Each node one Ray task; an offline job's task takes its dataset (an archive of cache
    entries) as a task dependency, either the output of its agent's task or, when the dataset is
    cached here, put into the object store once."""
    import ray

    started = not ray.is_initialized()
    if started:
        kwargs: dict[str, Any] = {"address": address, "log_to_driver": False}
        if address is None:  # a local instance; a cluster's resources are its own
            kwargs.update(num_cpus=default_workers() if workers is None else workers, include_dashboard=False)
        ray.init(**kwargs)
    task = ray.remote(_remote_job)
    try:
        outputs: dict[str, Any] = {}   # agent node key -> its datasets' archive (an ObjectRef)
        cached_data: dict[str, Any] = {}
        running: dict[Any, Node] = {}
        for n in todo:
            inputs = [ray.put(cache.export_entries(_own_cached(n)))]  # e.g. a model whose evaluation is missing
            if n.dataset is not None:
                (agent,) = n.deps or {None}
                if agent is not None:
                    inputs.append(outputs[agent])
                else:
                    if n.dataset not in cached_data:
                        cached_data[n.dataset] = ray.put(cache.export_entries([n.dataset]))
                    inputs.append(cached_data[n.dataset])
            entries, datasets = task.options(num_returns=2, max_retries=3, retry_exceptions=False,
                                             **_resources(n)).remote(
                work, n.profile, n.job, n.evals, n.collects, *inputs)
            outputs[n.key] = datasets
            running[entries] = n
        try:
            while running:
                finished, _ = ray.wait(list(running), num_returns=1)
                for ref in finished:
                    n = running.pop(ref)
                    cache.import_entries(ray.get(ref))  # only the driver writes the cache
                    _done(n, bar)
        except BaseException:  # a failed job or an interrupt: stop the cluster's other tasks of this run
            for ref in running:
                ray.cancel(ref, force=True)
            raise
    finally:
        if started:
            ray.shutdown()


def _own_cached(node: Node) -> list[str]:
    """What the driver already has of a node that is not complete (its model, its agent)."""
    from ..learn.agents import behaviour_key
    keys = [node.key] + ([behaviour_key(node.profile, node.method, node.job.seed)] if node.method in reg.ONLINE else [])
    return [k for k in keys if cache.lookup_key(k) is not None]


def _worker_store() -> Path:
    """This machine's store of the entries every job rebuilds identically (the backbone
    weights): built once per machine, never shipped."""
    import tempfile
    root = Path(os.environ.get("UAVDC_WORKER_STORE", Path(tempfile.gettempdir()) / "uavdc-worker-store"))
    root.mkdir(parents=True, exist_ok=True)
    return root


def _remote_job(work: Work, profile: Profile, job: reg.Job, evals: reg.Evals, collects: dict[str, Profile],
                *archives: bytes) -> tuple[bytes, bytes]:
    """One job (the worker task ``work``) on a Ray worker, in a private cache folder seeded with
    ``archives`` (its dataset): returns (every entry it made, the datasets it collected) as archives."""
    import shutil
    import tempfile

    from ..learn import backbones

    store = _worker_store()
    if job.method in reg.DT_FAMILY:  # the frozen weights: converted once on this machine
        with _cache_at(store):
            backbones.smollm2_folder()
    cache.sweep_dead(store.parent, "uavdc-task-")  # attempts whose worker died (a retried task)
    root = Path(tempfile.mkdtemp(prefix=f"uavdc-task-{os.getpid()}-", dir=store.parent))
    try:
        for blob in archives:
            cache.import_entries(blob, root)
        seeded = cache.entry_names(root)
        with _cache_at(root):
            work(profile, job, evals, list(collects.values()))
        made = cache.entry_names(root) - seeded
        return cache.export_entries(made, root), cache.export_entries(set(collects) & made, root)
    finally:
        shutil.rmtree(root, ignore_errors=True)


class _cache_at:
    """Point the cache (``$UAVDC_CACHE``) at ``root`` inside a with block."""

    def __init__(self, root: Path) -> None:
        self.root, self.old = root, None

    def __enter__(self) -> None:
        self.old = os.environ.get("UAVDC_CACHE")
        os.environ["UAVDC_CACHE"] = str(self.root)

    def __exit__(self, *exc) -> None:
        if self.old is None:
            os.environ.pop("UAVDC_CACHE", None)
        else:
            os.environ["UAVDC_CACHE"] = self.old

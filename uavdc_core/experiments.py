"""The experiments behind the figures: every method trained and evaluated as a pure, cached job.

A *job* is (profile, method, training seed, dataset, fraction of it) -> a trained model in the
cache. Its *evaluation* is (job, scheduler) -> returns on the profile's fixed evaluation seeds,
also cached. Every point of every figure is such a pair, so notebooks share work (the SAC dataset
and the models trained on it are computed once for all pages), a rebuild reuses everything, an
interrupted sweep resumes at the first missing job, and a sweep could be spread over machines.

The eight methods of the paper, in its order: TD3 and SAC (online; the behaviour agents trained
with each training seed), TD3+BC, SAC-N and BC (offline MLP baselines), DT, LLM-DT and LLM-CRDT
(the decision transformers).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from . import cache

# The modules whose code determines a trained job or an evaluation: editing any other module
# (the studies, the claims, the plots) reuses every cached model.
CODE = ["uavdc_core.config", "uavdc_core.physics", "uavdc_core.allocator", "uavdc_core.env",
        "uavdc_core.evaluation", "uavdc_core.policies", "uavdc_core.agents", "uavdc_core.datasets",
        "uavdc_core.networks", "uavdc_core.baselines", "uavdc_core.backbones", "uavdc_core.dt",
        "uavdc_core.crdt"]


def _code():
    import importlib
    return [importlib.import_module(m) for m in CODE]
from .evaluation import evaluate, make_env, mean_ci
from .profiles import Profile, load_profile

__all__ = ["METHODS", "ONLINE", "BASELINES", "DT_FAMILY", "LABELS", "Job", "Trained", "train", "load_policy",
           "evaluate_job", "run", "tasks", "prefetch", "default_workers", "summarise", "reference"]

ONLINE = ("td3", "sac")
BASELINES = ("td3_bc", "sac_n", "bc")
DT_FAMILY = ("dt", "llm_dt", "llm_crdt")
METHODS = ONLINE + BASELINES + DT_FAMILY
LABELS = {"td3": "TD3", "sac": "SAC", "td3_bc": "TD3+BC", "sac_n": "SAC-N", "bc": "BC", "dt": "DT",
          "llm_dt": "LLM-DT", "llm_crdt": "LLM-CRDT"}


@dataclass(frozen=True)
class Job:
    """One trained model: a pure function of these fields (and the profile's sections)."""

    method: str
    seed: int = 0
    dataset: str = "sac"
    """Which behaviour agent collected the training data ("sac" or "td3"); unused by online methods."""
    fraction: float = 1.0
    """Share of the dataset's trajectories used (a view, Fig. "Data_QA" (c))."""
    dt_overrides: tuple[tuple[str, Any], ...] = ()
    """Changes to the profile's ``dt`` section for this job (e.g. lora_rank, context_len)."""

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        if self.dataset not in ONLINE:
            raise ValueError(f"dataset must be one of {ONLINE}, got {self.dataset!r}")
        if not 0.0 < float(self.fraction) <= 1.0:
            raise ValueError(f"fraction must lie in (0, 1], got {self.fraction!r}")


@dataclass
class Trained:
    """What a training job left in the cache: its record, and where its model lies."""

    job: Job
    entry: Path
    wall_s: float
    n_trainable: int
    n_total: int
    curve: dict[str, list[float]] = field(default_factory=dict)
    """Learning curve: ``steps`` and ``returns`` (MB/J on the curve's evaluation episodes)."""
    log: dict[str, list[float]] = field(default_factory=dict)
    """Training metrics by namespaced key (``losses/action_mse``, ...), with ``step``."""
    info: dict[str, Any] = field(default_factory=dict)


_LOADED: dict[str, Any] = {}


def _full_dataset(profile: Profile, algo: str):
    """The profile's seed-0 dataset, loaded once per process: every job key and every training
    run of a page needs it, and reading and verifying it costs seconds at the cpu profile. Only
    the four most recent are kept (a sweep visits many profiles)."""
    from .datasets import collect_dataset
    key = json.dumps([profile.to_dict(), algo], sort_keys=True, default=str)
    if key not in _LOADED:
        while len(_LOADED) >= 4:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = collect_dataset(profile, algo, seed=0)
    return _LOADED[key]


def _dataset(profile: Profile, job: Job):
    data = _full_dataset(profile, job.dataset)
    return data if job.fraction >= 1.0 else data.subset(job.fraction, seed=0)


def _curve_fn(profile: Profile):
    """A cheap learning-curve evaluation: the first ``curve_episodes`` evaluation seeds (None:
    no curve)."""
    if profile.evaluation.curve_episodes == 0:
        return None
    env = make_env(profile.system, layout_seed=profile.evaluation.layout_seed)
    seeds = profile.evaluation.seeds[:profile.evaluation.curve_episodes]
    return lambda policy: float(np.mean(evaluate(policy, env, seeds)))


def _dt_config(profile: Profile, job: Job):
    from .crdt import DTConfig
    cfg = profile.section("dt", DTConfig)
    return cfg.replace(**dict(job.dt_overrides)) if job.dt_overrides else cfg


def _job_config(profile: Profile, job: Job) -> dict[str, Any]:
    key: dict[str, Any] = {"job": job, "system": profile.system.to_dict(),
                           "evaluation": profile.sections.get("evaluation", {})}
    if job.method in ONLINE:
        key["behaviour"] = profile.sections.get("behaviour", {})
    else:
        key["dataset_key"] = _full_dataset(profile, job.dataset).metadata.get("cache_key")
        key["section"] = (_dt_config(profile, job).to_dict() if job.method in DT_FAMILY
                          else profile.sections.get("baselines", {}))
    return key


def _build(profile: Profile, job: Job, folder: Path) -> None:
    record: dict[str, Any]
    if job.method in ONLINE:
        from .agents import train_behaviour
        agent = train_behaviour(profile, job.method, seed=job.seed)
        (folder / "agent.json").write_text(json.dumps({"entry": str(agent.path)}))
        n = int(sum(p.numel() for p in agent.model.policy.parameters()))
        record = {"wall_s": agent.wall_s, "n_trainable": n, "n_total": n,
                  "curve": {"steps": agent.curve["steps"].tolist(), "returns": agent.curve["mean_return"].tolist()},
                  "log": {}, "info": {"behaviour_key": agent.cache_key}}
    elif job.method in BASELINES:
        from .baselines import BaselineConfig, train_baseline
        cfg = profile.section("baselines", BaselineConfig)
        model = train_baseline(job.method, _dataset(profile, job), cfg, seed=job.seed,
                               eval_fn=_curve_fn(profile))
        model.save(folder / "model.pt")
        steps, returns = model.curve if model.curve is not None else (np.zeros(0), np.zeros(0))
        record = {"wall_s": model.wall_s, "n_trainable": model.n_trainable, "n_total": model.n_trainable,
                  "curve": {"steps": steps.tolist(), "returns": returns.tolist()},
                  "log": {k: v.tolist() for k, v in model.log.items()}, "info": {}}
    else:
        from .crdt import train_dt
        cfg = _dt_config(profile, job)
        data = _dataset(profile, job)
        model = train_dt(job.method, data, cfg, seed=job.seed, horizon=profile.system.horizon,
                         eval_fn=_curve_fn(profile), progress=True)
        model.save(folder / "model")
        record = {"wall_s": model.wall_s, "n_trainable": model.n_trainable, "n_total": model.n_total,
                  "curve": {"steps": [c[0] for c in model.curve], "returns": [c[1] for c in model.curve]},
                  "log": model.log, "info": {"backbone": model.backbone_info.to_dict(),
                                             "parameters": model.parameter_counts,
                                             "target_return": model.default_target_return}}
    (folder / "record.json").write_text(json.dumps(record))


def train(profile: str | Profile, job: Job) -> Trained:
    """Train ``job`` (or find it in the cache) and return its record."""
    profile = load_profile(profile)
    entry = cache.cached_dir(f"job-{job.method}", _job_config(profile, job),
                             lambda folder: _build(profile, job, folder), _code())
    r = json.loads((entry / "record.json").read_text())
    return Trained(job, entry, float(r["wall_s"]), int(r["n_trainable"]), int(r["n_total"]),
                   r["curve"], r["log"], r["info"])


def load_policy(trained: Trained):
    """The trained policy of a job, ready for :func:`uavdc_core.evaluation.evaluate`."""
    m = trained.job.method
    if m in ONLINE:
        from .agents import load_behaviour
        return load_behaviour(json.loads((trained.entry / "agent.json").read_text())["entry"])
    if m in BASELINES:
        from .baselines import TrainedBaseline
        return TrainedBaseline.load(trained.entry / "model.pt")
    from .crdt import TrainedDT
    return TrainedDT.load(trained.entry / "model").controller()


def evaluate_job(profile: str | Profile, trained: Trained, scheduler: str = "optimal") -> np.ndarray:
    """Returns (MB/J) of a trained job on the profile's fixed evaluation seeds, under a scheduler."""
    profile = load_profile(profile)
    ev = profile.evaluation

    def compute():
        env = make_env(profile.system, layout_seed=ev.layout_seed, scheduler=scheduler)
        return evaluate(load_policy(trained), env, ev.seeds)

    return cache.cached_value("eval", _eval_config(profile, trained.entry.name, scheduler), compute, _code())


def default_workers() -> int:
    """Parallel training processes: ``$UAVDC_WORKERS``, else one per core (at most 4) on a CPU
    machine and 1 with a GPU."""
    import os
    if "UAVDC_WORKERS" in os.environ:
        return max(1, int(os.environ["UAVDC_WORKERS"]))
    try:
        import torch
        if torch.cuda.is_available():
            return 1
    except ImportError:
        pass
    return max(1, min(4, os.cpu_count() or 1))


Task = tuple[Profile, Job]
"""A job of a profile: the unit of work of :func:`prefetch`."""

# Rough relative cost, heaviest first: the longest jobs start first so that no core idles at the end.
_COST_ORDER = ("llm_crdt", "dt", "llm_dt", "sac", "td3", "sac_n", "td3_bc", "bc")


def tasks(profile: str | Profile, methods: Iterable[str] = METHODS, seeds: Iterable[int] | None = None,
          **job_fields) -> list[Task]:
    """The (profile, job) pairs of ``methods`` x training ``seeds`` (default: the profile's)."""
    profile = load_profile(profile)
    seeds = list(profile.evaluation.train_seeds if seeds is None else seeds)
    return [(profile, Job(m, s, **job_fields)) for m in methods for s in seeds]


def _eval_config(profile: Profile, entry_name: str, scheduler: str) -> dict[str, Any]:
    return {"entry": entry_name, "scheduler": scheduler, "seeds": profile.evaluation.seeds,
            "system": profile.system.to_dict()}


def _is_cached(profile: Profile, job: Job, schedulers: Iterable[str]) -> bool:
    """Whether the job's model and its evaluation under every scheduler are in the cache."""
    entry = cache.lookup(f"job-{job.method}", _job_config(profile, job), _code())
    return entry is not None and all(cache.lookup("eval", _eval_config(profile, entry.name, s), _code()) is not None
                                     for s in schedulers)


def _work(profile: Profile, job: Job, schedulers: tuple[str, ...], collects: bool) -> Job:
    """One worker process's task: train, evaluate under each scheduler and, for the seed-0
    agent of a dataset, collect that dataset."""
    import torch
    torch.set_num_threads(1)  # one core per worker process
    trained = train(profile, job)
    for scheduler in schedulers:
        evaluate_job(profile, trained, scheduler)
    if collects:
        from .datasets import collect_dataset
        collect_dataset(profile, job.method, seed=0, progress=False)
    return job


def prefetch(work: Iterable[Task], schedulers: Iterable[str] = ("optimal",), workers: int | None = None,
             progress: bool = True) -> None:
    """Train and evaluate every (profile, job) missing from the cache with ``workers`` processes.

    The work of many profiles (all the points of a sweep) goes into one pool, so that no core
    waits for a point to finish. An offline job needs its dataset, which the profile's seed-0
    agent of that algorithm collects: those agents are queued first, and each offline job is
    queued as soon as its dataset exists. Nothing is started when everything is cached; with one
    worker nothing is done here (the callers compute lazily, in order).
    """
    import concurrent.futures as cf
    import multiprocessing as mp

    work = [(load_profile(p), j) for p, j in work]
    schedulers = tuple(schedulers)
    workers = default_workers() if workers is None else workers
    if workers <= 1 or not work:
        return
    pkey = lambda p: json.dumps(p.to_dict(), sort_keys=True, default=str)  # noqa: E731
    profiles = {pkey(p): p for p, _ in work}
    offline: dict[tuple[str, str], list[Job]] = {}
    online: dict[tuple[str, Job], bool] = {}  # (profile, job) -> collects a dataset
    for p, j in work:
        if j.method in ONLINE:
            online.setdefault((pkey(p), j), False)
        else:
            offline.setdefault((pkey(p), j.dataset), []).append(j)
    for k, algo in offline:
        online[(k, Job(algo, 0))] = True
    order = sorted(online, key=lambda kj: (not online[kj], _COST_ORDER.index(kj[1].method), kj[1].seed))

    pool, pending, bar = None, {}, None

    def submit(k: str, job: Job, collects: bool = False) -> None:
        nonlocal pool, bar
        if pool is None:
            pool = cf.ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"))
            if progress:
                from tqdm.auto import tqdm
                bar = tqdm(total=0, desc=f"training and evaluating ({workers} processes)")
        pending[pool.submit(_work, profiles[k], job, schedulers, collects)] = (k, job, collects)
        if bar is not None:
            bar.total += 1
            bar.refresh()

    def release(k: str, algo: str) -> None:
        """Queue the offline jobs of a dataset that now exists."""
        _full_dataset(profiles[k], algo)  # loads it (or, if only the agent was cached, collects it)
        jobs = sorted(set(offline.pop((k, algo), [])), key=lambda j: (_COST_ORDER.index(j.method), repr(j)))
        for job in jobs:
            if not _is_cached(profiles[k], job, schedulers):
                submit(k, job)

    try:
        collecting = set()
        for k, job in order:
            if not _is_cached(profiles[k], job, schedulers):
                submit(k, job, online[(k, job)])
                if online[(k, job)]:
                    collecting.add((k, job.method))
        for k, algo in list(offline):
            if (k, algo) not in collecting:  # its agent is cached: the dataset is (or is quickly) there
                release(k, algo)
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for f in done:
                k, job, collects = pending.pop(f)
                f.result()
                if bar is not None:
                    bar.update(1)
                if collects:
                    release(k, job.method)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
        if bar is not None:
            bar.close()


def run(profile: str | Profile, methods: Iterable[str] = METHODS, seeds: Iterable[int] | None = None,
        scheduler: str = "optimal", progress: bool = True, workers: int | None = None,
        **job_fields) -> dict[str, list[dict[str, Any]]]:
    """Train and evaluate ``methods`` for every training seed; one record per (method, seed).
    Missing jobs are computed by :func:`prefetch` in parallel first."""
    profile = load_profile(profile)
    work = tasks(profile, methods, seeds, **job_fields)
    prefetch(work, (scheduler,), workers, progress)
    it = work
    if progress:
        from tqdm.auto import tqdm
        it = tqdm(work, desc=f"{profile.name}: train + evaluate")
    out: dict[str, list[dict[str, Any]]] = {}
    for _, job in it:
        trained = train(profile, job)
        returns = evaluate_job(profile, trained, scheduler)
        out.setdefault(job.method, []).append({
            "seed": job.seed, "efficiency": float(np.mean(returns)), "returns": returns.tolist(),
            "wall_s": trained.wall_s, "n_trainable": trained.n_trainable, "n_total": trained.n_total,
            "curve": trained.curve, "log": trained.log, "info": trained.info})
    return out


def summarise(records: dict[str, list[dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Mean and 95 % CI over training seeds of each method's efficiency (last checkpoints)."""
    return {m: {**mean_ci([r["efficiency"] for r in rs]), "wall_s": float(np.mean([r["wall_s"] for r in rs])),
                "n_trainable": rs[0]["n_trainable"], "n_total": rs[0]["n_total"]}
            for m, rs in records.items()}


def reference(profile: str | Profile, scheduler: str = "optimal") -> dict[str, dict[str, Any]]:
    """The random policy, the full-knowledge planner and the upper bound on the profile's
    evaluation episodes (intervals over episodes: nothing is trained)."""
    from .policies import HoverPlanner, RandomPolicy, energy_efficiency_upper_bound

    profile = load_profile(profile)
    ev = profile.evaluation
    env = make_env(profile.system, layout_seed=ev.layout_seed, scheduler=scheduler)
    bounds = [energy_efficiency_upper_bound(profile.system, env.reset(seed=s)[1]["total_data"]) for s in ev.seeds]
    return {"random": mean_ci(evaluate(RandomPolicy(env.action_space, seed=0), env, ev.seeds)),
            "planner": mean_ci(evaluate(HoverPlanner(), env, ev.seeds)),
            "upper_bound": mean_ci(bounds)}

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
           "evaluate_job", "run", "prefetch", "default_workers", "summarise", "reference"]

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
    the two most recent are kept (a sweep visits many profiles)."""
    from .datasets import collect_dataset
    key = json.dumps([profile.to_dict(), algo], sort_keys=True, default=str)
    if key not in _LOADED:
        while len(_LOADED) >= 2:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = collect_dataset(profile, algo, seed=0)
    return _LOADED[key]


def _dataset(profile: Profile, job: Job):
    data = _full_dataset(profile, job.dataset)
    return data if job.fraction >= 1.0 else data.subset(job.fraction, seed=0)


def _curve_fn(profile: Profile):
    """A cheap learning-curve evaluation: the first ``curve_episodes`` evaluation seeds."""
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
        steps, returns = model.curve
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

    return cache.cached_value("eval", {"entry": trained.entry.name, "scheduler": scheduler, "seeds": ev.seeds,
                                       "system": profile.system.to_dict()}, compute, _code())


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


def _train_and_evaluate(profile: Profile, job: Job, scheduler: str) -> str:
    import torch
    torch.set_num_threads(1)  # one core per worker process
    evaluate_job(profile, train(profile, job), scheduler)
    return job.method


def prefetch(profile: str | Profile, jobs: list[Job], scheduler: str = "optimal", workers: int | None = None,
             progress: bool = True) -> None:
    """Train the jobs missing from the cache with ``workers`` processes. The online agents go
    first (the seed-0 ones also collect the datasets), then the datasets (in this process), then
    the offline jobs. Nothing is started when everything is cached."""
    import concurrent.futures as cf
    import multiprocessing as mp

    profile = load_profile(profile)
    workers = default_workers() if workers is None else workers
    if workers <= 1:
        return
    offline = [j for j in jobs if j.method not in ONLINE]
    online = {j for j in jobs if j.method in ONLINE} | {Job(d, 0) for d in {j.dataset for j in offline}}

    def missing(stage):
        return [j for j in sorted(stage, key=repr) if cache.lookup(f"job-{j.method}", _job_config(profile, j), _code()) is None]

    pool = None
    try:
        for stage in ("online", "offline"):
            todo = missing(online) if stage == "online" else missing(offline)
            if len(todo) > 1:
                pool = pool or cf.ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"))
                futures = [pool.submit(_train_and_evaluate, profile, j, scheduler) for j in todo]
                it = cf.as_completed(futures)
                if progress:
                    from tqdm.auto import tqdm
                    it = tqdm(it, total=len(futures), desc=f"{profile.name}: {stage} jobs ({workers} processes)")
                for f in it:
                    f.result()
            if stage == "online":
                for d in sorted({j.dataset for j in offline}):
                    _full_dataset(profile, d)
    finally:
        if pool is not None:
            pool.shutdown()


def run(profile: str | Profile, methods: Iterable[str] = METHODS, seeds: Iterable[int] | None = None,
        scheduler: str = "optimal", progress: bool = True, workers: int | None = None,
        **job_fields) -> dict[str, list[dict[str, Any]]]:
    """Train and evaluate ``methods`` for every training seed; one record per (method, seed).
    Missing jobs are computed by :func:`prefetch` in parallel first."""
    profile = load_profile(profile)
    seeds = list(profile.evaluation.train_seeds if seeds is None else seeds)
    pairs = [(m, s) for m in methods for s in seeds]
    prefetch(profile, [Job(m, s, **job_fields) for m, s in pairs], scheduler, workers, progress)
    it = pairs
    if progress:
        from tqdm.auto import tqdm
        it = tqdm(pairs, desc=f"{profile.name}: train + evaluate")
    out: dict[str, list[dict[str, Any]]] = {}
    for m, s in it:
        trained = train(profile, Job(m, s, **job_fields))
        returns = evaluate_job(profile, trained, scheduler)
        out.setdefault(m, []).append({"seed": s, "efficiency": float(np.mean(returns)), "returns": returns.tolist(),
                                      "wall_s": trained.wall_s, "n_trainable": trained.n_trainable,
                                      "n_total": trained.n_total, "curve": trained.curve, "log": trained.log,
                                      "info": trained.info})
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

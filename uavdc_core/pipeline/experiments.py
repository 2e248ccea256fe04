"""The experiments behind the figures: every method trained and evaluated as a pure, cached job.

A *job* is (profile, method, training seed, dataset, fraction of it) -> a trained model in the
cache. Its *evaluation* is (job, scheduler) -> returns on the profile's fixed evaluation seeds,
also cached. Every point of every figure is such a pair, so notebooks share work (the SAC dataset
and the models trained on it are computed once for all pages), a rebuild reuses everything, an
interrupted sweep resumes at the first missing job, and a sweep could be spread over machines.

The eight methods of the paper, in its order: TD3 and SAC (online; the behaviour agents trained
with each training seed), TD3+BC, SAC-N and BC (offline MLP baselines), DT, LLM-DT and LLM-CRDT
(the decision transformers).

What a job is (the methods, its fields, its cache keys and its cost) is defined in :mod:`registry`,
and the graph that plans and runs many jobs in :mod:`jobgraph`; the names the pages use of them
are importable from here too.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from .. import cache
from . import jobgraph
from .jobgraph import default_workers  # noqa: F401  (named here too)
from .registry import (BASELINES, CHECKPOINTS, DECISION_TRANSFORMERS, DT_FAMILY, FP32_SECONDS_PER_UNIT, LABELS,  # noqa: F401
                       LEARNERS, METHODS, ONLINE, Evals, Job, Learner, Task, budget_units, builtin_rate, dataset_seed,
                       episode_seeds, eval_config, eval_keys, eval_pairs, eval_units, is_cached, job_code, job_config,
                       job_key, learning_curve_seeds, tasks)
from .rates import record_eval_rate
from ..sim.evaluation import curve_fn, evaluate, fixed_threads, make_env, mean_ci
from ..profiles import Profile, load_profile

__all__ = ["METHODS", "ONLINE", "BASELINES", "DT_FAMILY", "LABELS", "LEARNERS", "Learner", "Job", "Trained",
           "train", "load_policy", "evaluate_job", "run", "tasks", "prefetch", "default_workers", "summarise",
           "reference", "job_key", "budget_check", "plateau_test", "paired_difference", "PLATEAU_MARGIN",
           "budget_units", "builtin_rate", "dataset_seed", "full_dataset", "job_dataset", "learning_curve_fn",
           "worker_task", "is_cached", "eval_keys", "job_code", "FP32_SECONDS_PER_UNIT", "seeds_to_settle"]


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


@dataclass
class JobInputs:
    """What a learner's ``train_job`` gets besides its config."""

    profile: Profile
    seed: int
    dataset: Any = None
    """The training data (an OfflineDataset view) of an offline method; None for online ones."""
    eval_fn: Any = None
    """``policy -> mean return`` for the learning curve, or None."""
    horizon: int = 0
    step_estimate_s: float | None = None
    """What the plan assumed one training step takes (the decision transformers; None otherwise):
    the learner says early when this machine is much slower."""


def _step_estimate(profile: Profile, job: Job) -> float | None:
    if LEARNERS[job.method].family is not DECISION_TRANSFORMERS:
        return None
    units = budget_units(profile, job)
    rate = jobgraph.rates(units=units).get(job.method, builtin_rate(profile, job))
    return rate * units / LEARNERS[job.method].config(profile, job).steps


_LOADED: dict[str, Any] = {}


def full_dataset(profile: Profile, algo: str, seed: int = 0):
    """The profile's dataset collected by its seed-``seed`` ``algo`` agent, loaded once per process
    (reading and verifying it costs seconds at the cpu profile); only the four most recent are kept."""
    from .datasets import collect_dataset, dataset_key
    key = dataset_key(profile, algo, seed)
    if key not in _LOADED:
        while len(_LOADED) >= 4:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = collect_dataset(profile, algo, seed=seed)
    return _LOADED[key]


def job_dataset(profile: Profile, job: Job):
    """The training data of an offline job: its seed's dataset (:func:`full_dataset`), or the share
    ``job.fraction`` of its trajectories."""
    data = full_dataset(profile, job.dataset, dataset_seed(job))
    return data if job.fraction >= 1.0 else data.subset(job.fraction, seed=0)


def learning_curve_fn(profile: Profile):
    """A cheap learning-curve evaluation: the first ``curve_episodes`` evaluation seeds (None:
    no curve)."""
    return curve_fn(profile.system, profile.evaluation.layout_seed, learning_curve_seeds(profile))


def _build(profile: Profile, job: Job, folder: Path) -> None:
    learner = LEARNERS[job.method]
    cfg = learner.config(profile, job)
    inputs = JobInputs(profile, job.seed, eval_fn=learning_curve_fn(profile), horizon=profile.system.horizon,
                       step_estimate_s=_step_estimate(profile, job))
    if not learner.online:
        inputs.dataset = job_dataset(profile, job)
    with fixed_threads(cfg.torch_threads):
        cpu, wall = time.process_time(), time.perf_counter()
        record = learner.impl().train_job(job.method, cfg, inputs, folder)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    # This process's own CPU seconds, for the plan's rates (a busy machine inflates the wall time);
    # none when the training took longer than this call (a behaviour agent found in the cache).
    if wall >= float(record["wall_s"]):
        record["cpu_s"] = cpu
    (folder / "record.json").write_text(json.dumps(record))


def train(profile: str | Profile, job: Job) -> Trained:
    """Train ``job`` (or find it in the cache) and return its record."""
    profile = load_profile(profile)
    entry = cache.cached_dir(f"job-{job.method}", job_config(profile, job),
                             lambda folder: _build(profile, job, folder), job_code(job))
    r = json.loads((entry / "record.json").read_text())
    return Trained(job, entry, float(r["wall_s"]), int(r["n_trainable"]), int(r["n_total"]),
                   r["curve"], r["log"], r["info"])


def load_policy(trained: Trained, checkpoint: str = "last"):
    """The trained policy of a job (``checkpoint`` "last", or "half": at half its budget),
    ready for :func:`uavdc_core.sim.evaluation.evaluate`."""
    if checkpoint not in CHECKPOINTS:
        raise ValueError(f"checkpoint must be one of {CHECKPOINTS}, got {checkpoint!r}")
    return LEARNERS[trained.job.method].impl().load_job(trained.entry, checkpoint)


def evaluate_job(profile: str | Profile, trained: Trained, scheduler: str = "optimal",
                 checkpoint: str = "last", episodes: str = "evaluation") -> np.ndarray:
    """Returns (MB/J) of a trained job under a scheduler, on the profile's fixed evaluation
    episodes, or on the budget check's (``episodes="check"``, :func:`registry.episode_seeds`);
    ``checkpoint="half"``: the model at half its budget, for :func:`budget_check`."""
    profile = load_profile(profile)
    ev = profile.evaluation
    config = eval_config(profile, trained.job, trained.entry.name, scheduler, checkpoint, episodes)

    def compute():
        env = make_env(profile.system, layout_seed=ev.layout_seed, scheduler=scheduler)
        with fixed_threads(ev.torch_threads):
            cpu = time.process_time()
            returns = evaluate(load_policy(trained, checkpoint), env, config["seeds"])
        # the plan prices evaluations too (a budget check costs a model at cpu as much as training BC)
        record_eval_rate(trained.job.method, eval_units(profile, trained.job, len(config["seeds"])),
                         time.process_time() - cpu)
        return returns

    return cache.cached_value("eval", config, compute, job_code(trained.job))


def worker_task(profile: Profile, job: Job, evals: Evals, collects: Iterable[Profile] = ()) -> Job:
    """One worker process's task: train, run each (scheduler, checkpoint, episodes) evaluation
    and, for an agent, collect its dataset at each profile in ``collects``. Every step fixes its
    own torch thread count."""
    trained = train(profile, job)
    for scheduler, checkpoint, episodes in evals:
        evaluate_job(profile, trained, scheduler, checkpoint, episodes)
    if collects:
        from .datasets import collect_dataset
        for p in collects:
            collect_dataset(p, job.method, seed=job.seed, progress=False)
    return job


def prefetch(work: Iterable[Task], schedulers: Iterable[str] = ("optimal",), workers: int | None = None,
             progress: bool = True, checkpoints: Iterable[str] = ("last",)) -> None:
    """Train and evaluate every (profile, job) missing from the cache with ``workers`` processes:
    the local executor of the job graph (:mod:`uavdc_core.pipeline.jobgraph`).

    The work of many profiles (all the points of a sweep) goes into one pool, so that no core
    waits for a point to finish. An offline job waits for its dataset, which the profile's agent
    of that algorithm and of the job's seed collects; a free worker takes the longest ready job, so that the last
    jobs to finish are short ones. Nothing is started when everything is cached; with one worker
    nothing is done here (the callers compute lazily, in order).
    """
    workers = default_workers() if workers is None else workers
    if workers <= 1:
        return
    work = list(work)
    convert_backbones(work)
    jobgraph.run(jobgraph.graph(work, schedulers, checkpoints), "local", workers=workers, progress=progress,
                 work=worker_task)


def convert_backbones(work: list) -> None:
    """Convert the pre-trained SmolLM2 (a cache entry, about 15 s once) here, before a pool starts, where any job of
    ``work`` needs it: in a worker the conversion falls inside the first DT-family job's timed build, and the other
    workers wait for it (review 16, B16-8: the smoke LLM-CRDT's 17.1 s against LLM-DT's 0.4 s at the same steps)."""
    from ..learn.backbones import SMOLLM2, smollm2_folder
    for profile, job, *_ in work:
        learner = LEARNERS[job.method]
        if learner.family is DECISION_TRANSFORMERS and learner.config(profile, job).backbone == SMOLLM2:
            smollm2_folder()
            return


def run(profile: str | Profile, methods: Iterable[str] = METHODS, seeds: Iterable[int] | None = None,
        scheduler: str = "optimal", progress: bool = True, workers: int | None = None,
        budget_check: bool = False, **job_fields) -> dict[str, list[dict[str, Any]]]:
    """Train and evaluate ``methods`` for every training seed; one record per (method, seed).
    Missing jobs are computed by :func:`prefetch` in parallel first. With ``budget_check`` each
    record also holds ``efficiency_half`` and ``efficiency_check``: the model at half and at its full
    budget, on the budget check's episodes (:func:`budget_check`)."""
    profile = load_profile(profile)
    work = tasks(profile, methods, seeds, **job_fields)
    checkpoints = ("last", "half") if budget_check else ("last",)
    prefetch(work, (scheduler,), workers, progress, checkpoints)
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
        if budget_check:  # both checkpoints on the check's own episodes (the evaluation's, without check_episodes)
            out[job.method][-1] |= {
                "efficiency_half": float(np.mean(evaluate_job(profile, trained, scheduler, "half", "check"))),
                "efficiency_check": float(np.mean(evaluate_job(profile, trained, scheduler, "last", "check"))),
                "check_episodes": len(episode_seeds(profile, job, "check"))}
    return out


PLATEAU_MARGIN = 0.05
"""The equivalence margin of the budget check, as a share of the full budget's mean: the claims'
5 % (a gain smaller than that is not one the claims page would call a difference)."""
PLATEAU_STATUSES = ("at plateau", "still rising", "falling", "undetermined")


def plateau_test(full: Sequence[float], half: Sequence[float], margin: float | None = None) -> dict[str, Any]:
    """The paired plateau test over training seeds: the change full - half of each seed, its mean
    and 95 % interval (Student t), against an equivalence margin (default :data:`PLATEAU_MARGIN`
    of the full mean's magnitude).

    * **at plateau**: the interval lies inside (-margin, +margin): the score did not move between
      half and full budget by as much as a difference the claims count (what a budget beyond the
      full one would do, this check does not test);
    * **still rising** / **falling**: the interval lies above +margin / below -margin;
    * **undetermined**: neither; ``decide`` says roughly how many seeds would settle it (the interval
      shrinks as 1 / sqrt(n)), or that the budget must grow when the mean change itself is beyond
      the margin.

    A noisy method no longer passes because its interval is wide: a wide interval is undetermined.
    """
    full, half = np.asarray(full, float), np.asarray(half, float)
    change = full - half
    m = float(PLATEAU_MARGIN * abs(full.mean()) if margin is None else margin)
    ci = mean_ci(change.tolist())
    lo, hi = ci["low"], ci["high"]
    if not np.isfinite(ci["ci95"]):
        status = "undetermined"
    elif -m < lo and hi < m:
        status = "at plateau"
    elif lo >= m:
        status = "still rising"
    elif hi <= -m:
        status = "falling"
    else:
        status = "undetermined"
    decide = ""
    if status == "undetermined":
        if abs(ci["mean"]) >= m:   # a rise and a fall alike: more seeds confirm the move, a budget finds the plateau
            move = "rise" if ci["mean"] > 0 else "fall"
            decide = (f"the mean change is a {move} beyond the margin: more seeds could confirm the {move}, not show a "
                      "plateau; " + ("a larger budget" if ci["mean"] > 0 else "a smaller or a larger budget")
                      + ", to see where the score levels off")
        elif np.isfinite(ci["ci95"]) and ci["ci95"] > 0:
            room = m - abs(ci["mean"])
            need = seeds_to_settle(float(np.std(change, ddof=1)), room, len(change) + 1) if room > 0 else None
            if not need:
                decide = "a larger budget"
            elif need <= 30:
                decide = f"about {need} training seeds would narrow the interval inside the margin, if the spread stays as it is"
            elif abs(ci["mean"]) > m / 2:
                decide = (f"the mean change ({ci['mean']:+.3g})".replace("-", "−") + f" lies inside the margin (±{m:.3g}) but only {room:.2g} from "
                          f"it, and an interval that narrow needs about {need} seeds: a larger budget, to see whether it "
                          "keeps changing, is the cheaper test")
            else:
                decide = (f"its seeds disagree so much that only about {need} seeds would settle it: a budget or "
                          "setting that makes them agree is the practical way")
        else:
            decide = "at least two training seeds"
    return {"change": ci["mean"], "change_ci95": ci["ci95"], "change_low": lo, "change_high": hi,
            "per_seed_change": change.tolist(), "margin": m, "status": status,
            "at_plateau": status == "at plateau", "decide": decide}


def seeds_to_settle(sd: float, room: float, least: int = 2) -> int | None:
    """The fewest training seeds n (at least ``least``) whose 95 % interval of a mean, Student t with
    n - 1 degrees of freedom at the spread ``sd`` of the seeds seen, is narrower than ``room``: t
    shrinks with n as well as 1 / sqrt(n), so n is found by counting up from the normal
    approximation's (1.96 sd / room)^2, which it never undercuts. None beyond a million."""
    from scipy import stats
    if not (sd > 0 and room > 0):
        return None
    n = max(least, 2, int(np.ceil((1.959964 * sd / room) ** 2)))
    while n <= 1_000_000:
        if stats.t.ppf(0.975, n - 1) * sd / np.sqrt(n) < room:
            return n
        n += max(1, n // 50)
    return None


def budget_check(records: dict[str, list[dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """The plateau test of each method (:func:`plateau_test`): each training seed's model at half
    its budget and at its full budget, scored on the same episodes (the check's own, see
    :attr:`~uavdc_core.profiles.EvaluationConfig.check_episodes`), and the paired change.
    ``half`` and ``full`` are the means over seeds on those episodes, ``ci95`` the full budget's
    interval there, ``episodes`` their number per seed."""
    out = {}
    for m, rs in records.items():
        full = [r.get("efficiency_check", r["efficiency"]) for r in rs]
        half = [r["efficiency_half"] for r in rs]
        test = plateau_test(full, half)
        out[m] = {"half": mean_ci(half)["mean"], "full": mean_ci(full)["mean"], "ci95": mean_ci(full)["ci95"],
                  "episodes": rs[0].get("check_episodes", len(rs[0]["returns"])), **test}
    return out


def paired_difference(records: dict[str, list[dict[str, Any]]], a: str, b: str) -> dict[str, Any]:
    """``a`` - ``b`` per training seed (the same seed: the same dataset and segment stream), with
    its mean and 95 % interval: what ``a`` adds to ``b`` with the seed-to-seed variance they share
    taken out (for LLM-CRDT - LLM-DT, the critic and nothing else)."""
    by_seed = {r["seed"]: r["efficiency"] for r in records[b]}
    pairs = [(r["efficiency"], by_seed[r["seed"]]) for r in records[a] if r["seed"] in by_seed]
    if not pairs:
        raise ValueError(f"{a} and {b} share no training seed")
    return {**mean_ci([x - y for x, y in pairs]), "a": a, "b": b, "seeds": [r["seed"] for r in records[a]
                                                                             if r["seed"] in by_seed]}


def summarise(records: dict[str, list[dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Mean and 95 % CI over training seeds of each method's efficiency (last checkpoints)."""
    return {m: {**mean_ci([r["efficiency"] for r in rs]), "wall_s": float(np.mean([r["wall_s"] for r in rs])),
                "n_trainable": rs[0]["n_trainable"], "n_total": rs[0]["n_total"]}
            for m, rs in records.items()}


def reference_episodes(profile: str | Profile, scheduler: str = "optimal") -> dict[str, list]:
    """The episodes behind :func:`reference` (:class:`~uavdc_core.sim.evaluation.EpisodeResult`, with
    their paths): the random policy -- one generator, seeded once, drawing through the evaluation
    episodes in order -- and the full-knowledge planner."""
    from ..sim.evaluation import run_episode
    from ..sim.policies import HoverPlanner, RandomPolicy

    profile = load_profile(profile)
    ev = profile.evaluation
    env = make_env(profile.system, layout_seed=ev.layout_seed, scheduler=scheduler)
    random = RandomPolicy(env.action_space, seed=0)
    return {"random": [run_episode(env, random, s) for s in ev.seeds],
            "planner": [run_episode(env, HoverPlanner(), s) for s in ev.seeds]}


def reference(profile: str | Profile, scheduler: str = "optimal") -> dict[str, dict[str, Any]]:
    """The random policy, the full-knowledge planner and the upper bound on the profile's
    evaluation episodes (intervals over episodes: nothing is trained). Every page's reference
    numbers come from here (page 01 draws the same episodes)."""
    from ..sim.policies import energy_efficiency_upper_bound

    profile = load_profile(profile)
    episodes = reference_episodes(profile, scheduler)
    bounds = [energy_efficiency_upper_bound(profile.system, e.total_data) for e in episodes["random"]]
    return {name: mean_ci([e.episode_return for e in eps]) for name, eps in episodes.items()} \
        | {"upper_bound": mean_ci(bounds)}

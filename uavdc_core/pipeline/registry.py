"""The job registry: the eight methods, a job's fields, its cache keys and its cost, all known
without loading or training anything.

What :mod:`uavdc_core.pipeline.jobgraph` plans and :mod:`uavdc_core.pipeline.experiments` trains
and evaluates; both import it, so it imports neither (the pipeline's modules form layers).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from typing import Any, Iterable

from .. import cache
from ..checks import Checked, choice, integer, number, spec
from ..profiles import Profile, load_profile

__all__ = ["METHODS", "ONLINE", "BASELINES", "DT_FAMILY", "LABELS", "LEARNERS", "CHECKPOINTS", "Learner", "Job",
           "dataset_seed", "job_key", "Task", "tasks", "Evals", "EPISODE_SETS", "episode_seeds", "eval_pairs", "builtin_rate", "budget_units"]


@dataclass(frozen=True)
class Learner:
    """One method of the comparison, as the experiments see it.

    ``module`` implements ``train_job(method, config, inputs, folder) -> record`` and
    ``load_job(folder, checkpoint) -> policy``; its import closure is the code version of the
    method's cache entries (:func:`uavdc_core.cache.code_version`). ``section`` is the profile
    section its config class reads; ``config.for_method(name)`` (or ``for_algo``) picks the
    fields that determine its model. Adding a method is one module plus one line below.
    """

    name: str
    label: str
    module: str
    section: str
    config_class: str
    online: bool = False

    def impl(self):
        import importlib
        return importlib.import_module(self.module)

    def config(self, profile: Profile, job: "Job"):
        cfg = profile.section(self.section, getattr(self.impl(), self.config_class), variant=self.name)
        return cfg.replace(**dict(job.dt_overrides)) if job.dt_overrides else cfg

    def own_config(self, cfg) -> dict[str, Any]:
        return cfg.for_algo(self.name) if self.online else cfg.for_method(self.name)


LEARNERS: dict[str, Learner] = {l.name: l for l in (
    Learner("td3", "TD3", "uavdc_core.learn.agents", "behaviour", "BehaviourConfig", online=True),
    Learner("sac", "SAC", "uavdc_core.learn.agents", "behaviour", "BehaviourConfig", online=True),
    Learner("td3_bc", "TD3+BC", "uavdc_core.learn.baselines", "baselines", "BaselineConfig"),
    Learner("sac_n", "SAC-N", "uavdc_core.learn.baselines", "baselines", "BaselineConfig"),
    Learner("bc", "BC", "uavdc_core.learn.baselines", "baselines", "BaselineConfig"),
    Learner("dt", "DT", "uavdc_core.learn.crdt", "dt", "DTConfig"),
    Learner("llm_dt", "LLM-DT", "uavdc_core.learn.crdt", "dt", "DTConfig"),
    Learner("llm_crdt", "LLM-CRDT", "uavdc_core.learn.crdt", "dt", "DTConfig"),
)}
ONLINE = tuple(m for m, l in LEARNERS.items() if l.online)
BASELINES = tuple(m for m, l in LEARNERS.items() if l.module == "uavdc_core.learn.baselines")
DT_FAMILY = tuple(m for m, l in LEARNERS.items() if l.module == "uavdc_core.learn.crdt")
METHODS = tuple(LEARNERS)
LABELS = {m: l.label for m, l in LEARNERS.items()}
CHECKPOINTS = ("last", "half")


@dataclass(frozen=True)
class Job(Checked):
    """One trained model: a pure function of these fields (and the profile's sections)."""

    method: str = spec(rule=choice(*METHODS))
    seed: int = spec(0, integer(0))
    dataset: str = spec("sac", choice(*ONLINE))
    """Which behaviour agent collected the training data ("sac" or "td3"); unused by online methods."""
    fraction: float = spec(1.0, number(0, 1, low_open=True))
    """Share of the dataset's trajectories used (a view, Fig. 6 (c))."""
    dt_overrides: tuple[tuple[str, Any], ...] = ()
    """Changes to the method's profile section for this job (e.g. lora_rank, context_len)."""


def dataset_seed(job: Job) -> int:
    """The seed of the behaviour agent whose dataset an offline job trains on: its own training
    seed. Each seed's model then trains on its own seed's dataset, so the variance of the behaviour
    agent's training (chaotic in the floats: one SAC agent's dataset returned 1.735 on one CPU
    family and 1.553 on another) lies inside the intervals over training seeds."""
    return job.seed


def _curve_seeds(profile: Profile) -> list[int]:
    return profile.evaluation.seeds[:profile.evaluation.curve_episodes]


def _code(job: Job) -> list[str]:
    return [LEARNERS[job.method].module, "uavdc_core.sim.evaluation"]


def _job_config(profile: Profile, job: Job) -> dict[str, Any]:
    """A job's own inputs, computed without loading or training anything: the behaviour agent's
    key (online methods) or the dataset's key and the method's own config fields (offline)."""
    learner = LEARNERS[job.method]
    if learner.online:
        from ..learn.agents import behaviour_key
        return {"method": job.method, "behaviour_key": behaviour_key(profile, job.method, job.seed)}
    from .datasets import dataset_key
    return {"method": job.method, "seed": job.seed, "fraction": float(job.fraction),
            "dataset_key": dataset_key(profile, job.dataset, dataset_seed(job)),
            "config": learner.own_config(learner.config(profile, job)),
            "curve_seeds": _curve_seeds(profile), "horizon": profile.system.horizon}


def job_key(profile: str | Profile, job: Job) -> str:
    """The cache key of a job (nothing is loaded or trained)."""
    profile = load_profile(profile)
    return cache.entry_key(f"job-{job.method}", _job_config(profile, job), cache.code_version(_code(job)))


Task = tuple[Profile, Job]
"""A job of a profile: the unit of work of :func:`uavdc_core.pipeline.experiments.prefetch` (which
also takes (profile, job, schedulers, checkpoints))."""


def tasks(profile: str | Profile, methods: Iterable[str] = METHODS, seeds: Iterable[int] | None = None,
          **job_fields) -> list[Task]:
    """The (profile, job) pairs of ``methods`` x training ``seeds`` (default: the profile's)."""
    profile = load_profile(profile)
    seeds = list(profile.evaluation.train_seeds if seeds is None else seeds)
    return [(profile, Job(m, s, **job_fields)) for m in methods for s in seeds]


EPISODE_SETS = ("evaluation", "check")
"""The episodes an evaluation plays: the profile's fixed evaluation episodes, or the budget check's
(``evaluation.check_episodes`` validation episodes of the job's training seed)."""


def episode_seeds(profile: Profile, job: Job, episodes: str = "evaluation") -> list[int]:
    """The reset seeds of a job's evaluation on the episode set ``episodes`` (:data:`EPISODE_SETS`)."""
    if episodes not in EPISODE_SETS:
        raise ValueError(f"episodes must be one of {EPISODE_SETS}, got {episodes!r}")
    n = profile.evaluation.check_episodes
    if episodes == "evaluation" or n == 0:
        return profile.evaluation.seeds
    from ..learn.agents import validation_seeds
    return validation_seeds(job.seed, n)


def _eval_config(profile: Profile, job: Job, entry_name: str, scheduler: str, checkpoint: str = "last",
                 episodes: str = "evaluation") -> dict[str, Any]:
    out = {"entry": entry_name, "scheduler": scheduler, "seeds": episode_seeds(profile, job, episodes),
           "system": profile.system.to_dict(), "torch_threads": profile.evaluation.torch_threads}
    if checkpoint != "last":
        out["checkpoint"] = checkpoint
    return out


Evals = tuple[tuple[str, str, str], ...]
"""The evaluations a job needs, as (scheduler, checkpoint, episode set) triples."""


def eval_pairs(schedulers: Iterable[str], checkpoints: Iterable[str] = ("last",)) -> Evals:
    """Every scheduler at every checkpoint: "last" on the evaluation episodes; "half" asks for the
    budget check, both checkpoints on the check's episodes (which are the evaluation episodes when
    the profile has no ``check_episodes``: the same cache entry)."""
    out: list[tuple[str, str, str]] = []
    for s in schedulers:
        for c in checkpoints:
            out += [(s, "half", "check"), (s, "last", "check")] if c == "half" else [(s, c, "evaluation")]
    return tuple(dict.fromkeys(out))


def _eval_keys(profile: Profile, job: Job, key: str, evals: Iterable[tuple[str, str, str]]) -> list[str]:
    """The cache keys of the evaluations ``evals`` of the job whose key is ``key`` (each once)."""
    code = cache.code_version(_code(job))
    return list(dict.fromkeys(cache.entry_key("eval", _eval_config(profile, job, key, s, c, e), code)
                              for s, c, e in evals))


def _is_cached(profile: Profile, job: Job, schedulers: Iterable[str], checkpoints: Iterable[str] = ("last",)) -> bool:
    """Whether the job's model and its evaluations under every scheduler are in the cache."""
    key = job_key(profile, job)
    return all(cache.lookup_key(k) is not None
               for k in [key, *_eval_keys(profile, job, key, eval_pairs(schedulers, checkpoints))])


# Training seconds per unit of budget on one core of the 2-core build machine (evaluations excluded).
# Units: environment steps (SAC, TD3), gradient steps (BC, TD3+BC, SAC-N), and steps x batch x K x
# blocks (the decision transformers). The MLP and SB3 rates are job records' wall_s / units of an
# earlier cpu build; the decision transformers' are process CPU seconds of cpu builds on AVX512+AMX in
# bf16 (DT at 1600 steps, f1a2cac: 431-435 s; LLM-DT and LLM-CRDT at 3200 steps: 640-734 s and 880-919 s,
# the latter with its critics' warm-up, which does not grow with the steps). The plan and the order of
# jobs depend on them, no result does.
_SECONDS_PER_UNIT = {"sac": 3.8e-3, "td3": 2.4e-3, "bc": 2.4e-3, "td3_bc": 7.5e-3, "sac_n": 1.7e-2,
                     "dt": 4.2e-4, "llm_dt": 3.3e-4, "llm_crdt": 4.4e-4}
_FP32_FACTOR = 2.5
"""The decision transformers' rates above are bf16 on AMX; in fp32 a step costs about this much
more (a cpu-profile DT step: 0.52 s in fp32 on AVX2, 0.21 s in bf16 on AMX; fp32 on AMX is 1.6-2.2x).
The MLP learners and SB3's agents are bound by per-step overhead and run alike on both families."""


def builtin_rate(profile: Profile, job: Job) -> float:
    """The built-in seconds per unit of a job, for the precision its config resolves to here."""
    rate = _SECONDS_PER_UNIT[job.method]
    if job.method in DT_FAMILY and LEARNERS[job.method].config(profile, job).precision == "fp32":
        rate *= _FP32_FACTOR
    return rate


def budget_units(profile: Profile, job: Job) -> int:
    """A job's training budget in the units of :data:`_SECONDS_PER_UNIT`."""
    learner = LEARNERS[job.method]
    cfg = learner.config(profile, job)
    if learner.online:
        return int(cfg.total_timesteps)
    if job.method in DT_FAMILY:
        return int(cfg.steps * cfg.batch_size * cfg.context_len * (cfg.n_layers or 30))
    return int(cfg.steps)

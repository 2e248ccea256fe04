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

__all__ = ["METHODS", "ONLINE", "BASELINES", "DT_FAMILY", "LABELS", "LEARNERS", "CHECKPOINTS", "Family", "FAMILIES",
           "AGENTS", "MLP_BASELINES", "DECISION_TRANSFORMERS", "Learner", "Job", "dataset_seed", "job_key", "job_config",
           "job_code", "learning_curve_seeds", "Task", "tasks", "Evals", "EPISODE_SETS", "episode_seeds", "eval_pairs",
           "eval_config", "eval_keys", "is_cached", "SECONDS_PER_UNIT", "FP32_SECONDS_PER_UNIT", "LEAN_SECONDS_PER_UNIT",
           "ONE_BLOCK_UNITS", "UNIT_FORMULA", "rate_key", "builtin_rate",
           "budget_units", "SECONDS_PER_EVAL_UNIT", "eval_units"]


@dataclass(frozen=True)
class Family:
    """The methods one module trains, with one config class read from one profile section.

    ``module`` implements ``train_job(method, config, inputs, folder) -> record`` and
    ``load_job(folder, checkpoint) -> policy``; its import closure is the code version of its
    methods' cache entries (:func:`uavdc_core.cache.code_version`). ``config_class`` is the name of
    its config class in ``module``, read from the profile section ``section``.
    """

    name: str
    module: str
    section: str
    config_class: str
    online: bool = False
    """Trained by interacting with the environment (no dataset)."""

    def impl(self):
        import importlib
        return importlib.import_module(self.module)


AGENTS = Family("behaviour agents", "uavdc_core.learn.agents", "behaviour", "BehaviourConfig", online=True)
MLP_BASELINES = Family("offline MLP baselines", "uavdc_core.learn.baselines", "baselines", "BaselineConfig")
DECISION_TRANSFORMERS = Family("decision transformers", "uavdc_core.learn.crdt", "dt", "DTConfig")
FAMILIES = (AGENTS, MLP_BASELINES, DECISION_TRANSFORMERS)


def _only_table(cfg) -> dict[str, tuple[str, ...]]:
    """Which methods read each field of a config, where not all do (field -> methods): the config
    class's ``ONLY`` table. The behaviour config declares the inverse (algorithm -> the fields only
    it reads, :data:`uavdc_core.learn.agents.ALGO_ONLY`)."""
    only = getattr(type(cfg), "ONLY", None)
    if only is not None:
        return only
    from ..learn.agents import ALGO_ONLY
    return {f: (algo,) for algo, fields in ALGO_ONLY.items() for f in fields}


@dataclass(frozen=True)
class Learner:
    """One method of the comparison, as the experiments see it: its name, its label and its
    :class:`Family`. Adding a method is one line below (and a family for a new module)."""

    name: str
    label: str
    family: Family

    @property
    def online(self) -> bool:
        return self.family.online

    def impl(self):
        return self.family.impl()

    def config(self, profile: Profile, job: "Job"):
        f = self.family
        cfg = profile.section(f.section, getattr(self.impl(), f.config_class), variant=self.name)
        return cfg.replace(**dict(job.dt_overrides)) if job.dt_overrides else cfg

    def own_config(self, cfg) -> dict[str, Any]:
        """The fields of ``cfg`` that determine this method's model (its part of a cache key): all
        but those that only other methods read."""
        only = _only_table(cfg)
        return {k: v for k, v in cfg.to_dict().items() if self.name in only.get(k, (self.name,))}


LEARNERS: dict[str, Learner] = {l.name: l for l in (
    Learner("td3", "TD3", AGENTS),
    Learner("sac", "SAC", AGENTS),
    Learner("td3_bc", "TD3+BC", MLP_BASELINES),
    Learner("sac_n", "SAC-N", MLP_BASELINES),
    Learner("bc", "BC", MLP_BASELINES),
    Learner("dt", "DT", DECISION_TRANSFORMERS),
    Learner("llm_dt", "LLM-DT", DECISION_TRANSFORMERS),
    Learner("llm_crdt", "LLM-CRDT", DECISION_TRANSFORMERS),
)}
ONLINE = tuple(m for m, l in LEARNERS.items() if l.online)
BASELINES = tuple(m for m, l in LEARNERS.items() if l.family is MLP_BASELINES)
DT_FAMILY = tuple(m for m, l in LEARNERS.items() if l.family is DECISION_TRANSFORMERS)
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


def learning_curve_seeds(profile: Profile) -> list[int]:
    """The evaluation episodes of a job's learning curve: the first ``curve_episodes`` of the profile's."""
    return profile.evaluation.seeds[:profile.evaluation.curve_episodes]


def job_code(job: Job) -> list[str]:
    """The modules whose code is part of a job's cache keys (its learner's and the evaluation's)."""
    return [LEARNERS[job.method].family.module, "uavdc_core.sim.evaluation"]


def job_config(profile: Profile, job: Job) -> dict[str, Any]:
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
            "curve_seeds": learning_curve_seeds(profile), "horizon": profile.system.horizon}


def job_key(profile: str | Profile, job: Job) -> str:
    """The cache key of a job (nothing is loaded or trained)."""
    profile = load_profile(profile)
    return cache.entry_key(f"job-{job.method}", job_config(profile, job), cache.code_version(job_code(job)))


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


def eval_config(profile: Profile, job: Job, entry_name: str, scheduler: str, checkpoint: str = "last",
                episodes: str = "evaluation") -> dict[str, Any]:
    """What an evaluation's cache key hashes: the job's entry, the scheduler, the episodes' seeds,
    the system and the thread count (and the checkpoint, when not the last)."""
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


def eval_keys(profile: Profile, job: Job, key: str, evals: Iterable[tuple[str, str, str]]) -> list[str]:
    """The cache keys of the evaluations ``evals`` of the job whose key is ``key`` (each once)."""
    code = cache.code_version(job_code(job))
    return list(dict.fromkeys(cache.entry_key("eval", eval_config(profile, job, key, s, c, e), code)
                              for s, c, e in evals))


def is_cached(profile: Profile, job: Job, schedulers: Iterable[str], checkpoints: Iterable[str] = ("last",)) -> bool:
    """Whether the job's model and its evaluations under every scheduler are in the cache."""
    key = job_key(profile, job)
    return all(cache.lookup_key(k) is not None
               for k in [key, *eval_keys(profile, job, key, eval_pairs(schedulers, checkpoints))])


SECONDS_PER_UNIT = {"sac": 4.4e-3, "td3": 2.75e-3, "bc": 4.1e-3, "td3_bc": 1.23e-2, "sac_n": 2.6e-2,
                    "dt": 1.75e-4, "llm_dt": 1.01e-4, "llm_crdt": 2.7e-4}
"""Training seconds per unit of budget on one core (evaluations: :data:`SECONDS_PER_EVAL_UNIT`), until this machine has
measured its own (:func:`uavdc_core.pipeline.jobgraph.rates`): the plan and the order of jobs depend
on them, no result does. Units: environment steps (SAC, TD3), gradient steps (BC, TD3+BC, SAC-N), and
steps x batch x K x blocks (the decision transformers, in bf16 on AMX, compiled; a one-block step counts
:data:`ONE_BLOCK_UNITS` blocks). Measured: the CPU seconds of the cpu profile's main-comparison jobs in a
cold build on 2 AVX512+AMX cores, the two workers side by side (48f8c84: DT 1600 and LLM-DT / LLM-CRDT
3200 steps, the baselines, each with its learning curve; SAC 120k and TD3 80k env steps on SB3, from
8154047: the lean backend's are :data:`LEAN_SECONDS_PER_UNIT`). Two bf16 jobs side by side slow each other:
LLM-CRDT took 715-727 CPU s beside another LLM-CRDT, 531 beside LLM-DT. The DT family's are those
rates times each method's step ratio when its last block ran at the state tokens only (DT 0.44, LLM-DT
0.50, LLM-CRDT 0.53: AVX2, fp32, benchmarks/bench_cost.py) over a one-block step's units (0.5 blocks
then, :data:`ONE_BLOCK_UNITS` now, the rates scaled by 0.5 / 0.684 so that a one-block job keeps its
price): a projection for AMX, not yet measured there."""
FP32_SECONDS_PER_UNIT = {"dt": 6.2e-4, "llm_dt": 4.5e-4, "llm_crdt": 7.8e-4}
"""The decision transformers' rates in fp32 (a CPU without native bf16, or ``precision: fp32``), in the
units of :data:`SECONDS_PER_UNIT`: the CPU seconds of the cpu profile's main-comparison jobs in a cold
build on 2 AVX2 cores (AMD EPYC), the two workers side by side (51fe982: DT 418-441, LLM-DT 623-652,
LLM-CRDT 1023-1151 CPU s), over :data:`ONE_BLOCK_UNITS`. The MLP learners and the behaviour agents run
in fp32 on either family: their rates above serve both."""
ONE_BLOCK_UNITS = 0.684
"""A one-block decision transformer's step, in blocks of a deeper one's: its one block runs at the K
state tokens of 3K only (:func:`uavdc_core.learn.backbones.hidden_at`), and the work that does not
grow with the blocks (the encoder and decoder, the critics, the optimiser, the soft updates, the weight
average) comes on top. A step of L blocks costs L - 1 + ONE_BLOCK_UNITS of them. Measured on LLM-CRDT
at cpu, 1 thread, bf16, compiled (AVX512+AVX512_BF16, AMD EPYC; benchmarks/bench_cost.py --dt n_layers=L
context_len=K): 0.099 s a step at (L, K) = (1, 10), 1.115 s at (8, 10), so (7 + c) / c = 11.2 and c = 0.684;
that c predicts (8, 20) at 2.23 s (measured 2.24) and (4, 30) at 1.60 s (1.64). The plan's units before
counted the last block alone (0.5 of a block): an eight-block job cost 15 one-block jobs, 11 measured."""
UNIT_FORMULA = 2
"""The version of :func:`budget_units`' formula a rates row's units follow (:mod:`.rates`): 2 counts a
one-block step as :data:`ONE_BLOCK_UNITS` blocks; rows without it counted 0.5."""


LEAN_SECONDS_PER_UNIT = {"sac": 2.55e-3, "td3": 1.78e-3}
"""The behaviour agents' rates on the lean backend (:mod:`uavdc_core.learn.online_rl`; :data:`SECONDS_PER_UNIT`
holds SB3's), per environment step: SAC 120k and TD3 80k steps in a cold cpu build on 2 AVX512+AMX cores,
the two workers side by side (48f8c84)."""


def rate_key(profile: Profile, job: Job) -> str:
    """The name a job's rate is recorded and looked up under (:mod:`.rates`): its method, and for a
    behaviour agent its backend too: a lean agent's step costs SB3's about half on AVX512+AMX (48f8c84)
    and 0.6-0.9 of it for SAC on AVX512+AVX512_BF16, where TD3's cost about the same."""
    learner = LEARNERS[job.method]
    if learner.online:
        return f"{job.method}/{learner.config(profile, job).backend}"
    return job.method


def builtin_rate(profile: Profile, job: Job) -> float:
    """The built-in seconds per unit of a job, for the precision (a decision transformer) or the
    backend (a behaviour agent) its config resolves to here."""
    learner = LEARNERS[job.method]
    if learner.family is DECISION_TRANSFORMERS and learner.config(profile, job).precision == "fp32":
        return FP32_SECONDS_PER_UNIT[job.method]
    if learner.online and learner.config(profile, job).backend == "lean":
        return LEAN_SECONDS_PER_UNIT[job.method]
    return SECONDS_PER_UNIT[job.method]


def budget_units(profile: Profile, job: Job) -> int:
    """A job's training budget in the units of :data:`SECONDS_PER_UNIT`."""
    learner = LEARNERS[job.method]
    cfg = learner.config(profile, job)
    if learner.online:
        return int(cfg.total_timesteps)
    if learner.family is DECISION_TRANSFORMERS:
        return int(cfg.steps * cfg.batch_size * cfg.context_len * ((cfg.n_layers or 30) - 1 + ONE_BLOCK_UNITS))
    return int(cfg.steps)


SECONDS_PER_EVAL_UNIT = {"sac": 4.8e-4, "td3": 3.3e-4, "bc": 4.9e-4, "td3_bc": 3.0e-4, "sac_n": 4.7e-4,
                         "dt": 5.5e-4, "llm_dt": 5.7e-4, "llm_crdt": 6.0e-4}
"""Evaluation seconds per unit (:func:`eval_units`) on one core, until this machine has measured its
own (:func:`uavdc_core.pipeline.rates.eval_rates`). Measured: 40 validation episodes of each method's
main-comparison model at cpu (Table I, 500 slots an episode), process CPU seconds, 1 thread, beside a
2-worker build (AVX2, AMD EPYC, fp32; the decision transformers keep their keys between slots). The
simulator and the per-episode policy calls of the MLP policies cost about as much as a decision
transformer's batched step: an evaluation episode costs 0.15-0.30 s whatever the method."""


def eval_units(profile: Profile, job: Job, episodes: int) -> int:
    """An evaluation's size in the units of :data:`SECONDS_PER_EVAL_UNIT`: episodes x slots, times
    the backbone's blocks for a decision transformer (with more than one block each slot is a full
    pass over the context)."""
    learner = LEARNERS[job.method]
    blocks = 1
    if learner.family is DECISION_TRANSFORMERS:
        blocks = max(1, learner.config(profile, job).n_layers or 30)
    return int(episodes * profile.system.horizon * blocks)

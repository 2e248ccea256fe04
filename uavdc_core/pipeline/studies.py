"""The studies of Section V beyond the main comparison, as lists of pure jobs.

* system sweeps (the paper's Fig. 5): every method at every value of N, D_max, omega_max, H --
  each point with its own behaviour agents, dataset and offline training;
* dataset quality and quantity (Fig. 6 (b), (c));
* the schedulers of Algorithm 1's comparison (Fig. 7);
* LoRA rank (Table II), context length and backbone size (Fig. 8, Table III).

Each study reads its values and budgets from the ``studies`` section of a profile
(:class:`StudyConfig`). A study is either judged or a demonstration (``demonstrations``): a judged
study trains at the main comparison's budgets with ``seeds``, and carries its own budget check,
point by point; a demonstration takes the section's ``overrides`` (dotted profile overrides:
smaller budgets on a CPU) and ``demonstration_seeds``, and no check. The main comparison keeps its
own budgets either way.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass, field
from typing import Any, Iterable

import numpy as np

from . import experiments as ex
from ..checks import Checked, choice, integer, number, seq, spec
from ..profiles import Profile, load_profile

__all__ = ["StudyConfig", "SWEEPS", "STUDIES", "study_overrides", "overrides_in", "study_seeds", "study_config", "study_profile", "sweep_profile", "sweep", "dataset_quality",
           "dataset_quantity", "schedulers", "schedulers_table_i", "contended_profile",
           "schedulers_contended", "contended_keys", "scheduler_gains", "checked", "budget_checks", "merged_checks", "PAIRS", "paired", "paired_differences", "CONTENTION_FLIERS", "rb_contention", "contention_counts", "covered_counts", "lora_grid", "lora_ranks", "context_and_backbone", "main_work", "book_work", "book_parts"]

SWEEPS = ("n_devices", "d_max", "omega_max", "height")
STUDIES = ("sweeps", "dataset", "schedulers", "lora", "context")
"""The studies, one a page: the system sweeps of Fig. 5 (page 04), dataset quality and quantity
(Fig. 6 (b), (c)), the schedulers' sweep (Fig. 7), the LoRA rank (Table II), the context length
and backbone (Fig. 8, Table III)."""


@dataclass(frozen=True)
class StudyConfig(Checked):
    """Values and budgets of the studies (the ``studies`` section of a profile)."""

    SECTION = "studies"

    seeds: tuple[int, ...] = spec((0, 1, 2), seq(integer(0)))
    """Training seeds of the judged studies' jobs (those not in ``demonstrations``). A judged point
    that shares its settings with the main comparison is the main comparison's job, so the same
    seeds make every comparison with the main point a paired one."""
    overrides: dict[str, Any] = field(default_factory=dict)
    """Dotted profile overrides for the demonstrations' jobs, e.g. {"dt.steps": 300} (budgets only)."""
    demonstrations: tuple[str, ...] = spec(STUDIES, seq(choice(*STUDIES)))
    """The studies that take ``overrides`` and ``demonstration_seeds`` (default: all of them). With
    no ``overrides`` every study is judged, whatever this says."""
    demonstration_seeds: tuple[int, ...] | None = spec(None, seq(integer(0), optional=True))
    """Training seeds of the demonstrations' jobs; null: ``seeds``."""
    n_devices: tuple[int, ...] = spec((50, 100, 150, 200), seq(integer(1)))
    """Values of the device-count sweep, Fig. 5 (a)."""
    d_max: tuple[float, ...] = spec((10.0, 20.0, 30.0, 40.0), seq(number(0, low_open=True)))
    """Values of the maximum-data sweep (MB), (b)."""
    omega_max: tuple[float, ...] = spec((0.6, 0.8, 1.0, 1.2), seq(number(0, low_open=True)))
    """Values of the maximum-azimuth sweep (radians), (c)."""
    height: tuple[float, ...] = spec((60.0, 100.0, 150.0, 200.0), seq(number(0, low_open=True)))
    """Values of the flight-height sweep (m), (d)."""
    sweep_methods: tuple[str, ...] = spec(ex.METHODS, seq(choice(*ex.METHODS)))
    """Methods drawn in the sweeps."""
    fractions: tuple[float, ...] = spec((0.1, 0.2, 0.4, 0.8, 1.0), seq(number(0, 1, low_open=True)))
    """Shares of the SAC dataset, Fig. 6 (c)."""
    scheduler_sweep: str = spec("n_devices", choice(*SWEEPS))
    """System parameter across which the schedulers are compared."""
    contended_rbs: int = spec(1, integer(1))
    """M at Fig. 7's contended point (:func:`contended_profile`): the main comparison's system with this many RBs,
    where more covered devices than RBs compete in more slots than at Table I's M = 10."""
    lora_ranks: tuple[Any, ...] = spec((0, 8, 16, 24, 32, "full"), seq(integer(0, also=("full",))))
    """LoRA ranks of Table II ("full" = full fine-tuning)."""
    context_lens: tuple[int, ...] = spec((5, 10, 20, 30), seq(integer(1)))
    """Context lengths K of Fig. 8."""
    backbone_layers: tuple[int, ...] = spec((2, 4, 8), seq(integer(1)))
    """Backbone sizes of Fig. 8: layers kept of the embedded SmolLM2."""


def study_config(profile: str | Profile) -> StudyConfig:
    return load_profile(profile).section("studies", StudyConfig)


def _study(study: str) -> str:
    if study not in STUDIES:
        raise ValueError(f"study must be one of {STUDIES}, got {study!r}")
    return study


def overrides_in(section: dict[str, Any], study: str) -> dict[str, Any]:
    """:func:`study_overrides` from a profile's ``studies`` section as a dict (a results file's
    record of its profile; a record from before ``demonstrations`` has every study take them)."""
    overrides = dict(section.get("overrides") or {})
    return overrides if _study(study) in section.get("demonstrations", STUDIES) else {}


def study_overrides(profile: str | Profile, study: str) -> dict[str, Any]:
    """The overrides the jobs of ``study`` take: the section's ``overrides`` for a demonstration,
    none for a judged study."""
    return overrides_in(study_config(profile).to_dict(), study)


def study_seeds(profile: str | Profile, study: str) -> list[int]:
    """The training seeds of ``study``'s jobs."""
    sc = study_config(profile)
    demo = bool(study_overrides(profile, study))
    return list(sc.demonstration_seeds or sc.seeds) if demo else list(sc.seeds)


def study_profile(profile: str | Profile, study: str) -> Profile:
    """The profile with ``study``'s budget overrides applied (:func:`study_overrides`)."""
    profile = load_profile(profile)
    return profile.override(study_overrides(profile, study))


def sweep_profile(profile: str | Profile, parameter: str, value: Any, study: str = "sweeps") -> Profile:
    """The study profile at one point of a system sweep (of Fig. 5's, or of the schedulers' sweep)."""
    if parameter not in SWEEPS:
        raise ValueError(f"sweep must be one of {SWEEPS}, got {parameter!r}")
    return load_profile(study_profile(profile, study), {f"system.{parameter}": value})


Points = dict[Any, tuple[Profile, dict[str, Any]]]
"""A study's points: {key: (profile, job fields)}; each point runs its methods x the study's seeds."""


def checked(profile: str | Profile, study: str) -> bool:
    """Whether ``study`` carries its own budget check: it does when it runs at the main
    comparison's budgets (no :func:`study_overrides`). Smaller budgets make a demonstration, whose
    models no check is needed to call short of their plateau."""
    return not study_overrides(profile, study)


def _checkpoints(profile: str | Profile, study: str) -> tuple[str, ...]:
    return ("last", "half") if checked(profile, study) else ("last",)


def _run_points(profile: str | Profile, points: Points, methods: Iterable[str],
                study: str) -> dict[Any, dict[str, list[dict]]]:
    """Every method x seed of ``study`` at every point: all the missing jobs of all the points go
    into one :func:`experiments.prefetch` pool, then each point's records are read (with the models
    at half their budget, for :func:`budget_checks`, where the study is :func:`checked`)."""
    methods, seeds, check = list(methods), study_seeds(profile, study), checked(profile, study)
    ex.prefetch([t for p, fields in points.values() for t in ex.tasks(p, methods, seeds, **fields)],
                checkpoints=_checkpoints(profile, study))
    # workers=1: the prefetch above has run, so run() only reads the cache and skips a second pass.
    return {k: ex.run(p, methods, seeds, workers=1, budget_check=check, **fields)
            for k, (p, fields) in points.items()}


def _by_method(per_point: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Whether each method is at its plateau at every point of ``per_point`` ({label: {method: check}})."""
    out: dict[str, dict[str, Any]] = {}
    for m in dict.fromkeys(m for c in per_point.values() for m in c):
        at = {k: c[m] for k, c in per_point.items() if m in c}
        bad = [k for k, c in at.items() if not c["at_plateau"]]
        out[m] = {"at_plateau": not bad, "not_at_plateau": bad,
                  "status": "at plateau" if not bad else f"not shown at its plateau at {len(bad)} of {len(at)} points"}
    return out


def budget_checks(points: Points, results: dict[Any, dict[str, list[dict]]],
                  label=str) -> dict[str, dict[str, Any]]:
    """A study's own budget check (page 03's, point by point): at each point, each method's
    :func:`experiments.budget_check` (LLM-CRDT's with its critics', :func:`critic.with_critic_check`);
    and for each method whether it is at its plateau at every point. Returns {"points": {label(point):
    {method: check}}, "methods": {method: {"at_plateau", "status", "not_at_plateau": [labels]}}}.
    ``label`` names a point where a reader sees it (the budget table, the claims' notes): the report
    passes words with the unit ("ω_max = 0.8 rad", "TD3 data"); the default, the bare key, is for a
    caller that only reads the check."""
    from .critic import with_critic_check

    per_point: dict[str, dict[str, Any]] = {}
    for k, (p, fields) in points.items():
        check = ex.budget_check(results[k])
        if "llm_crdt" in check:
            check["llm_crdt"], _ = with_critic_check(check["llm_crdt"], p, results[k]["llm_crdt"], **fields)
        per_point[label(k)] = check
    return {"points": per_point, "methods": _by_method(per_point)}


def merged_checks(*checks: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Several :func:`budget_checks` of one page as one (their points' labels must differ)."""
    points: dict[str, dict[str, Any]] = {}
    for c in checks:
        if set(points) & set(c["points"]):
            raise ValueError(f"the checks share point labels {sorted(set(points) & set(c['points']))}")
        points |= c["points"]
    return {"points": points, "methods": _by_method(points)}


PAIRS = (("llm_crdt", "llm_dt"), ("llm_crdt", "dt"), ("llm_dt", "dt"))
"""The differences the paper's claims make: what the critic adds to LLM-DT, what LLM-CRDT and what
the pre-trained backbone add to DT."""


def paired(records: dict[str, list[dict]], pairs: Iterable[tuple[str, str]] = PAIRS) -> dict[str, dict[str, Any]]:
    """Each (a, b) of ``pairs`` present in ``records`` as :func:`experiments.paired_difference` (a - b
    of the same training seed), keyed ``"a-b"``."""
    return {f"{a}-{b}": ex.paired_difference(records, a, b) for a, b in pairs if a in records and b in records}


def paired_differences(results: dict[Any, dict[str, list[dict]]], pairs: Iterable[tuple[str, str]] = PAIRS,
                       label=str) -> dict[str, dict[str, Any]]:
    """:func:`paired` at each point of a study: {label(point): {"a-b": interval}}."""
    return {label(k): paired(recs, pairs) for k, recs in results.items()}


def sweep_points(profile: str | Profile, parameter: str, values: Iterable[Any] | None = None) -> Points:
    sc = study_config(profile)
    if parameter not in SWEEPS:
        raise ValueError(f"sweep must be one of {SWEEPS}, got {parameter!r}")
    values = list(getattr(sc, parameter) if values is None else values)
    return {v: (sweep_profile(profile, parameter, v), {}) for v in values}


def sweep(profile: str | Profile, parameter: str, values: Iterable[Any] | None = None,
          methods: Iterable[str] | None = None) -> dict[Any, dict[str, list[dict]]]:
    """Every method at every value of ``parameter``: {value: records of :func:`experiments.run`}."""
    sc = study_config(profile)
    methods = list(sc.sweep_methods if methods is None else methods)
    return _run_points(profile, sweep_points(profile, parameter, values), methods, "sweeps")


def quality_points(profile: str | Profile) -> Points:
    p = study_profile(profile, "dataset")
    return {d: (p, {"dataset": d}) for d in ex.ONLINE[::-1]}


def dataset_quality(profile: str | Profile, methods: Iterable[str] = ex.DT_FAMILY) -> dict[str, dict]:
    """Fig. 6 (b): the DT family trained on the SAC and on the TD3 dataset."""
    return _run_points(profile, quality_points(profile), methods, "dataset")


def quantity_points(profile: str | Profile, fractions: Iterable[float] | None = None) -> Points:
    p, sc = study_profile(profile, "dataset"), study_config(profile)
    fractions = list(sc.fractions if fractions is None else fractions)
    return {f: (p, {"fraction": f}) for f in fractions}


def dataset_quantity(profile: str | Profile, methods: Iterable[str] = ex.DT_FAMILY,
                     fractions: Iterable[float] | None = None) -> dict[float, dict]:
    """Fig. 6 (c): the DT family on shares of the SAC dataset (views, not copies)."""
    return _run_points(profile, quantity_points(profile, fractions), methods, "dataset")


def scheduler_points(profile: str | Profile, values: Iterable[Any] | None = None) -> dict[Any, Profile]:
    sc = study_config(profile)
    parameter = sc.scheduler_sweep
    values = list(getattr(sc, parameter) if values is None else values)
    return {v: sweep_profile(profile, parameter, v, "schedulers") for v in values}


def schedulers(profile: str | Profile, values: Iterable[Any] | None = None,
               method: str = "llm_crdt") -> dict[Any, dict[str, dict[str, Any]]]:
    """Fig. 7: each scheduler with the UAV flown by ``method`` (its trained models of the sweep)
    and by the full-knowledge planner, at each value of the scheduler sweep."""
    from ..sim.allocator import SCHEDULERS

    seeds = study_seeds(profile, "schedulers")
    points = scheduler_points(profile, values)
    ex.prefetch([t for p in points.values() for t in ex.tasks(p, [method], seeds)], SCHEDULERS)
    return {v: _under_schedulers(p, method, seeds) for v, p in points.items()}


def _under_schedulers(p: Profile, method: str, seeds: Iterable[int],
                      flown_at: Profile | None = None) -> dict[str, dict[str, dict[str, Any]]]:
    """{scheduler: {method: interval over the training seeds' models, "planner": interval over the
    evaluation episodes}} at one profile, the models trained (or found in the cache); ``flown_at``: the
    profile whose system they fly (default ``p``'s, where they were trained)."""
    from ..sim.allocator import SCHEDULERS
    from ..sim.evaluation import evaluate, make_env, mean_ci
    from ..sim.policies import HoverPlanner

    fly = flown_at or p
    ev = fly.evaluation
    trained = [ex.train(p, ex.Job(method, s)) for s in seeds]
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for sched in SCHEDULERS:
        per_seed = [float(np.mean(ex.evaluate_job(fly, t, sched))) for t in trained]
        planner = evaluate(HoverPlanner(), make_env(fly.system, layout_seed=ev.layout_seed, scheduler=sched), ev.seeds)
        out[sched] = {method: mean_ci(per_seed), "planner": mean_ci(planner)}
    return out


def schedulers_table_i(profile: str | Profile, method: str = "llm_crdt") -> dict[str, dict[str, dict[str, Any]]]:
    """Fig. 7 at Table I's system, with the main comparison's models of ``method`` (page 03's, whose
    budget check says whether they are at their plateau) and its training seeds: {scheduler:
    {method: interval over training seeds, "planner": interval over evaluation episodes}}. A
    scheduler decides only the uploads of a slot, so it needs no retraining of the flight policy."""
    from ..sim.allocator import SCHEDULERS

    p = load_profile(profile)
    ex.prefetch(ex.tasks(p, [method]), SCHEDULERS)
    return _under_schedulers(p, method, p.evaluation.train_seeds)


def contended_profile(profile: str | Profile) -> Profile:
    """Fig. 7's contended point: the main comparison's profile with ``studies.contended_rbs`` RBs a slot."""
    p = load_profile(profile)
    return load_profile(p, {"system.n_rbs": study_config(p).contended_rbs})


def schedulers_contended(profile: str | Profile, method: str = "llm_crdt") -> dict[str, dict[str, dict[str, Any]]]:
    """:func:`schedulers_table_i` where the RBs are contended: the same models of ``method`` (trained at the main
    comparison's system) fly :func:`contended_profile`'s. The observation holds the UAV's position and the devices'
    remaining data and coverage, not M, so a model flies it unchanged (outside the slots it was trained on)."""
    p = load_profile(profile)
    return _under_schedulers(p, method, p.evaluation.train_seeds, flown_at=contended_profile(p))


def contended_keys(profile: str | Profile) -> set[str]:
    """The cache keys of :func:`schedulers_contended`'s evaluations (beyond the job graph: its models are the main
    comparison's, flown at another system), computed without loading anything, so that ``uavdc cache gc`` keeps them."""
    from ..sim.allocator import SCHEDULERS
    from .registry import eval_keys, eval_pairs, job_key, tasks

    p = load_profile(profile)
    q = contended_profile(p)
    return {k for _, job in tasks(p, ["llm_crdt"]) for k in eval_keys(q, job, job_key(p, job), eval_pairs(SCHEDULERS))}


def scheduler_gains(table: dict[str, dict[str, dict[str, Any]]], flown_by: str = "llm_crdt") -> dict[str, dict[str, Any]]:
    """Algorithm 1 against each baseline scheduler, paired: for each baseline, the difference
    optimal - baseline of each of ``flown_by``'s models (per training seed, both on the same
    evaluation episodes; for the planner, per episode), in MB/J, and the gain in % of the
    baseline, each with its mean and 95 % interval. ``table`` is what :func:`schedulers_table_i`
    (or one point of :func:`schedulers`) returns: there every scheduler's values come from the same
    list of models in the same order (and the planner's from the same episodes), which is what
    makes position i the same model under both schedulers."""
    from ..sim.evaluation import mean_ci

    best = np.asarray(table["optimal"][flown_by]["values"], float)
    out: dict[str, dict[str, Any]] = {}
    for sched, row in table.items():
        if sched == "optimal":
            continue
        other = np.asarray(row[flown_by]["values"], float)
        if other.shape != best.shape:
            raise ValueError(f"scheduler {sched!r} has {other.size} values of {flown_by!r}, optimal has {best.size}: "
                             "the pairs must be the same models on the same episodes")
        with np.errstate(divide="ignore", invalid="ignore"):  # a baseline at 0 MB/J has no gain in %
            gain = 100 * (best - other) / other.mean()   # the paired difference in % of the baseline's mean
        out[sched] = {"difference": mean_ci((best - other).tolist()),
                      "gain_pct": mean_ci(gain.tolist()) if np.isfinite(gain).all() else None}
    return out


CONTENTION_FLIERS = ("planner", "llm_crdt")
"""Whose flights :func:`rb_contention` counts: the full-knowledge planner's, or the main comparison's
LLM-CRDT models' (one flight per training seed and evaluation episode)."""


def rb_contention(profile: str | Profile, flown_by: str = "planner", contended: bool = False) -> dict[str, float]:
    """Why the scheduler can matter: along ``flown_by``'s flights on the evaluation episodes at the
    profile's system (``contended``: at :func:`contended_profile`'s, the same models flying), how many
    covered devices still hold data in a slot, against the M RBs. A scheduler only chooses when more
    than M of them compete; with M or fewer, every covered device gets an RB and the schedulers differ
    only in which RB it gets. LLM-CRDT's count is cached with its models' keys (its flights cost a DT
    pass a slot)."""
    from .. import cache
    from .registry import job_key, tasks

    if flown_by not in CONTENTION_FLIERS:
        raise ValueError(f"flown_by must be one of {CONTENTION_FLIERS}, got {flown_by!r}")
    p = load_profile(profile)
    fly = contended_profile(p) if contended else p
    if flown_by == "planner":
        return contention_counts(fly, [None])
    jobs = [job for _, job in tasks(p, [flown_by])]
    config = {"system": fly.system.to_dict(), "layout_seed": p.evaluation.layout_seed, "seeds": list(p.evaluation.seeds),
              "flown_by": flown_by, "models": [job_key(p, job) for job in jobs]}
    return cache.cached_value("contention", config, lambda: contention_counts(fly, jobs, p), cache.code_version([__name__]))


def contention_counts(p: Profile, jobs: list, trained_at: Profile | None = None) -> dict[str, float]:
    """:func:`rb_contention`'s count over the flights of each job's model (None: the planner) at ``p``'s
    system, the models those of ``trained_at`` (default ``p``)."""
    from ..sim.policies import HoverPlanner

    return covered_counts(p, (HoverPlanner() if job is None else ex.load_policy(ex.train(trained_at or p, job))
                              for job in jobs))  # one model loaded at a time


def covered_counts(p: Profile, policies: Iterable[Any]) -> dict[str, float]:
    """Each policy flown on ``p``'s evaluation episodes: how many covered devices hold data, slot by slot,
    against the M RBs (:func:`contention_counts`' numbers). A decision transformer flies its episodes in
    lockstep, each on a deep copy of the env (every copy adds to one list): the flights its evaluations
    score, since a bf16 DT's actions move in their last bits with the batch's size. One at a time, the
    count cost 3.9-4.4 times the CPU seconds (benchmarks/bench_contention.py)."""
    import gymnasium as gym

    from ..sim.evaluation import make_env, run_episodes

    counts: list[int] = []

    class Covered(gym.Wrapper):  # the list is the closure's, not the instance's: a deep copy adds to it too
        def step(self, action):
            out = super().step(action)
            counts.append(out[4]["n_covered"])
            return out

    env = Covered(make_env(p.system, layout_seed=p.evaluation.layout_seed))
    for policy in policies:
        run_episodes(policy, env, p.evaluation.seeds, record=False)
    n = np.asarray(counts)
    m = p.system.n_rbs
    return {"n_rbs": m, "slots": int(n.size), "mean_covered": float(n.mean()), "max_covered": int(n.max()),
            "share_contended": float((n > m).mean()), "share_idle": float((n == 0).mean())}


def lora_grid(profile: str | Profile) -> list[Any]:
    """The LoRA study's ranks: the profile's ``studies.lora_ranks``, with the main comparison's own
    rank (``dt.lora_rank``) added where the grid leaves it out. Its model is then the main
    comparison's LLM-CRDT (the same cache key, where the study runs at the main budgets), so the
    row costs nothing, and Table II's page shows the rank every other page flies."""
    from ..learn.crdt import DTConfig
    ranks = list(study_config(profile).lora_ranks)
    main = load_profile(profile).section("dt", DTConfig, variant="llm_crdt").lora_rank
    if main in ranks:
        return ranks
    return sorted(ranks + [main], key=lambda r: (r == "full", 0 if r == "full" else r))


def lora_points(profile: str | Profile, ranks: Iterable[Any] | None = None) -> Points:
    p = study_profile(profile, "lora")
    ranks = lora_grid(profile) if ranks is None else list(ranks)
    return {r: (p, {"dt_overrides": (("lora_rank", r),)}) for r in ranks}


def lora_ranks(profile: str | Profile, ranks: Iterable[Any] | None = None) -> dict[Any, list[dict]]:
    """Table II: LLM-CRDT at each LoRA rank (0 = frozen backbone, "full" = full fine-tuning)."""
    points = lora_points(profile, ranks)
    return {r: recs["llm_crdt"] for r, recs in _run_points(profile, points, ["llm_crdt"], "lora").items()}


def context_points(profile: str | Profile, context_lens: Iterable[int] | None = None,
                   layers: Iterable[int] | None = None) -> Points:
    from ..learn.backbones import GPT2_NAMES, weights_available
    p, sc = study_profile(profile, "context"), study_config(profile)
    context_lens = list(sc.context_lens if context_lens is None else context_lens)
    layers = list(sc.backbone_layers if layers is None else layers)
    variants = {f"smollm2:{n}": (("backbone", "smollm2"), ("n_layers", n)) for n in layers}
    variants |= {g: (("backbone", g), ("n_layers", None)) for g in GPT2_NAMES if weights_available(g)}
    return {(name, k): (p, {"dt_overrides": ov + (("context_len", k),)})
            for name, ov in variants.items() for k in context_lens}


def context_and_backbone(profile: str | Profile, context_lens: Iterable[int] | None = None,
                         layers: Iterable[int] | None = None) -> dict[tuple[str, int], list[dict]]:
    """Fig. 8 and Table III: LLM-CRDT for each (backbone, context length K). The backbones are
    the embedded SmolLM2 truncated to each of ``layers`` ("smollm2:<L>"), and every GPT-2 whose
    weights are present locally ("gpt2", ...)."""
    points = context_points(profile, context_lens, layers)
    return {nk: recs["llm_crdt"] for nk, recs in _run_points(profile, points, ["llm_crdt"], "context").items()}


def main_work(profile: str | Profile) -> list[tuple]:
    """The main comparison's jobs (pages 02-03, and page 06's flights at Table I), as
    (profile, job, schedulers, checkpoints): every method with its budget check, and the last
    LLM-CRDT models under every scheduler."""
    from ..sim.allocator import SCHEDULERS

    prof = load_profile(profile)
    work = [(p, j, ("optimal",), ("last", "half")) for p, j in ex.tasks(prof, ex.METHODS)]
    return work + [(p, j, SCHEDULERS, ("last",)) for p, j in ex.tasks(prof, ["llm_crdt"])]


def book_work(profile: str | Profile) -> list[tuple]:
    """Every job that every page of the book asks for at its default parameters, as
    (profile, job, schedulers, checkpoints): the main comparison's (:func:`main_work`), then each
    study's points. ``make book`` computes them in one pool before executing the pages, so no core
    waits at the end of a page; each page still computes whatever it finds missing."""
    return [item for items in book_parts(profile).values() for item in items]


def book_parts(profile: str | Profile) -> dict[str, list[tuple]]:
    """:func:`book_work`'s items by the part of the book that asks for them: ``"main"``
    (:func:`main_work`), then each of :data:`STUDIES`. A job two parts ask for is in both (a study
    point equal to the main one is the main comparison's job)."""
    from ..sim.allocator import SCHEDULERS

    prof, sc = load_profile(profile), study_config(profile)
    parts: dict[str, list[tuple]] = {"main": main_work(prof), **{s: [] for s in STUDIES}}

    def add(points: Points, methods: Iterable[str], study: str) -> None:
        parts[study].extend((p, j, ("optimal",), _checkpoints(prof, study)) for p, fields in points.values()
                            for p, j in ex.tasks(p, methods, study_seeds(prof, study), **fields))

    for parameter in SWEEPS:
        add(sweep_points(prof, parameter), sc.sweep_methods, "sweeps")
    add(quality_points(prof), ex.DT_FAMILY, "dataset")
    add(quantity_points(prof), ex.DT_FAMILY, "dataset")
    parts["schedulers"].extend((p, j, SCHEDULERS, ("last",)) for p in scheduler_points(prof).values()
                               for p, j in ex.tasks(p, ["llm_crdt"], study_seeds(prof, "schedulers")))
    add(lora_points(prof), ["llm_crdt"], "lora")
    add(context_points(prof), ["llm_crdt"], "context")
    return parts

"""Machine-readable results files: what each notebook measured, for the tests and the claims page.

Files live in ``$UAVDC_RESULTS`` (default ``results/``), one JSON file per page and profile:
``results/<name>/<page>.json``, where the name is the profile's (``cpu``) when its content is the
built-in profile's, and the name plus a hash of its content otherwise (``smoke-1a2b3c4d`` for
``smoke`` with overrides, or for another file called ``smoke.yaml``), so runs with other settings
never overwrite the book's. Each file records the profile's sections, the commit, the CPU family
and the precision of the decision transformers (:func:`uavdc_core.provenance.describe`). Writes are
atomic.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import json
import math
import os
import tempfile
from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .. import provenance
from ..cache import umask_mode

__all__ = ["results_dir", "results_name", "save_results", "load_results", "origin", "PageResults",
           "SystemModelResults", "BehaviourPoliciesResults", "OfflineComparisonResults", "SystemSettingsResults",
           "DatasetQualityResults", "SchedulerComparisonResults", "LoraRankResults", "ContextBackboneResults",
           "ClaimsResults", "Results", "Missing", "StaleResults"]


def results_name(profile) -> str:
    """The folder name of a profile's results (a Profile, a profile name or YAML path; any other
    string is used as it is, as a label)."""
    from ..profiles import PROFILE_NAMES, Profile, load_profile
    if isinstance(profile, str):
        if profile in PROFILE_NAMES or not profile.endswith((".yaml", ".yml")):
            return profile  # a built-in profile by name is its own content; anything else is a label
        profile = load_profile(profile)
    if not isinstance(profile, Profile):
        raise ValueError(f"profile must be a Profile, a profile name or a YAML path, got {profile!r}")
    return profile.results_name


def results_dir(profile) -> Path:
    d = Path(os.environ.get("UAVDC_RESULTS", "results")) / results_name(profile)
    d.mkdir(parents=True, exist_ok=True)
    return d


# A measured number under one of these keys is never NaN: a NaN there means a diverged model or a
# broken evaluation, and the page must stop instead of writing `null`. (An interval's half-width
# from one seed is NaN by design: it is unknown, and is written as null.)
_NEVER_NAN = ("mean", "efficiency", "full", "half")


def _plain(obj: Any, where: str = "") -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v, f"{where}.{k}" if where else str(k)) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v, where) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist(), where)
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        if math.isnan(f) and where.rsplit(".", 1)[-1] in _NEVER_NAN:
            raise ValueError(f"result {where} is NaN: a model diverged or an evaluation broke; not saved")
        return None if math.isnan(f) else f
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def origin(profile) -> dict[str, Any]:
    """What a results file of ``profile`` records of the machine: its CPU family and the precision
    that the profile's ``dt.precision`` resolves to here (:func:`uavdc_core.provenance.describe`)."""
    from ..profiles import load_profile
    sections = load_profile(profile).to_dict()["sections"]
    return provenance.describe((sections.get("dt") or {}).get("precision", "fp32"))


def save_results(page: str, profile, data: dict[str, Any]) -> Path:
    """Write ``data`` to results/<name>/<page>.json atomically (see :func:`results_name`); returns
    the path."""
    from ..profiles import Profile
    path = results_dir(profile) / f"{page}.json"
    if isinstance(profile, Profile):
        data = {"profile_sections": profile.to_dict()["sections"], "commit": provenance.commit(), **origin(profile),
                **data}
        profile = profile.name
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{page}-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump({"page": page, "profile": profile, **_plain(data)}, f, indent=1)
        os.chmod(tmp, umask_mode(0o666))  # mkstemp makes 0600: results are for every reader the umask allows
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_results(page: str, profile) -> dict[str, Any] | None:
    """The results of a page, or None when that page has not run at this profile."""
    path = results_dir(profile) / f"{page}.json"
    return json.loads(path.read_text()) if path.is_file() else None


# -- each page's results, typed --------------------------------------------------------------------
# A field without a default is one that the claims page reads: a file that lacks it (a renamed key,
# a page of another version) is a KeyError when it is loaded, never a quiet "not tested".

@dataclass
class PageResults:
    """The results one page writes (:meth:`save`) and the claims page reads by attribute (:class:`Results`)."""
    PAGE: ClassVar[str] = ""
    RENAMED: ClassVar[dict[str, str]] = {}
    """Old key -> field, for a file written before a field was renamed: it still loads under the new name."""
    origin_keys: dict[str, Any] = field(default_factory=dict, kw_only=True, repr=False, compare=False)
    """What :func:`save_results` adds to a file: the page, profile, its sections, commit and machine."""

    def data(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "origin_keys"}

    def save(self, profile, page: str | None = None) -> Path:
        return save_results(page or self.PAGE, profile, self.data())

    @classmethod
    def from_dict(cls, raw: dict[str, Any], page: str | None = None):
        renamed = {new: raw[old] for old, new in cls.RENAMED.items() if old in raw and new not in raw}
        raw = {**{k: v for k, v in raw.items() if k not in cls.RENAMED}, **renamed}   # a file's own new key wins
        names = [f.name for f in fields(cls) if f.name != "origin_keys"]
        required = [f.name for f in fields(cls) if f.name != "origin_keys" and f.default is MISSING]
        missing = [n for n in required if n not in raw]
        if missing:
            raise KeyError(f"results of {page or cls.PAGE} lack {', '.join(map(repr, missing))} "
                           f"({cls.__name__}): they were written by another version of the page; rebuild it")
        return cls(**{n: raw[n] for n in names if n in raw},
                   origin_keys={k: v for k, v in raw.items() if k not in names})

    @property
    def profile_sections(self) -> dict[str, Any] | None:
        return self.origin_keys.get("profile_sections")


@dataclass(kw_only=True)
class SystemModelResults(PageResults):
    PAGE: ClassVar[str] = "01_system_model"
    hover_power_w: float | None = None
    min_power: dict[str, float] | None = None
    coverage_radius_m: float | None = None
    allocator_check: dict[str, Any] | None = None
    lp_hungarian_max_gap: float | None = None
    reference: dict[str, Any] | None = None
    upper_bound: float | None = None
    upper_bound_per_episode: list[float] | None = None
    table1_ceiling: dict[str, Any]
    eval_seeds: list[int] | None = None


@dataclass(kw_only=True)
class BehaviourPoliciesResults(PageResults):
    PAGE: ClassVar[str] = "02_behaviour_policies"
    methods: dict[str, Any]
    reference: dict[str, Any]
    upper_bound: float
    datasets: dict[str, Any]
    heading: dict[str, Any]
    curves: dict[str, Any]
    behaviour_wall_s: dict[str, list[float]]
    collecting: dict[str, Any] | None = None
    """Per agent, the checkpoint that collected each seed's datasets (:func:`~.behaviour_page.collecting_checkpoints`):
    not the last one that ``methods`` scores where ``keep_best`` chose another."""
    seed_datasets: dict[str, Any] | None = None
    """Every training seed's SAC and TD3 dataset (:func:`~.behaviour_page.seed_datasets`); ``datasets`` is seed 0's."""


@dataclass(kw_only=True)
class OfflineComparisonResults(PageResults):
    PAGE: ClassVar[str] = "03_offline_comparison"
    methods: dict[str, Any]
    budget_check: dict[str, Any] | None = None
    paper: dict[str, float] | None = None
    reference: dict[str, Any]
    upper_bound: float
    behaviour_dataset: dict[str, Any]
    behaviour_dataset_per_seed: dict[int, float] | None = None
    critic_evidence: dict[int, Any] | None = None
    critic_check: dict[str, Any] | None = None
    paired: dict[str, Any] | None = None
    """LLM-CRDT − LLM-DT, LLM-CRDT − DT and LLM-DT − DT of the same seeds (:func:`studies.paired`)."""
    above_own_dataset: dict[str, Any] | None = None
    critic_tuning: dict[str, Any] | None = None
    q_guided: dict[str, Any] | None = None
    pull_ratio: float | None = None
    """Eq. (25)'s critic term's pull on the DT's actions over its MSE term's, late in training
    (:func:`~.offline_comparison.late_pull_ratio`); None where the page did not record it."""
    critic_greedy: dict[str, Any] | None = None
    """The critic-greedy probe (:func:`uavdc_core.pipeline.critic.greedy_summary`): per training seed, base
    and spread the mean validation return, and per base and spread the paired difference to the base."""
    critic_trust: dict[str, Any] | None = None
    """The committed probe of critic variants: "variants" (:func:`uavdc_core.pipeline.critic_trust.trust_summary`),
    "choice" (:func:`~uavdc_core.pipeline.critic_trust.choice`) and "data_spread"
    (:func:`~uavdc_core.pipeline.critic_trust.data_spread`)."""
    backbone: dict[str, Any] | None = None
    lam_mode: str | None = None
    dt_config: dict[str, Any] | None = None
    curves: dict[str, Any] | None = None
    sac_n_last_log: dict[str, float] | None = None
    mean_actions: dict[str, list[float]] | None = None


@dataclass(kw_only=True)
class SystemSettingsResults(PageResults):
    """Page 04, one file per sweep (``04_system_settings_<sweep>``)."""
    RENAMED: ClassVar[dict[str, str]] = {"paper_gain_over_dt_pct": "paper_sweep_gain_pct"}
    sweep: str | None = None
    values: list[Any] | None = None
    methods: dict[str, Any]
    reference: dict[str, Any] | None = None
    gain_over_dt_pct: dict[str, float | None]
    paper_sweep_gain_pct: float | None = None
    """The paper's gain for this sweep (:data:`~.paper.PAPER_SWEEP_GAIN_PCT`), over what
    :attr:`paper_sweep_gain_over` says: two of the four are "than the benchmarks", not over DT (review 10, B10-8)."""
    paper_sweep_gain_over: str | None = None
    """"dt" or "benchmarks" (:data:`~.paper.PAPER_SWEEP_GAIN_OVER`); None in a file written before it was stored."""
    seeds: list[int] | None = None
    study_overrides: dict[str, Any] | None = None
    budget_check: dict[str, Any] | None = None
    budget_check_points: dict[str, Any] | None = None


@dataclass(kw_only=True)
class DatasetQualityResults(PageResults):
    PAGE: ClassVar[str] = "05_dataset_quality"
    quality: dict[str, Any]
    quantity: dict[str, Any]
    fractions: list[float] | None = None
    seeds: list[int] | None = None
    study_overrides: dict[str, Any] | None = None
    paired: dict[str, Any] | None = None
    dataset_returns: dict[str, Any] | None = None
    """Each training seed's SAC and TD3 dataset: the mean return of its episodes (MB/J), by seed."""
    budget_check: dict[str, Any] | None = None
    budget_check_points: dict[str, Any] | None = None


@dataclass(kw_only=True)
class SchedulerComparisonResults(PageResults):
    PAGE: ClassVar[str] = "06_scheduler_comparison"
    parameter: str | None = None
    values: list[Any] | None = None
    results: dict[str, Any] | None = None
    gain_pct: dict[str, Any]
    max_gain_pct: float | None = None
    table_i: dict[str, Any] | None = None
    rb_contention: dict[str, Any] | None = None
    """:func:`~uavdc_core.pipeline.studies.rb_contention` along the planner's flights."""
    rb_contention_llm_crdt: dict[str, Any] | None = None
    """The same along the main comparison's LLM-CRDT flights."""
    contended: dict[str, Any] | None = None
    """Fig. 7's contended point (the same models, M = ``n_rbs``): its ``table``, ``paired`` gains and
    ``rb_contention`` ({flier: counts})."""
    table_i_gain_pct: dict[str, Any] | None = None
    table_i_paired: dict[str, Any]
    table_i_seeds: list[int] | None = None
    paper_max_gain_pct: float | None = None
    seeds: list[int] | None = None


@dataclass(kw_only=True)
class LoraRankResults(PageResults):
    PAGE: ClassVar[str] = "07_lora_rank"
    ranks: list[str] | None = None
    efficiency: dict[str, Any]
    gpt2_counts: dict[str, Any] | None = None
    gpt2_increments_match_paper: bool | None = None
    trained_counts: dict[str, Any] | None = None
    backbone: dict[str, Any] | None = None
    paper: dict[str, Any] | None = None
    budget_check: dict[str, Any] | None = None
    budget_check_points: dict[str, Any] | None = None


@dataclass(kw_only=True)
class ContextBackboneResults(PageResults):
    PAGE: ClassVar[str] = "08_context_and_backbone"
    context_lens: list[int] | None = None
    layers: list[int] | None = None
    backbones: dict[str, Any] | None = None
    used: list[str] | None = None
    efficiency: dict[str, Any] | None = None
    smollm2: list[dict[str, Any]]
    """One row per (SmolLM2 depth, K): the efficiencies typed for the claims page."""
    budget_check: dict[str, Any] | None = None
    budget_check_points: dict[str, Any] | None = None


@dataclass(kw_only=True)
class ClaimsResults(PageResults):
    PAGE: ClassVar[str] = "09_claims"
    rows: list[dict[str, Any]]
    counts: dict[str, int]
    audit_context: str = ""
    """What every ceiling-audit row's shares are of (:func:`~.audit.ceiling_context`), said once: the audit table's
    caption and the landing page's finding give it (review 18, B18-11)."""


# -- the results of one profile, read together -------------------------------------------------
class Missing(Exception):
    """A results file a claim needs has not been written at this profile (its page has not run)."""


class StaleResults(ValueError):
    """Two results files of one profile come from different commits, profile settings, CPU families
    or precisions (:mod:`uavdc_core.provenance`)."""


class Results:
    """The results files of one profile, each read once, all from the same commit, settings, CPU
    family and precision: a file written otherwise than the first one read is
    an error naming the stale page and how to rebuild it, never a silent mix."""

    def __init__(self, profile: str):
        self.profile = profile
        self._pages: dict[str, PageResults | None] = {}
        self._origin: tuple[str, dict] | None = None

    def get(self, cls: type[PageResults], page: str | None = None) -> PageResults | None:
        """The results of ``page`` (by default ``cls.PAGE``) as ``cls``, or None where it has not run."""
        page = page or cls.PAGE
        if page not in self._pages:
            r = load_results(page, self.profile)
            if r is not None:
                self._check_origin(page, r)
            self._pages[page] = None if r is None else cls.from_dict(r, page)
        return self._pages[page]

    def sections(self) -> dict | None:
        """The profile sections the results were written with (None for files without them)."""
        return next((r.profile_sections for r in self._pages.values() if r and r.profile_sections), None)

    def __getitem__(self, key: type[PageResults] | tuple[type[PageResults], str]) -> PageResults:
        """``results[OfflineComparisonResults]``, or ``results[SystemSettingsResults, page]``: the
        page's results, or :class:`Missing`."""
        cls, page = key if isinstance(key, tuple) else (key, None)
        r = self.get(cls, page)
        if r is None:
            raise Missing(page or cls.PAGE)
        return r

    def _check_origin(self, page: str, r: dict) -> None:
        if self._origin is None:
            self._origin = (page, r)
            return
        first, f = self._origin
        for field in ("commit", "profile_sections", "cpu_family", "dt_precision"):
            a, b = f.get(field), r.get(field)
            if a is not None and b is not None and a != b:
                what = {"commit": f"commit {str(b)[:12]} against {str(a)[:12]}",
                        "profile_sections": "other profile settings",
                        "cpu_family": f"CPU family {b} against {a}",
                        "dt_precision": f"DT precision {b} against {a}"}[field]
                raise StaleResults(f"results of profile {self.profile!r} are mixed: {page} was written with {what} "
                                   f"than {first}; rebuild the book (make book PROFILE={self.profile}) so that every "
                                   "page comes from one commit, one CPU family and one precision")

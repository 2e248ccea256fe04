"""Why a claim is not judged at this build and where it would be: whether the models it compares
are at their plateau (:func:`budget_gap`), the first built-in profile that fills every gap
(:class:`~uavdc_core.report.verdicts.Gap`) of the claim, and what building it costs (from the plan
of ``uavdc jobs plan``). The cost is said briefly on each row; what it counts is said once, in the
claims page's rules table (:func:`uavdc_core.report.rules.verdict_meanings`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import functools
from typing import Callable, Collection

from .verdicts import NO_GAPS, Gap

__all__ = ["CANDIDATES", "plan_cost", "where_tested", "not_run", "budget_gap", "trains_more"]

CANDIDATES = ("cpu", "full", "paper")
"""The built-in profiles a reader could build instead, cheapest first."""
_BUDGETS = ("behaviour", "dataset", "baselines", "dt")
"""The sections that hold a profile's training budgets."""
_BUDGET_FIELDS = ("steps", "total_timesteps", "n_trajectories")
"""Their fields that say how long a model trains, or on how much data."""


def plan_cost(profile: str) -> tuple[int, float] | None:
    """Jobs and core-hours still to run for the whole book at ``profile`` in this cache, as
    ``uavdc jobs plan`` prints them (None for a profile that cannot be planned here)."""
    return _plan_cost(profile, str(_cache_root()))


def _cache_root():
    from ..cache import cache_root
    return cache_root()


@functools.lru_cache(maxsize=None)
def _plan_cost(profile: str, _root: str) -> tuple[int, float] | None:
    from ..pipeline import jobs
    try:
        total = jobs.plan(jobs.book_graph(profile))[-1]
    except (ValueError, FileNotFoundError):
        return None
    return int(total["jobs"]), float(total["core_hours"])


def _cost_words(profile: str, cost: Callable[[str], tuple[int, float] | None]) -> str:
    """The jobs of the profile's whole book and the core-hours those not in this cache still need, briefly."""
    c = cost(profile)
    return f"{c[0]:,} jobs, {c[1]:,.1f} core-hours" if c else f"its core-hours: `uavdc jobs plan --profile {profile}`"


def _tests(c, name: str, gaps: frozenset[Gap], current: dict | None) -> bool:
    """Whether the built-in profile ``name`` fills every gap that keeps this build from judging ``c``."""
    from ..pipeline.studies import study_config, study_overrides
    from ..profiles import load_profile
    from .pages import page_study

    prof = load_profile(name)
    sc = study_config(prof)
    if c.study and study_overrides(prof, page_study(c.page)):
        return False
    if c.grid is not None and c.grid(sc.to_dict()):  # its points cannot test the claim, whatever this build lacks
        return False
    if Gap.PLATEAU in gaps and current is not None:
        return trains_more(prof.to_dict()["sections"], current)
    return True


def trains_more(candidate: dict, current: dict) -> bool:
    """Whether the profile sections ``candidate`` train longer than ``current`` somewhere (a larger budget of
    :data:`_BUDGET_FIELDS`, or one ``current`` does not set) or on more training seeds: what a plateau not yet shown
    needs, a larger budget where the score still rises, more seeds where they disagree. A profile whose budgets
    and seeds are all at most this build's cannot show it."""
    def seeds(sections: dict) -> int:
        return len((sections.get("evaluation") or {}).get("train_seeds") or ())

    have, now = _budget_leaves(candidate), _budget_leaves(current)

    def current_of(path: tuple[str, ...]) -> float | None:  # a method's own budget, else its section's shared one
        return now.get(path, now.get((path[0], path[-1])))

    return seeds(candidate) > seeds(current) or any(
        current_of(k) is None or v > current_of(k) for k, v in have.items())


def _budget_leaves(sections: dict) -> dict[tuple[str, ...], float]:
    """The numeric :data:`_BUDGET_FIELDS` of the budget sections, by path: ``("dt", "llm_crdt", "steps")``
    (a dotted override key ``llm_crdt.steps`` of the ``dt`` section reads as the same path)."""
    found: dict[tuple[str, ...], float] = {}

    def walk(d: dict, path: tuple[str, ...]) -> None:
        for k, v in (d or {}).items():
            where = (*path, *str(k).split("."))
            if isinstance(v, dict):
                walk(v, where)
            elif where[-1] in _BUDGET_FIELDS and isinstance(v, (int, float)) and not isinstance(v, bool):
                found[where] = float(v)
    for name in _BUDGETS:
        walk(sections.get(name) or {}, (name,))
    return found


def where_tested(c, gaps: frozenset[Gap], profile: str, current: dict | None,
                 cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> str:
    """The sentence a claim this build cannot judge (fully) ends with: the first built-in profile
    that would judge it, and what that profile costs: "would be", on the conditions no setting promises, its models'
    plateau and the premise its data must meet (review 24, B24-4: "tested at" read as a result already had)."""
    conds = [w for g, w in ((Gap.PLATEAU, "its models reach their plateau"), (Gap.PREMISE, "its data meet the premise"))
             if g in gaps]
    cond = f", if {' and '.join(conds)} there" if conds else ""
    for name in CANDIDATES:
        if name != profile and _tests(c, name, gaps - {Gap.PREMISE}, current):
            return f"would be tested at profile {name} ({_cost_words(name, cost)}){cond}"
    return "no built-in profile tests it: a profile with other budgets or points would"


def not_run(what: str, profile: str, cost: Callable[[str], tuple[int, float] | None]) -> str:
    return f"{what} at this profile: make book PROFILE={profile} runs it ({_cost_words(profile, cost)})"


def budget_gap(res, methods, where: str, study: str | None, points: Collection[str] | None = None
               ) -> tuple[str | None, frozenset[Gap]]:
    """Why the models a claim compares (``methods``, in the results ``res`` of a page) are not shown
    to be at their plateau (None if they are), and what a profile that tests the claim must have.
    ``study`` names the study whose models they are (None: the main comparison's). A study is judged
    on its own budget check, point by point
    (:func:`uavdc_core.pipeline.studies.budget_checks`): page 03's says only that the main
    comparison's models are at their plateau, not that a model on a tenth of the data or at another
    context length is. ``points``: the points of the check the claim compares (their names in the
    check); a model off plateau at other points only does not count against it."""
    from ..pipeline.experiments import LABELS
    from ..pipeline.studies import overrides_in

    budget = res.budget_check
    if budget is None and study and res.profile_sections is not None:
        if overrides_in(res.profile_sections.get("studies") or {}, study):
            return ("the study is a demonstration: it runs at smaller budgets than the main comparison "
                    "(`studies.overrides`) and has no budget check, so its models are not shown to be at their "
                    "plateau"), frozenset({Gap.OVERRIDES})
    if not budget:
        return (f"{where} has no budget check at this profile: its models are not shown to be at their plateau",
                frozenset({Gap.OVERRIDES if study else Gap.PLATEAU}))
    def off(m: str) -> list[str] | None:  # where m is off its plateau (None: not said where)
        c = budget.get(m, {})
        if c.get("at_plateau"):
            return []
        where_off = c.get("not_at_plateau")
        if not where_off:
            return None
        return [p for p in where_off if points is None or p in points]
    bad = [LABELS.get(m, m) + (f" (at {', '.join(o)})" if o else "") for m in methods
           if (o := off(m)) is None or o]
    if bad:
        return f"not at plateau in {where}: {', '.join(bad)}", frozenset({Gap.PLATEAU})   # not "(the … sweep (paper Fig. 5 (c)))": B23-3
    return None, NO_GAPS

"""A sweep page's closing on the DT family's gain over DT (Section V-A: "LLM-DT achieves noticeable improvements over
DT") and on the critic's share of it (LLM-CRDT − LLM-DT): each point seed by seed by the one per-seed rule and paired
by seed, read as the claims page reads a paired difference (:func:`~.verdicts.paired_outcome`). Moved out of
:mod:`~.study_pages` (which re-exports them) for size."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words results; editing it retrains nothing (see cache.code_version)

from . import pages
from .rules import (POINT_UNITS, and_list, own_gains, paired_difference, pairs_words, point_words, seed_sides,
                    sides_words, signed)
from .verdicts import EQUAL_MARGIN, WITHIN, WORD, paired_outcome

__all__ = ["PAPER_OVER_DT", "LLM_DT_GAIN", "point_namer", "over_dt_outcomes", "paired_over_dt_words", "whose_gain_words",
           "over_dt_words", "critic_seed_words"]

PAPER_OVER_DT = "“LLM-DT achieves noticeable improvements over DT”"
"""The paper's claim of the backbone's gain (Section V-A), set beside the paired reading that decides, never beside a
count of seeds alone (review 16, B16-1)."""
LLM_DT_GAIN = "LLM-DT's (pre-trained weights, frozen and adapted with LoRA)"
"""Whose a gain over DT is where the critic adds nothing beyond the margin (review 8, B-2: not the backbone's alone)."""


def point_namer(sweep: str | None):
    """How the closing names a point: "N = 10" (:func:`~.rules.point_words`), or the bare value of a sweep without
    units."""
    return (lambda v: point_words(sweep, v)) if sweep in POINT_UNITS else (lambda v: f"{float(v):g}")


def over_dt_outcomes(m: dict, points: list, a: str) -> dict:
    """At each of ``points``, method ``a`` − DT paired by seed (:func:`~.rules.paired_difference`, MB/J) and its outcome
    against DT's mean as the claims page reads it: {point: (difference, outcome)}, points without per-seed values
    left out."""
    got = {v: paired_difference(m[a][v], m["dt"][v]) for v in points}
    return {v: (d, paired_outcome(d, m["dt"][v]["mean"])) for v, d in got.items() if d}


def paired_over_dt_words(m: dict, points: list, sweep: str | None) -> str:
    """LLM-CRDT − DT and LLM-DT − DT at each point, paired by seed, with each outcome, and where that shows the paper's
    claim (review 16, B16-1: the per-seed count was set beside the paper's words while these intervals were undecided
    at most points): "Paired by seed, …: LLM-CRDT − DT (MB/J) at N = 10 +0.089 ± 0.136: undecided, …; so by the
    paired intervals the paper's “LLM-DT achieves …” is shown at no point of this sweep"; "" without per-seed values."""
    name, parts = point_namer(sweep), []
    for a, who in (("llm_crdt", "LLM-CRDT"), ("llm_dt", "LLM-DT")):
        if got := over_dt_outcomes(m, points, a):
            parts.append(f"{who} − DT{' (MB/J)' * (not parts)} " + ", ".join(
                f"at {name(v)} {pages.fmt_ci(d, sign=True)}: {WORD[o]}" for v, (d, o) in got.items()))
    backbone = over_dt_outcomes(m, points, "llm_dt")
    if not backbone:
        return ""
    shown = [v for v, (_, o) in backbone.items() if o == 1]
    where = ("at every point" if len(shown) == len(backbone) else
             f"at {and_list([name(v) for v in shown])} only" if shown else "at no point of this sweep")
    return (f" Paired by seed, as the claims page decides: {'; '.join(parts)}; so by the paired intervals the paper's "
            f"{PAPER_OVER_DT} is shown {where}.")


def whose_gain_words(m: dict, points: list, sweep: str | None, each: str = "") -> str:
    """Where LLM-CRDT − LLM-DT lies within the margin at every one of ``points``, whose the gain over DT is: LLM-DT's
    only at the points where that gain (LLM-CRDT − DT, paired by seed, :func:`over_dt_outcomes`) is itself shown above;
    elsewhere it is not shown, and the clause gives its outcome at each such point (review 16, B16-1: +215.5 % with an
    interval from −100 % was read as LLM-DT's gain). The one sentence of the sweep pages' closings and the claims rows
    (``each``: the points' intervals, where the sentence gives them; else the count of points): "LLM-CRDT − LLM-DT,
    paired by seed, lies within ±5 % of LLM-DT's mean at every point (2 of 2), so a gain of LLM-CRDT over DT would be
    LLM-DT's …, not the critic's; but that gain is not shown at 2 of 2 points (LLM-CRDT − DT, paired by seed: undecided
    at N = 10 and N = 20)"."""
    margin, name, n = f"±{100 * EQUAL_MARGIN:g} %", point_namer(sweep), len(points)
    head = (f"LLM-CRDT − LLM-DT, paired by seed, lies within {margin} of LLM-DT's mean at every point "
            f"({f'{each} MB/J' if each else f'{n} of {n}'})")
    gain = over_dt_outcomes(m, points, "llm_crdt")
    shown = [v for v in points if v in gain and gain[v][1] == 1]
    if len(shown) == n:
        return f"{head}, so LLM-CRDT's gain over DT is {LLM_DT_GAIN}, not the critic's"
    by: dict[int | None, list[str]] = {}   # the points where the gain over DT is not shown, by their outcome
    for v in points:
        if v not in shown:
            by.setdefault(gain[v][1] if v in gain else None, []).append(name(v))
    why = "; ".join(f"{WORD.get(o, 'not measured')} at {and_list(at)}" for o, at in by.items())
    # what the "so" rests on is said first: a "but" without it contrasts with nothing (review 18, B18-2)
    return (f"{head}, so a gain of LLM-CRDT over DT would be {LLM_DT_GAIN}, not the critic's; "
            + (f"it is shown at {and_list([name(v) for v in shown])} only, not at {n - len(shown)} of {n} point"
               f"{'s' * (n > 1)}" if shown else f"but that gain is not shown at {n - len(shown)} of {n} point{'s' * (n > 1)}")
            + f" (LLM-CRDT − DT, paired by seed: {why})")


def over_dt_words(res: dict) -> str:
    """A sweep page's LLM-CRDT and LLM-DT against DT over all its points (its results file, as a dict):
    on how many (point, seed) pairs each lies above DT (:func:`~.rules.pairs_words`, the claims' per-seed
    rule), then each point's paired difference over DT with its outcome, beside which alone the paper's claim stands
    (:func:`paired_over_dt_words`; review 16, B16-1), and whether LLM-CRDT − LLM-DT, paired, lies within the ±5 %
    margin of LLM-DT's mean at every point, where a gain over DT that is shown is then LLM-DT's (review 7, item 4:
    no row said so; :func:`whose_gain_words`)."""
    m, sweep = res.get("methods") or {}, res.get("sweep")
    if not {"llm_crdt", "llm_dt", "dt"} <= set(m):
        return ""
    points = sorted((v for v in m["llm_crdt"] if v in m["dt"] and v in m["llm_dt"]), key=float)
    crdt, llm = (pairs_words({v: m[a][v] for v in points}, m["dt"], name, "DT")
                 for a, name in (("llm_crdt", "LLM-CRDT"), ("llm_dt", "LLM-DT")))
    if not (points and crdt and llm):
        return ""
    margin = f"±{100 * EQUAL_MARGIN:g} %"
    words = (f"Over all {len(points)} points of this sweep, seed by seed (a seed counts only beyond {margin}): {crdt}; "
             f"{llm}." + paired_over_dt_words(m, points, sweep))
    diffs = {v: paired_difference(m["llm_crdt"][v], m["llm_dt"][v]) for v in points}
    within = [v for v, d in diffs.items() if d and paired_outcome(d, m["llm_dt"][v]["mean"]) == WITHIN]
    name = point_namer(sweep)
    # each point's paired interval, in both branches: the undecided ones too (review 14, B14-4; review 15, B15-5)
    each = ", ".join(f"at {name(v)} {pages.fmt_ci(d, digits=4, sign=True)}" for v, d in diffs.items() if d)
    if len(within) == len(points):
        return f"{words} {whose_gain_words(m, points, sweep, each)}."
    at = and_list([point_words(sweep, v) for v in within]) if sweep in POINT_UNITS else f"{len(within)} points"
    return words + (f" LLM-CRDT − LLM-DT, paired{f' ({each} MB/J)' if each else ''}, lies within {margin} of "
                    "LLM-DT's mean at "
                    + (f"{at} only" if within else "no point")
                    + "; elsewhere its interval reaches beyond the margin, so by the intervals the critic's share of "
                      "the gain over DT is not settled there." + critic_seed_words(m, points, within, sweep))


def critic_seed_words(m: dict, points: list, within: list, sweep: str) -> str:
    """Where the interval of LLM-CRDT − LLM-DT is undecided, the same points read seed by seed by the one
    per-seed rule (:func:`~.rules.sides_words`), and every (point, seed) pair of the sweep counted
    (:func:`~.rules.pairs_words`): review 10, B10-2, an interval wide against the margin says "not settled"
    where both seeds lie level with LLM-DT. A point level on every seed gives its paired interval and outcome beside
    that, never "the critic changing nothing", which neither shows (review 16, B16-2: ±0.034 MB/J, about 35 % of
    LLM-DT's mean)."""
    crdt, llm = m["llm_crdt"], m["llm_dt"]
    rest = [v for v in points if v not in within and seed_sides(crdt[v], llm[v])]
    if not rest:
        return ""
    name = point_namer(sweep)

    def level(v) -> str:   # every seed level, but the interval is not: say both, as the landing page does
        if any(seed_sides(crdt[v], llm[v])):
            return ""
        d, ref = paired_difference(crdt[v], llm[v]), llm[v]["mean"]
        return (f", though paired by seed {WORD[paired_outcome(d, ref)]} ({pages.fmt_ci(d, digits=4, sign=True)} MB/J, "
                f"against ±{100 * EQUAL_MARGIN:g} % of LLM-DT's mean, ±{EQUAL_MARGIN * abs(ref):.4f} MB/J)")
    each = "; ".join(f"at {name(v)} " + ", ".join(map(signed, own_gains(crdt[v], llm[v])))
                     + f": {sides_words(crdt[v], llm[v])}{level(v)}" for v in rest)
    # "inside", not "within": the rules table keeps "within ±5 %" for a paired interval (review 16, B16-3)
    pairs = pairs_words({v: crdt[v] for v in points}, llm, "LLM-CRDT", "LLM-DT")
    return (f" Seed by seed (each seed's own gain over the same seed's LLM-DT, a seed level inside "
            f"±{100 * EQUAL_MARGIN:g} %): {each}; over all {len(points)} points, {pairs}.")

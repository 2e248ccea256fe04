"""The shape of a curve along a sweep (rises, falls, rises then falls, …), read step by step by the one
per-seed rule of :mod:`uavdc_core.report.rules` (each step within ±5 % of its start is level), by the means
and seed by seed; :mod:`~uavdc_core.report.rules` re-exports every name here, so the claims page, the
sweep pages and the found sections read one rule."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

from .verdicts import EQUAL_MARGIN

__all__ = ["shape_kind", "seed_shapes", "shape_reading", "shapes_words", "shape_words", "DISAGREE", "DIFFER"]

DISAGREE = "the seeds disagree on a step"
"""The group of :func:`shapes_words` for a method whose seeds lie on opposite sides on some step."""
DIFFER = "not every seed shows the means' shape"
"""The group of :func:`shapes_words` for a method whose seeds never lie on opposite sides, but whose
curves seed by seed are not all the means' shape (a seed level on a step where the means move)."""


def _steps(xs: list[float]) -> list[int]:
    """Each step of a curve, +1/-1 beyond ±5 % of its start, else 0, as :func:`~.rules.seed_sides` reads a seed."""
    return [1 if b - a > EQUAL_MARGIN * abs(a) else -1 if b - a < -EQUAL_MARGIN * abs(a) else 0 for a, b in zip(xs, xs[1:])]


def shape_kind(means: list[float], steps: list[int] | None = None) -> str:
    """A curve's shape by its means in order (or its ``steps``, :func:`_steps`), a step within ±5 % level
    (review 8, B-9): "rises" or "falls" for one step (review 9, B9-9), "rises throughout", "stays level
    throughout", "rises then falls", "rises then stays level", … or "moves both ways" (two turns or more)."""
    s = _steps(list(means)) if steps is None else list(steps)
    runs = [k for i, k in enumerate(s) if not i or k != s[i - 1]]
    words = [{1: "rises", -1: "falls", 0: "stays level"}[k] for k in runs] or ["stays level"]
    if np.count_nonzero(np.diff([k for k in s if k])) > 1:   # turns: a level step between two rises is none
        return "moves both ways"
    if len(words) == 1:
        return words[0] + " throughout" * (len(s) > 1)
    return ", ".join(words[:-1]) + (", then " if len(words) > 2 else " then ") + words[-1]


def seed_shapes(per: dict[str, dict], sweep: str) -> tuple[str, bool]:
    """Each seed's curve over a sweep ({point: summary}), each step by :func:`~.rules.seed_sides`, and whether
    the seeds disagree on a step: ("the seeds disagree at H = 100 m → H = 150 m (+140.3 %, −6.4 %): seed 0 rises
    throughout, seed 1 rises then falls", True), ("seed by seed: seed 0 falls then stays level, seed 1 stays
    level then rises", False), ("so does every seed", False); ("", False) without values."""
    from .rules import own_gains, point_words, seed_sides, signed   # rules re-exports this module: import when called
    vals = sorted(per, key=float)
    steps = [seed_sides(per[b], per[a]) for a, b in zip(vals, vals[1:])]
    if not steps or not all(steps) or len({len(s) for s in steps}) > 1:
        return "", False
    kinds = [shape_kind([], [s[i] for s in steps]) for i in range(len(steps[0]))]
    if set(kinds) == {shape_kind([per[v]["mean"] for v in vals])}:
        return "so does every seed", False
    odd = [f"{point_words(sweep, a)} → {point_words(sweep, b)} ("   # each point with its unit, as every page writes it
           + ", ".join(map(signed, own_gains(per[b], per[a]))) + ")" for (a, b), s in zip(zip(vals, vals[1:]), steps)
           if {1, -1} <= set(s)]
    seeds = ", ".join(f"seed {i} {k}" for i, k in enumerate(kinds))
    return (f"the seeds disagree at {' and '.join(odd)}: {seeds}", True) if odd else (f"seed by seed: {seeds}", False)


def shape_reading(per: dict[str, dict], sweep: str) -> tuple[str, str]:
    """A method's curve as the pages count it (review 9, item (c); review 10, B10-5): (its shape, where every
    seed shows the means' shape (:func:`seed_shapes`) or there are no per-seed values, else ""; its words: that
    shape, or the means' shape with the seeds' own: "by the means rises; the seeds disagree at N = 10 → N = 20
    (+196.8 %, −69.6 %): seed 0 rises, seed 1 falls", "by the means falls then rises; seed by seed: seed 0 falls
    then stays level, seed 1 stays level then rises")."""
    kind = shape_kind([per[v]["mean"] for v in sorted(per, key=float)])
    seeds, _ = seed_shapes(per, sweep)
    return (kind, kind) if seeds in ("", "so does every seed") else ("", f"by the means {kind}; {seeds}")


def shapes_words(methods: dict[str, dict[str, dict]], label, sweep: str = "height") -> str:
    """Every method's curve over a sweep (:func:`shape_reading`) grouped by shape, a method counted under a
    shape only where every seed shows it; the others apart, each with its seeds' words: those whose seeds
    disagree on a step (:data:`DISAGREE`), then those whose seeds differ from the means (:data:`DIFFER`):
    "rises then falls: none; rises throughout: SAC; the seeds disagree on a step: LLM-CRDT (by the means …)"."""
    kinds: dict[str, list[str]] = {"rises then falls": []}
    for m, per in methods.items():
        kind, words = shape_reading(per, sweep)
        group = kind or (DISAGREE if "; the seeds disagree at" in words else DIFFER)
        words = words.replace("; the seeds disagree at", "; at")   # the group says it once
        kinds.setdefault(group, []).append(label(m) + (f" ({words})" if not kind else ""))
    order = [k for k in kinds if k not in (DISAGREE, DIFFER)] + [k for k in (DISAGREE, DIFFER) if k in kinds]
    return "; ".join(f"{k}: {', '.join(kinds[k]) or 'none'}" for k in order)


def shape_words(vals: list[str], means: list[float], who: str = "LLM-CRDT's mean", per: dict[str, dict] | None = None) -> str:
    """The shape of a curve over height in words (:func:`shape_kind`), by its means, and with ``per``
    ({point: summary with per-seed "values"}) seed by seed (:func:`seed_shapes`; review 9, B9-3)."""
    from .rules import point_words
    peak, kind = int(np.argmax(means)), shape_kind(means)
    h = [point_words("height", v) for v in vals]
    seeds = seed_shapes(per, "height")[0] if per else ""
    where = {0: f"is highest at the lowest height, {h[0]}", len(vals) - 1: f"is highest at the greatest height, {h[-1]}"}
    head = (f"rises from {h[0]} to its peak at {h[peak]}, then falls to {h[-1]}" if kind == "rises then falls"
            else f"{where.get(peak, f'peaks at {h[peak]}')}: it {kind}")
    return f"{who} {head}" + (f" by the means; {seeds}" if seeds else "")

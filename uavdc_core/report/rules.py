"""The rules by which the claims page (:mod:`uavdc_core.report.claims`) decides, and the one table
that states them (:func:`rules_table`).

* **Which interval decides.** Two methods trained on the same training seeds are compared seed by
  seed: each seed's model against the same seed's model on the same evaluation episodes
  (:func:`seed_gain`, :func:`outcome`), so that the seed-to-seed spread they share drops out.
  Only where a page records no per-seed values, or against a reference policy (random, the
  planner: no training seeds, its interval over evaluation episodes), are the two own intervals
  compared, and then they must be disjoint (:func:`~uavdc_core.report.verdicts.compare`).
* **One rule per seed.** A seed counts above or below its reference only where its own gain lies
  beyond ±:data:`~.verdicts.EQUAL_MARGIN`; inside it the seed is level (:func:`seed_sides`). Every
  count "on every seed", "n of n" and "the seeds disagree" reads it.
* **No effect beyond the margin.** A paired interval inside ±:data:`~.verdicts.EQUAL_MARGIN` of its
  reference is an effect too small for the claims page to count, in either direction
  (:func:`~uavdc_core.report.verdicts.paired_outcome`): a directional claim that rests on it reads
  :data:`~uavdc_core.report.verdicts.NO_EFFECT`, not "inconclusive".
* **The paper's magnitude.** Where the paper states a number, the row says whether it lies inside,
  above or below our 95 % interval of the same paired quantity (:func:`magnitude_words`). It never
  decides a verdict: a verdict judges the paired interval's side of zero and of the margin, never the
  size of a gain against the paper's.
* **Little gain, saturation.** A gain that stops (beyond r = 16, K = 20) is judged paired (:func:`no_gain_outcome`).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

import numpy as np

from .verdicts import (EQUAL_MARGIN, HELD, INCONCLUSIVE, MEASURED, NO_EFFECT, NOT_HELD, NOT_TESTED, VERDICTS, WITHIN,
                       compare, paired_outcome, verdict_badge)
from .views import Table

__all__ = ["gain_side", "SWEEP_SYMBOL", "POINT_UNITS", "point_value", "point_words", "shape_words", "CONFIDENCE", "SEED_COUNTS", "REMARK1_TOLERANCE_MB", "GAIN_FLOOR", "floor_words", "seed_gain", "own_gains", "paired_difference", "effect_words", "PER_SEED", "outcome",
           "point_gains", "strongest", "sweep_gains", "seed_sides", "sides_words", "pairs_words", "seeds_words", "and_list", "below_on_every_seed", "seeds_below",
           "on_every_seed_words", "below_every_seed_points", "seeds_above", "no_gain_outcome", "signed", "largest", "bounds",
           "paper_position", "magnitude_words", "range_words", "shape_kind", "seed_shapes", "shape_reading", "shapes_words", "t_multiplier", "verdict_meanings",
           "rules_rows", "rules_table"]

SWEEP_SYMBOL = {"n_devices": "N", "d_max": "D_max", "omega_max": "ω_max", "height": "H"}
POINT_UNITS = {"n_devices": "", "d_max": " MB", "omega_max": " rad", "height": " m"}
"""Each swept parameter's unit, as Table I gives it (ω_max in radians: R_max = H tan ω_max, eq. 6)."""


def point_value(sweep: str, value: Any, data_unit: str = "MB") -> str:
    """A sweep's value as every page writes it, whatever the results file keys it as ("100.0", "100"):
    as Table I writes it, ω_max with one decimal ("1.0"), the others without trailing zeros, and
    its unit: "100 m", "1.0 rad", "50". ``data_unit``: D_max's unit, "MB" as the text and tables
    write it, or the figures' axes' ("Mbit", :func:`~uavdc_core.report.plotting.data_unit`)."""
    number = f"{float(value):.1f}" if sweep == "omega_max" else f"{float(value):g}"
    return number + (f" {data_unit}" if sweep == "d_max" else POINT_UNITS[sweep])


def point_words(sweep: str, value: Any, data_unit: str = "MB") -> str:
    """One point of a sweep: "H = 100 m", "ω_max = 0.8 rad", "N = 50" (:func:`point_value`)."""
    return f"{SWEEP_SYMBOL[sweep]} = {point_value(sweep, value, data_unit)}"
"""The symbol of each system sweep of Fig. 5, as a row names its points."""
CONFIDENCE = 0.95
"""The confidence of every interval the claims page reads (:func:`uavdc_core.sim.evaluation.mean_ci`)."""
SEED_COUNTS = (2, 3, 5)
"""The seed counts whose t multiplier the rules table gives: the smoke, cpu and full profiles'."""
REMARK1_TOLERANCE_MB = float(np.sqrt(np.finfo(float).eps))
"""Two optimal values of one slot (in MB) equal to within this are equal: the square root of
float64's machine epsilon, the usual tolerance of a floating-point equality. The LP's value is
measured on its rounded matching, so a real gap is a whole edge weight, far above it."""


GAIN_FLOOR = -100.0
"""No gain in % of one efficiency over another falls below it, neither the paired gain (the ratio of
the means) nor one seed's own gain (:func:`own_gains`): a paired gain's interval is cut there (its
summary then says so under "floor"), as the efficiencies' intervals are cut at zero."""


def seed_gain(a: dict, b: dict) -> dict[str, Any] | None:
    """The paired gain in % of ``a`` over ``b`` (summaries whose ``values`` are the same training
    seeds in order): each seed's difference a_i - b_i as a share of ``b``'s mean over the seeds, with
    its mean and 95 % interval; None where either lacks per-seed values. Its mean is (the ratio of
    the means − 1) × 100, and its interval is the paired difference's in % of the reference, so its sign is always
    the paired difference's. (The mean of the per-seed ratios a_i / b_i is not: seeds at -55.9 % and
    +62.2 % average +3.1 % where the means, and the paired difference, say 7.6 % below; review 4.)"""
    from ..sim.evaluation import mean_ci

    va, vb = np.asarray(a.get("values") or [], float), np.asarray(b.get("values") or [], float)
    if va.size == 0 or va.shape != vb.shape or not (vb > 0).all():
        return None
    g = mean_ci((100 * (va - vb) / vb.mean()).tolist(), CONFIDENCE)
    if g["low"] < GAIN_FLOOR:  # the t interval is symmetric, a gain is not: an efficiency is >= 0
        g = {**g, "low": GAIN_FLOOR, "floor": GAIN_FLOOR}
    return g


def paired_difference(a: dict, b: dict) -> dict[str, Any] | None:
    """a - b paired by training seed (summaries whose ``values`` are the same seeds in order): each
    seed's difference, with its mean and 95 % interval; None where either lacks per-seed values
    (or has one seed)."""
    from ..sim.evaluation import mean_ci

    va, vb = np.asarray(a.get("values") or [], float), np.asarray(b.get("values") or [], float)
    if va.size < 2 or va.shape != vb.shape:
        return None
    return mean_ci((va - vb).tolist(), CONFIDENCE)


def effect_words(d: dict, ref: float, who: str, what: str) -> str:
    """A paired difference ``d`` read as the claims page reads it (:func:`~.verdicts.paired_outcome`
    against ``who``'s mean ``ref``), as a clause about ``what`` (the thing whose effect it is): "an
    interval within ±5 % of LLM-DT's mean (±0.0125 MB/J): no effect of the critic beyond 5 %"."""
    o, m = paired_outcome(d, ref), f"±{100 * EQUAL_MARGIN:g} %"
    return {1: f"an interval above zero and beyond {m} of {who}'s mean: {what} helps",
            -1: f"an interval below zero and beyond {m} of {who}'s mean: {what} hurts",
            0: f"an interval that contains zero and reaches beyond {m} of {who}'s mean: neither an effect of {what} "
               "nor its absence is shown",
            WITHIN: f"an interval within {m} of {who}'s mean (±{EQUAL_MARGIN * abs(ref):.4f} MB/J): no effect of "
                    f"{what} beyond {100 * EQUAL_MARGIN:g} %"}[o]


def outcome(a: dict, b: dict) -> int:
    """``a`` against ``b``: on the per-seed gain where both carry per-seed values (+1 / -1 where its
    interval lies above / below zero, :data:`~.verdicts.WITHIN` inside the margin, else 0), or on
    disjoint intervals where they do not (:func:`~uavdc_core.report.verdicts.compare`)."""
    g = seed_gain(a, b)
    return compare(a, b) if g is None else paired_outcome(g, 100.0)


def point_gains(a: dict[str, dict], b: dict[str, dict], page_gain: dict[str, float | None] | None = None
                ) -> dict[str, tuple[dict, int]]:
    """At each point of a sweep, ``a``'s gain over ``b`` in % and its :func:`outcome`: the per-seed
    gain where the page recorded per-seed values, else the page's own gain (``page_gain``, no
    interval) and the unpaired comparison."""
    out = {}
    for v in a:
        if v not in b:
            continue
        g = seed_gain(a[v], b[v])
        if g is None:
            if (page_gain or {}).get(v) is None:
                continue
            g = {"mean": float(page_gain[v]), "ci95": float("nan")}
        out[v] = (g, outcome(a[v], b[v]))
    return out


def strongest(methods: dict[str, dict[str, dict]], exclude: str) -> dict[str, dict]:
    """At each point of a sweep, the summary of the strongest method other than ``exclude`` (the
    highest mean; its name under "method"): what a gain "than the benchmarks" is measured against."""
    points = {v for m, per in methods.items() if m != exclude for v in per}
    out = {}
    for v in points:
        name = max((m for m, per in methods.items() if m != exclude and v in per), key=lambda m: methods[m][v]["mean"])
        out[v] = {**methods[name][v], "method": name}
    return out


def sweep_gains(methods: dict[str, dict[str, dict]], gain_over_dt: dict | None, over: str = "dt"
                ) -> tuple[dict[str, dict], dict[str, tuple[dict, int]]]:
    """LLM-CRDT's :func:`point_gains` on a sweep page's ``methods`` over DT (``gain_over_dt``: the
    page's own ratio of means, where seeds are missing) or, ``over="benchmarks"``, over the
    :func:`strongest` other method at each point. Returns (the reference at each point, the gains)."""
    crdt = methods["llm_crdt"]
    ref = methods["dt"] if over == "dt" else strongest(methods, "llm_crdt")
    ratio = {v: 100 * (crdt[v]["mean"] / ref[v]["mean"] - 1) for v in crdt if v in ref and ref[v]["mean"] > 0}
    return ref, point_gains(crdt, ref, gain_over_dt if over == "dt" else ratio)


def own_gains(a: dict, b: dict) -> list[float]:
    """Each seed's own gain in % of ``a`` over ``b``: that seed's difference in % of that seed's
    reference, 100 (a_i / b_i - 1), never below :data:`GAIN_FLOOR`; [] where either lacks per-seed
    values. Their mean is not the paired gain (:func:`seed_gain`), which weighs every seed by the
    reference's mean."""
    va, vb = np.asarray(a.get("values") or [], float), np.asarray(b.get("values") or [], float)
    if va.size == 0 or va.shape != vb.shape or not (vb > 0).all():
        return []
    return (100 * (va / vb - 1)).tolist()


HEIGHT_RULE = ("a peak inside the sweep holds only if it lies above both ends, paired by seed; a highest point at an "
               "end goes against the claim if it lies above every other point; else inconclusive")
"""How the height row decides "rises then falls" (review 11, B11-3): in its note and in the rules table (review 20,
B20-3: "one table holds every rule")."""

PER_SEED = "per seed, each seed's own gain over the same seed's model"
"""How a row names the per-seed figures beside a paired gain (:func:`own_gains`)."""


def gain_side(gain_pct: float) -> int:
    """A gain in % (a mean's, a seed's, or its distance from the paper's number) read by the one margin:
    +1 beyond +:data:`~.verdicts.EQUAL_MARGIN`, -1 beyond −it, 0 ("level") inside it, as :func:`seed_sides`."""
    m = 100 * EQUAL_MARGIN
    return 1 if gain_pct > m else -1 if gain_pct < -m else 0


def seed_sides(a: dict, b: dict) -> list[int]:
    """Each training seed's side of ``a`` against ``b`` (paired by seed), the one rule of every per-seed
    count: +1 where that seed's own gain (:func:`own_gains`) lies above +:data:`~.verdicts.EQUAL_MARGIN`,
    -1 below −it, 0 ("level") inside it, as a paired interval inside the margin counts for neither
    side (a seed at −0.01 % is no seed "below"; review 7); [] without per-seed values of both, or from
    one seed."""
    va, vb = np.asarray(a.get("values") or [], float), np.asarray(b.get("values") or [], float)
    if va.size < 2 or va.shape != vb.shape:
        return []
    return [1 if d > EQUAL_MARGIN * abs(r) else -1 if d < -EQUAL_MARGIN * abs(r) else 0 for d, r in zip(va - vb, vb)]


def sides_words(a: dict, b: dict, digits: int = 1) -> str:
    """:func:`seed_sides` in words: "below on every seed (2 of 2)", "the seeds disagree", "below on 1
    of 2 seeds (one seed level, its own gain inside ±5 %: −0.0 %)", "level on every seed (each seed's own
    gain inside ±5 %)"; "" without per-seed values. A seed's status is said as the rules table defines
    "level" (its own gain inside the margin), never as its "within ±5 %", a paired interval wholly inside
    the margin (review 16, B16-3). ``digits``: the level seeds' gains' decimals, as the list beside it gives them
    (review 19, B19-4)."""
    sides = seed_sides(a, b)
    n, own = len(sides), own_gains(a, b)
    if not n:
        return ""
    if len(set(sides)) == 1 and sides[0]:
        return f"{'above' if sides[0] == 1 else 'below'} on every seed ({n} of {n})"
    level, m = [v for v, s in zip(own, sides) if s == 0], f"±{100 * EQUAL_MARGIN:g} %"
    head = "the seeds disagree" if {1, -1} <= set(sides) else \
        next((f"{w} on {sides.count(s)} of {n} seeds" for s, w in ((1, "above"), (-1, "below")) if s in sides), "")
    one = sides.count(0) == 1
    lv = (f"{'one seed' if one else f'{sides.count(0)} seeds'} level, {'its own gain' if one else 'their own gains'} "
          f"inside {m}" + (f": {', '.join(signed(v, ' %', digits) for v in level)}" if level else ""))
    if not head:
        return f"level on every seed (each seed's own gain inside {m})"
    return f"{head} ({lv})" if 0 in sides else head


def pairs_words(a: dict[str, dict], b: dict[str, dict], name: str, who: str) -> str:
    """Every (point, seed) pair of a sweep, ``a`` against ``b`` at each point ({point: summary}), by the
    one per-seed rule (:func:`seed_sides`), as a clause about ``name`` against ``who``: "LLM-CRDT lies
    above DT on every seed at every point (4 of 4)", or "LLM-CRDT against SAC, per (point, seed) pair:
    above 1, level 0, below 3 (of 4)"; "" without per-seed values."""
    sides = [s for v in a if v in b for s in seed_sides(a[v], b[v])]
    n = len(sides)
    if not n:
        return ""
    if len(set(sides)) == 1 and sides[0]:
        return f"{name} lies {'above' if sides[0] == 1 else 'below'} {who} on every seed at every point ({n} of {n})"
    return (f"{name} against {who}, per (point, seed) pair: above {sides.count(1)}, level {sides.count(0)}, "
            f"below {sides.count(-1)} (of {n})")


def seeds_words(gain: dict, a: dict, b: dict, at: str = "") -> str:
    """The seeds behind a paired gain of ``a`` over ``b`` (:func:`seed_gain`): each seed's own gain
    (:func:`own_gains`) and their count by the one per-seed rule (:func:`sides_words`): "; per seed,
    each seed's own gain over the same seed's model: −55.9 %, +62.2 %: the seeds disagree"; ``at``: the point
    they are of, where a row gives several ("at ω_max = 1.0 rad": review 18, B18-10)."""
    vals = own_gains(a, b)
    if len(vals) < 2:
        return ""
    sides = sides_words(a, b)
    where = f" {at}" if at else ""
    return f"; {PER_SEED}{where}: " + ", ".join(signed(v) for v in vals) + (f": {sides}" if sides else "")


def and_list(items: list[str]) -> str:
    """Names in a sentence: "a", "a and b", "a, b and c"."""
    return " and ".join(filter(None, [", ".join(items[:-1]), items[-1]])) if items else ""


def seeds_below(a: dict, b: dict) -> bool:
    """Whether ``a`` lies below ``b`` on every training seed (two seeds or more, paired by seed), each
    seed beyond the margin (:func:`seed_sides`)."""
    sides = seed_sides(a, b)
    return bool(sides) and all(s == -1 for s in sides)


def on_every_seed_words(e: dict[str, dict], keys: list[str], ref: str, side: str = "below") -> str:
    """The points of ``keys`` that lie ``side`` ("below" or "above") ``ref`` on every training seed
    (paired by seed, each seed beyond the margin: :func:`seed_sides`), which a verdict on the best
    point alone would leave unsaid: "r = 4 and full fine-tuning lie below r = 0 on every seed (2 of 2)"."""
    n, want = len(e[ref].get("values") or []), -1 if side == "below" else 1
    out = [k for k in keys if (sides := seed_sides(e[k], e[ref])) and all(s == want for s in sides)]
    name = lambda k: "full fine-tuning" if k == "full" else f"r = {k}"  # noqa: E731
    return and_list([name(k) for k in out]) + (f" lie{'s' * (len(out) == 1)} {side} {name(ref)} on every seed "
                                               f"({n} of {n})" if out else "")


def below_on_every_seed(e: dict[str, dict], keys: list[str], ref: str) -> str:
    """:func:`on_every_seed_words` below ``ref``."""
    return on_every_seed_words(e, keys, ref, "below")


def below_every_seed_points(methods: dict[str, dict[str, dict]], sweep: str) -> list[tuple[str, str]]:
    """The points of a sweep page's ``methods`` where LLM-CRDT lies below the strongest other method
    there (:func:`strongest`) on every training seed, as (the point in words, that method's key):
    what a claim of beating every benchmark, judged at one point, would otherwise leave to the sweep
    pages' text."""
    best, crdt = strongest(methods, "llm_crdt"), methods.get("llm_crdt") or {}
    return [(point_words(sweep, v), best[v]["method"]) for v in sorted(crdt, key=float)
            if v in best and seeds_below(crdt[v], best[v])]


def seeds_above(a: dict, b: dict) -> tuple[int, int] | None:
    """On how many of the training seeds ``a`` lies above ``b`` beyond the margin (:func:`seed_sides`),
    and of how many; None without per-seed values of both."""
    sides = seed_sides(a, b)
    return (sides.count(1), len(sides)) if sides else None


def no_gain_outcome(a: dict, b: dict) -> int:
    """A claim of little gain or saturation (``a``, the larger rank or K, over ``b``, r = 16 or K = 20),
    on the paired gain (:func:`seed_gain`): +1 (as claimed) where its 95 % interval lies wholly below
    +:data:`~.verdicts.EQUAL_MARGIN`, -1 where it lies wholly above it (a gain the claims count), else
    0. Without per-seed values it is 0: the means alone never decide (at two seeds a 5 % move of the
    means is within the seeds' spread)."""
    g = seed_gain(a, b)
    lo_hi = bounds(g) if g else None
    if lo_hi is None:
        return 0
    m = 100 * EQUAL_MARGIN
    return 1 if lo_hi[1] < m else (-1 if lo_hi[0] > m else 0)


def largest(gains: dict[str, tuple[dict, int]]) -> str:
    """The point of largest mean gain (an "up to" claim's point)."""
    return max(gains, key=lambda v: gains[v][0]["mean"])


def bounds(s: dict) -> tuple[float, float] | None:
    """The 95 % interval of a summary, or None where it is unknown (one seed)."""
    ci = s.get("ci95")
    if ci is None or not np.isfinite(ci):
        return None
    return s.get("low", s["mean"] - ci), s.get("high", s["mean"] + ci)


def paper_position(paper: float, s: dict) -> str | None:
    """Where the paper's number lies against our interval ``s`` of the same quantity: "inside",
    "above" or "below"; None where our interval is unknown."""
    b = bounds(s)
    if b is None:
        return None
    return "inside" if b[0] <= paper <= b[1] else ("above" if paper > b[1] else "below")


def signed(x: float, unit: str = " %", digits: int = 1) -> str:
    """A signed number with a true minus: "+2.4 %", "−15.2 %". A negative that rounds to zero keeps
    its sign ("−0.0 %"): a seed 0.01 % below its reference lies below it, which "+0.0 %" denied."""
    text = f"{0.0:.{digits}f}" if x == 0 else f"{x:+.{digits}f}"
    return text.replace("-", "−") + unit


def magnitude_words(paper: float, s: dict, where: str = "", unit: str = " %", other_system: bool = False,
                    ends_only: bool = False) -> str:
    """The sentence that sets the paper's number beside our interval of the same quantity, e.g.
    "the paper's 29.5 % lies below our 95 % interval at N = 50 (+31.0 to +40.2 %)"; ``ends_only``: without the
    interval's ends, for a clause that has just given them (a row's lead: review 20, B20-5)."""
    at = f" {where}" if where else ""
    system = " (measured at this build's system, not the paper's Table I)" if other_system else ""
    pos = paper_position(paper, s)
    if pos is None:
        return f"the paper's {paper:g}{unit} cannot be placed: our interval{at} is unknown (one seed){system}"
    if ends_only:
        return f"the paper's {paper:g}{unit} lies {pos} our 95 % interval{at}{system}"
    lo, hi = bounds(s)
    cut = floor_words(s)
    return f"the paper's {paper:g}{unit} lies {pos} our 95 % interval{at} ({signed(lo, '')} to {signed(hi, unit)}{cut}){system}"


def floor_words(s: dict) -> str:
    """", cut at −100 %" where a gain's interval was cut at :data:`GAIN_FLOOR`, else nothing."""
    return f", cut at {s['floor']:+g} %".replace("-", "−") if s.get("floor") is not None else ""


def range_words(gains: dict[str, tuple[dict, int]], sweep: str) -> str:
    """The range of the gain over every point of a sweep, negative points included: "from −9.0 %
    (N = 10) to +164.8 % (N = 20), 2 points"."""
    lo = min(gains, key=lambda v: gains[v][0]["mean"])
    hi = largest(gains)
    if lo == hi:
        return f"{signed(gains[hi][0]['mean'], ' %')} ({point_words(sweep, hi)}), one point"
    return (f"from {signed(gains[lo][0]['mean'], ' %')} ({point_words(sweep, lo)}) to "
            f"{signed(gains[hi][0]['mean'], ' %')} ({point_words(sweep, hi)}), {len(gains)} points")


def t_multiplier(n: int) -> float:
    """The Student-t multiplier of a 95 % interval over ``n`` seeds (n - 1 degrees of freedom)."""
    from scipy import stats
    return float(stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1))


def verdict_meanings() -> dict[str, str]:
    """What each verdict of :data:`~uavdc_core.report.verdicts.VERDICTS` means (every one is here)."""
    m = f"{100 * EQUAL_MARGIN:g} %"
    meanings = {
        HELD: "every comparison the claim makes goes its way: its paired interval lies above zero and not wholly "
              f"within ±{m} of its reference (an “up to” claim: at least one point does, and none goes against it; a "
              f"claim of equality: the paired difference's interval lies within ±{m} of the reference, or, where a "
              f"page records no per-seed values, the difference with both half-widths added does; a claim of little "
              f"gain or saturation: the paired gain's interval lies wholly below +{m}; a claim across a grid, such as "
              "larger backbones at every K: each point is a comparison it makes), whatever the size of the gain "
              "against the paper's (below)",
        NOT_HELD: "at least one comparison goes against the claim: its paired interval lies below zero (a claim of "
                  f"equality: the paired interval excludes zero and reaches beyond ±{m}, or, with no per-seed values, "
                  "the two intervals are disjoint; a claim of little gain or saturation: the paired gain's "
                  f"interval lies wholly above +{m}, a gain the claims count)",
        NO_EFFECT: f"no comparison goes against the claim, but one it needs lies wholly within ±{m} of its reference "
                   "(an “up to” claim: every point does): an effect that small, if any, is not the effect the paper "
                   "claims",
        INCONCLUSIVE: f"neither: an interval spans zero and reaches beyond ±{m}, so at this profile's seeds the data "
                      "cannot tell the claim from its opposite (overlapping intervals never show that two numbers are "
                      "equal)",
        NOT_TESTED: "not judged: a page it needs has not run, the profile's grid lacks the points the claim's shape "
                    "needs, a model it compares is not at plateau (below), or the premise the claim rests on fails at this "
                    "build (the quality claim's TD3 datasets not the weaker on the seeds' average, or flown by the untrained TD3 "
                    "agent on some seed, where the paper's come from a trained TD3 agent); the note then gives that "
                    "premise too, and a profile named for it tests the claim only if its data meet the premise. The "
                    "row still shows what was measured "
                    "and names the first built-in profile that would judge it if its models reach their plateau "
                    "there (its budgets are larger, not shown to suffice), with the jobs of that profile's "
                    "whole book and the core-hours those not yet in this cache still need (as `uavdc jobs plan "
                    "--profile <name>` prints them)",
        MEASURED: "not a claim of the paper: context for the claims (the ceiling audit, where our methods stand)",
    }
    assert set(meanings) == set(VERDICTS), "a verdict without its meaning"
    return meanings


def _plateau_rows() -> dict[str, str]:
    """What "at plateau" means: :func:`uavdc_core.pipeline.experiments.plateau_test`, read."""
    from ..pipeline.experiments import PLATEAU_MARGIN, PLATEAU_STATUSES
    m = f"{100 * PLATEAU_MARGIN:g} %"
    at, rising, falling, undetermined = PLATEAU_STATUSES
    return {
        f"“{at}” (the budget check)": "each training seed's model is scored at half and at its full budget on the "
                                      "check's own episodes; the per-seed change full − half has a 95 % t-interval "
                                      f"that lies inside ±{m} of the full budget's mean: the score did not move "
                                      f"between half and full budget by ±{m} or more, a difference the claims count. "
                                      "What a budget beyond the full one would do is not tested. Only models at "
                                      "plateau are judged; a study is checked point by point",
        f"“{rising}”, “{falling}”, “{undetermined}”": f"that interval lies above +{m}, below −{m}, or across the "
                                                      "margin (too wide, or its mean near the margin): not at plateau. "
                                                      "With few seeds a model whose score no longer moves often reads "
                                                      "“undetermined”: page 03's power table says how often a check "
                                                      "on this build's seeds can read “at plateau”",
        f"“critics {undetermined}” (and the other statuses after “critics”)":
            "the same test on LLM-CRDT's critics, on their mean Q at half and at full budget: LLM-CRDT is at plateau "
            "only if its critics are too",
    }


def rules_rows() -> dict[str, dict[str, str]]:
    """The rules table's rows, in reading order: which interval decides, its t multiplier, the margin,
    every verdict, the paper's magnitudes, "up to" rows, "at plateau" and Remark 1's tolerance."""
    ts = ", ".join(f"{t_multiplier(n):.2f} at n = {n}" for n in SEED_COUNTS)
    m, c = f"{100 * EQUAL_MARGIN:g} %", f"{100 * CONFIDENCE:g} %"
    rows = {
        "which interval decides": "a paired one: each training seed's model against the same seed's model on the same "
                                  f"evaluation episodes (their difference, or that difference as a gain in % of the "
                                  "reference's mean over the seeds, whose mean is 100 × the ratio of the two means, less 100), with "
                                  f"its {c} interval over seeds. The figures “per seed” beside a gain are each seed's "
                                  "own gain, its difference in % of that seed's reference (never below −100 %), whose "
                                  "mean is not the gain where the seeds' references differ. Only where a page records no per-seed values, "
                                  "and against a reference policy (random, the planner: it has no training seeds, so "
                                  "a row such as “against the random policy” sets a method's interval over seeds "
                                  "beside the policy's over evaluation episodes), are the two own intervals compared, "
                                  "and then they must be disjoint",
        "“on every seed”, “level”": f"a seed counts above or below its reference only where its own gain lies beyond "
                                    f"±{m}; inside it the seed is level and counts for neither side. Every count of "
                                    "seeds (“on every seed (2 of 2)”, “the seeds disagree”, the (point, seed) pairs "
                                    "of a sweep) follows this one rule",
        "the ± of every row": f"a {c} Student-t half-width over the n training seeds, t × s / √n with n − 1 degrees of "
                              f"freedom: t = {ts}. From one seed the interval is unknown, never zero. The reference "
                              "policies (random, the planner) learn nothing, so their ± is over the evaluation "
                              "episodes instead",
        f"“within ±{m}”": f"a paired interval wholly inside ±{m} of its reference (the compared method's mean; for a gain "
                          f"in %, ±{m} itself): an effect too small to count, the budget check's margin (below)",
        **{verdict_badge(v): text for v, text in verdict_meanings().items()},
        "above, below, undecided": "a comparison's outcome in a note: its interval above zero, below zero, or neither "
                                   "(spanning zero and reaching beyond the margin)",
        "the paper's magnitude": "where the paper states a number, the row says whether it lies inside, above or below "
                                 "our 95 % interval of the same paired quantity (for an “up to”, and for a number the "
                                 "paper gives for a whole sweep without naming a point: at our point of largest gain; the "
                                 "latter also against each (point, seed) pair's own gain, which counts above or below the paper's number "
                                 "only more than 5 points from it and is level with it otherwise), and says so when ours was "
                                 "measured at another system than Table I's. It is reported beside the verdict and never "
                                 "decides it: a verdict judges on which side of zero and of the margin the paired interval "
                                 "lies, never the size of a gain against the paper's",
        "an “up to” row": "gives the range of our gain over every point of its sweep, the smallest and the largest, "
                          "negative points included",
        **_plateau_rows(),
        "“the study is a demonstration”": "a study the profile names in `studies.demonstrations` runs at "
                                          "`studies.overrides`' smaller budgets, on `studies.demonstration_seeds`, "
                                          "with no budget check: its page shows how the figure is made, and its "
                                          "claims read not tested, with the profile that would judge them",
        "“than the benchmarks”": "where the paper gives a gain over “the benchmarks” instead of over one method, it is "
                                 "measured against the strongest other method at each point (the highest mean), "
                                 "seed by seed",
        "“rises then falls” (height)": HEIGHT_RULE,
        "“a small LoRA rank”": "the claim that some small rank beats both freezing (r = 0) and full fine-tuning is "
                               "judged on the small rank with the highest mean at this build (the row names it; "
                               "small: every rank the build trains between r = 0 and full fine-tuning), "
                               "against each of the two, paired by seed: the claim names no rank, so the build's best "
                               "one stands for it; “little gain beyond r = 16” reads every larger rank against r = 16",
        "Remark 1": f"held when the LP's and the Hungarian algorithm's optimal values agree to {REMARK1_TOLERANCE_MB:.1e} MB "
                    "(the square root of float64's machine epsilon) on every instance the system model page solved",
    }
    return {k: {"meaning": v} for k, v in rows.items()}


def rules_table() -> Table:
    """The claims page's rules, one table (the notebook shows it)."""
    return Table(rules_rows(), caption="How the claims page decides: the interval, the verdicts and the budget check.",
                 name="p09-rules", index="rule or verdict", columns=["meaning"])


# The curves' shapes live in .shapes (one concept); re-exported here so every caller reads them from the rules.
from .shapes import seed_shapes, shape_kind, shape_reading, shape_words, shapes_words  # noqa: E402,F401

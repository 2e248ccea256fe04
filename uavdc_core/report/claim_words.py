"""The words the claims (:mod:`uavdc_core.report.claims`) build their rows from: a summary and a gain
as a row prints them, method labels, the tally of a note, a sweep's range and the system it was
measured at, Table II's gains beside ours, page 08's grid, and the paired differences a row shows
beside the methods' own intervals."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

from . import grids, pages, rules
from . import paper as _paper
from .pages import fmt_ci
from .verdicts import WORD

__all__ = ["fmt", "fmt_pct", "label", "labels", "tally", "default_point", "sweep_words", "shortfall_words",
           "system_of", "opposite_words", "table_ii_words", "smollm2_grid", "paired_words", "own_dataset_words"]

_T2 = _paper.TABLE_II


def fmt(s: dict | None) -> str:
    return fmt_ci(s, unknown="")


def fmt_pct(s: dict | None) -> str:
    return fmt_ci(s, 1, sign=True, unknown="", unit=" %")


def label(m: str) -> str:
    from ..pipeline.experiments import LABELS
    return LABELS.get(m, m)


def labels(ms) -> str:
    return ", ".join(label(m) for m in ms)


def tally(outcomes: list[int], what: str = "points") -> str:
    """How many comparisons went each way: "above 1, undecided 1 (of 2 points)"."""
    counts = {o: outcomes.count(o) for o in WORD if o in outcomes}
    return ", ".join(f"{WORD[o]} {n}" for o, n in counts.items()) + f" (of {len(outcomes)} {what})"


def default_point(res, sweep: str) -> str | None:
    """The sweep's value at this build's system (the main comparison's point, whose models every
    sweep shares), as the page keys it; None where the file does not say."""
    from ..sim.config import SystemConfig
    system = (res.profile_sections or {}).get("system")
    if system is None:
        return None
    at = float(system.get(sweep, getattr(SystemConfig(), sweep)))
    return next((v for v in res.methods["llm_crdt"] if float(v) == at), None)


def sweep_words(res, sweep: str, gains: dict) -> str:
    """A sweep's range of LLM-CRDT's paired gain, and at which system it was measured (the claims
    page says once, above its table, that every sweep shares the main comparison's models)."""
    system = (res.profile_sections or {}).get("system")
    where = "" if system is None else ", at Table I's system" if pages.is_table_i(system) else \
        ", at this build's system, not Table I's"
    shared = default_point(res, sweep)
    text = rules.range_words(gains, sweep) + where
    if shared is not None and len(gains) > 1:
        text += f"; {rules.point_words(sweep, shared)} is the main comparison's point"
    return text


def shortfall_words(pages_results: dict[str, Any], against: str = "the strongest other method") -> str:
    """The sweep points where LLM-CRDT lies below the strongest other method on every training seed
    (:func:`~.rules.below_every_seed_points`), over the sweep pages given ({sweep: its results}),
    "" where there is none: "LLM-CRDT lies below the strongest other method on every seed at H = 60 m
    (BC) and ω_max = 0.8 rad (SAC)"."""
    points = [f"{p} ({label(m)})" for sweep, res in pages_results.items() if res is not None
              for p, m in rules.below_every_seed_points(res.methods, sweep)]
    return f"LLM-CRDT lies below {against} on every seed at {rules.and_list(points)}" if points else ""


def system_of(res) -> str:
    sections = res.profile_sections
    return f"at {pages.system_name(sections.get('system') or {})}" if sections else "at the main comparison's system"


def opposite_words(a: dict, b: dict, paper_gain: float) -> str:
    """Where every seed's own gain of ``a`` over ``b`` (:func:`~.rules.own_gains`) has the opposite
    sign of the paper's gain, the clause that says so, to come before where the paper's number lies
    against our interval (an interval that holds it at two seeds, t = 12.7, says little): "every
    seed's own gain goes the other way from the paper's (−58.0 %, −87.4 %), though "; else ""."""
    own = rules.own_gains(a, b)
    if len(own) < 2 or not all(v * paper_gain < 0 for v in own):
        return ""
    return f"every seed's own gain goes the other way from the paper's ({', '.join(map(rules.signed, own))}), though "


def table_ii_words(e: dict, other_system: bool) -> str:
    """Each rank's paired gain over r = 0 against the paper's own gain over r = 0 (Table II, GPT-2):
    the same paired quantity, in %; its interval given once, where the paper's number is placed."""
    bits = []
    for k in e:
        if k == "0" or "0" not in e or grids.rank(k) not in _T2 or (g := rules.seed_gain(e[k], e["0"])) is None:
            continue
        paper_gain = round(100 * (_T2[grids.rank(k)].efficiency / _T2[0].efficiency - 1), 1)
        name = "full fine-tuning" if k == "full" else f"r = {k}"
        bits.append(f"{name}: {rules.signed(g['mean'])}, " + opposite_words(e[k], e["0"], paper_gain)
                    + rules.magnitude_words(paper_gain, g, other_system=other_system))
    return ("; paired gain over r = 0, against the paper's gain over r = 0 (its Table II, GPT-2): " + "; ".join(bits)
            if bits else "")


def smollm2_grid(r08) -> tuple[dict, list[int], list[int], int]:
    """Page 08's SmolLM2 points as {(layers, K): summary}, their depths, their Ks and the K the
    claims compare at (20 where it was trained)."""
    eff = {(int(v["layers"]), int(v["context_len"])): v for v in r08.smollm2}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    return eff, layers, ks, (20 if 20 in ks else ks[-1])


def own_dataset_words(a: dict, data: dict) -> str:
    """A model against its own seed's dataset, seed by seed: each seed's own gain and whether every
    seed lies on one side: "each seed's own gain over its dataset: −54.8 %, −40.0 %: below on every
    seed (2 of 2)"; "" without per-seed values."""
    own = rules.own_gains(a, data)
    if len(own) < 2:
        return ""
    side = "below" if rules.seeds_below(a, data) else "above" if rules.seeds_below(data, a) else ""
    return (f"each seed's own gain over its dataset: {', '.join(map(rules.signed, own))}"
            + (f": {side} on every seed ({len(own)} of {len(own)})" if side else ": the seeds disagree"))


def paired_words(a: dict, b: dict, name: str) -> tuple[str, dict[str, Any] | None]:
    """``name`` (a − b) paired by training seed (:func:`~.rules.paired_difference`) with each seed's
    difference, or the two means where either lacks per-seed values: ("2 − 1 layers paired +0.024 ±
    0.601 MB/J, per seed +0.071, −0.024", the difference)."""
    d = rules.paired_difference(a, b)
    if d is None:
        return f"{name}: {a['mean']:.3f} against {b['mean']:.3f} (no per-seed values)", None
    per = ", ".join(pages.minus(f"{v:+.3f}") for v in d["values"])
    return f"{name} paired {fmt_ci(d, sign=True)} MB/J, per seed {per}", d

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

__all__ = ["fmt", "fmt_pct", "label", "labels", "tally", "default_point", "sweep_words", "system_of",
           "table_ii_words", "smollm2_grid", "paired_words"]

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


def system_of(res) -> str:
    sections = res.profile_sections
    return f"at {pages.system_name(sections.get('system') or {})}" if sections else "at the main comparison's system"


def table_ii_words(e: dict, other_system: bool) -> str:
    """Each rank's paired gain over r = 0 against the paper's own gain over r = 0 (Table II, GPT-2):
    the same paired quantity, in %."""
    bits = []
    for k in e:
        if k == "0" or "0" not in e or grids.rank(k) not in _T2 or (g := rules.seed_gain(e[k], e["0"])) is None:
            continue
        paper_gain = round(100 * (_T2[grids.rank(k)].efficiency / _T2[0].efficiency - 1), 1)
        name = "full fine-tuning" if k == "full" else f"r = {k}"
        bits.append(f"{name}: {fmt_pct(g)}, " + rules.magnitude_words(paper_gain, g, other_system=other_system))
    return ("; paired gain over r = 0, against the paper's gain over r = 0 (its Table II, GPT-2): " + "; ".join(bits)
            if bits else "")


def smollm2_grid(r08) -> tuple[dict, list[int], list[int], int]:
    """Page 08's SmolLM2 points as {(layers, K): summary}, their depths, their Ks and the K the
    claims compare at (20 where it was trained)."""
    eff = {(int(v["layers"]), int(v["context_len"])): v for v in r08.smollm2}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    return eff, layers, ks, (20 if 20 in ks else ks[-1])


def paired_words(a: dict, b: dict, name: str) -> tuple[str, dict[str, Any] | None]:
    """``name`` (a − b) paired by training seed (:func:`~.rules.paired_difference`) with each seed's
    difference, or the two means where either lacks per-seed values: ("2 − 1 layers paired +0.024 ±
    0.601 MB/J, per seed +0.071, −0.024", the difference)."""
    d = rules.paired_difference(a, b)
    if d is None:
        return f"{name}: {a['mean']:.3f} against {b['mean']:.3f} (no per-seed values)", None
    per = ", ".join(f"{v:+.3f}".replace("-", "−") for v in d["values"])
    return f"{name} paired {fmt_ci(d, sign=True)} MB/J, per seed {per}", d

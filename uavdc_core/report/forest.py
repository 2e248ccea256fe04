"""The landing page's one-glance figure: a forest plot of the paper's percentage claims against this
build's paired gains, each row coloured by the claims page's verdict.

A row is a claim of the paper that states a gain in % and that a page measures as a gain of the same
kind (LLM-CRDT over DT in a system sweep, Algorithm 1 over a baseline scheduler): ours is the mean and
95 % interval of the paired gains (each seed's model against the same seed's model, in % of the reference's mean), the paper's is
its stated figure (:mod:`uavdc_core.report.paper`). The LoRA claim states efficiencies, not a gain: its rows set a
rank's paired gain over r = 0 against the gain the paper's Table II implies (the book's arithmetic,
drawn with its own marker). Claims the paper states without a percentage, and claims without an
interval at a profile, are left off and named in the caption.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # draws results; editing it retrains nothing (see cache.code_version)

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import paper as _paper
from .plotting import SCHEDULER_NAMES
from .rules import and_list, floor_words, largest, paper_position, point_words, range_words, signed, sweep_gains
from .verdicts import HELD, INCONCLUSIVE, NO_EFFECT, NOT_HELD, NOT_TESTED, WORD

__all__ = ["ForestRow", "FOREST_FILE", "FOREST_LABEL", "VERDICT_COLOUR", "forest_rows", "plot_forest",
           "forest_markdown", "write_forest", "gain_words", "gain_sentence", "claim_sentence", "table_ii_gain"]

FOREST_FILE = "forest.svg"
"""The figure's file, beside the landing page in the build's ``generated/`` folder."""
FOREST_LABEL = "fig-intro-forest"

VERDICT_COLOUR = {HELD: "#2ca02c", NOT_HELD: "#d62728", NO_EFFECT: "#8c564b", INCONCLUSIVE: "#ff7f0e",
                  NOT_TESTED: "0.45"}
"""The colour of a row's point and interval: the verdict of the claims page."""

# Each claim of claims.CLAIMS (by its function's name) that the figure shows: its row's label, the
# sweeps it reads (None: the scheduler comparison), the paper's gain in % and what the gain is over
# (DT, or "benchmarks": the strongest other method at each point, as the claims page reads it).
_GAIN_CLAIMS: dict[str, tuple[str, tuple[str, ...] | None, float, str]] = {
    "gain_over_dt_azimuth": ("LLM-CRDT over DT, azimuth (abstract)", ("omega_max",), _paper.MAX_GAIN_OVER_DT_PCT,
                             "dt"),
    "gain_over_benchmarks_azimuth": ("LLM-CRDT over the benchmarks, azimuth", ("omega_max",),
                                     _paper.PAPER_SWEEP_GAIN_PCT["omega_max"], "benchmarks"),
    "gain_over_dt_devices": ("LLM-CRDT over DT, devices", ("n_devices",), _paper.PAPER_SWEEP_GAIN_PCT["n_devices"],
                             "dt"),
    "gain_over_benchmarks_data": ("LLM-CRDT over the benchmarks, data amount", ("d_max",),
                                  _paper.PAPER_SWEEP_GAIN_PCT["d_max"], "benchmarks"),
    "gain_over_dt_height": ("LLM-CRDT over DT, height", ("height",), _paper.PAPER_SWEEP_GAIN_PCT["height"], "dt"),
    "scheduler": ("Algorithm 1 over a baseline scheduler", None, _paper.SCHEDULER_MAX_GAIN_PCT, "dt"),
}
# The claims whose rows set our paired gain of a setting over a reference setting against the gain the
# paper's own table implies (review 7, item 9): by claim, each row's setting, its label and its
# reference, as page 07's results key them. The paper states Table II's efficiencies, not these gains.
_TABLE_GAIN_CLAIMS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "lora": (("16", "LoRA r = 16 over r = 0 (frozen backbone)", "0"),
             ("full", "Full fine-tuning over r = 0 (frozen backbone)", "0")),
}


@dataclass(frozen=True)
class ForestRow:
    """One row of the forest plot: a claim of the paper, where ours was measured, our per-seed gain
    (a summary ``{"mean", "ci95", "low", "high", "n"}`` in %, or None where the page has not run) and
    the paper's gain in %, with the claims page's verdict."""
    claim: str
    label: str
    page: str
    where: str
    ours: dict[str, Any] | None
    paper: float
    verdict: str
    others: str = ""
    """The schedulers' row: Algorithm 1's gains over the other baselines, the figure's summary, each with its
    interval and outcome ("over remaining-data-aware and channel-gain-aware +0.3 ± 11.5 % each, undecided"): a
    bare mean hid an undecided interval (review 15, B15-6); "" for a sweep's row."""
    others_words: str = ""
    """The same gains as a sentence says them (:func:`gain_sentence`), each with its interval, outcome and
    per-seed reading, as the claims row does (:func:`~.claim_words.scheduler_words`; review 14, B14-8): a
    label stays a summary, a sentence must not hide a seed below; "": ``others``."""
    seeds: str = ""
    """The main gain's outcome and per-seed reading, by the rule the claims rows give every other gain
    (:func:`~.claim_words.seeds_outcome_words`; review 15, B15-7): "undecided, per seed −48.9 %, +14.5 %: the
    seeds disagree"; "" without per-seed values."""
    across: str = ""
    """The schedulers' row: its range over page 06's sweep as the claims row words it (B15-8), which a sentence
    gives after the paper's number, so that "our 95 % interval" there is the main gain's (review 21, B21-5)."""
    spread: str = ""
    """A sweep's row: the range of our gain over every point of the sweep, as the claims row gives it
    (:func:`~.rules.range_words`; review 14, B14-2): "from +37.0 % (ω_max = 0.8 rad) to +170.6 % (ω_max =
    1.0 rad), 2 points"; the schedulers' row: that of the gain it draws over the scheduler page's sweep
    (:func:`~.claim_words.sweep_range`; review 16, B16-7), which its sentence gives in ``across``; "" with one
    point, and for the other rows."""
    figure_where: str = ""
    """What the figure's label writes in place of ``where`` (the LoRA rows name their open square); "":
    ``where``, in the text's units (D_max in MB, as the caption beside it)."""
    derived: bool = False
    """Whether ``paper`` is a gain the book derives from the paper's table (LoRA, Table II), not one the
    paper states: drawn as an open square, not a diamond."""

    @property
    def has_interval(self) -> bool:
        """Whether ours has a 95 % interval (two seeds or more)."""
        return self.ours is not None and bool(np.isfinite(self.ours.get("ci95", np.nan)))

    @property
    def figure_label(self) -> str:
        """The row's label on the figure: where ours was measured, each number beside its name ("over
        random +2.4 %; over remaining-data-aware and channel-gain-aware +0.3 ± 11.5 % each, undecided"), and
        for a sweep's row the range over every point after the point drawn ("ω_max = 1.0 rad; its sweep from
        −45.4 % (ω_max = 0.8 rad) to −7.6 % (ω_max = 1.0 rad), 2 points": the largest point alone hid the
        smallest, review 15, B15-8; the schedulers' row too, after the gain it draws: review 16, B16-7), wrapped
        at clause breaks (:func:`_label_lines`)."""
        parts, sweep = [self.figure_where or self.where], [f"its sweep {self.spread}"] if self.spread else []
        if self.others and self.ours is not None:
            parts = [f"{parts[0]} {signed(self.ours['mean'])}", *sweep, *self.others.split("; ")]
        else:
            parts += sweep
        return _label_lines(self.label, parts, self.verdict.replace(" at this profile", ""))


LABEL_WIDTH = 66
"""The most characters a line of a row's label holds (beyond it the labels squeeze the plot); a clause
longer than it keeps its own line."""
_BREAK = re.compile(r" (?<!from )(?<!to )(?=[+−]\d)| (?=to [+−]\d)| (?=and )")
"""Where a clause of a label may break: before a signed gain (not inside "from −45.4 %" or "to −7.6 %"),
before a range's "to" and before the "and" of a list of names: names and numbers stay whole."""


def _label_lines(label: str, parts: list[str], verdict: str) -> str:
    """A row's label: ``label``, then ``parts`` ("; "-joined, in parentheses) and the verdict, set in lines of at
    most :data:`LABEL_WIDTH` characters, broken only at :data:`_BREAK` or between parts."""
    pieces = [p for i, part in enumerate(parts) for p in _BREAK.split(part + (";" if i < len(parts) - 1 else ""))]
    pieces[0] = "(" + pieces[0]   # one after the other: the first piece may be the last
    pieces[-1] += "):"
    lines, line = [label], ""
    for p in [*pieces, verdict]:
        if line and len(line) + 1 + len(p) > LABEL_WIDTH:
            lines, line = [*lines, line], p
        else:
            line = f"{line} {p}" if line else p
    return "\n".join([*lines, line])


def _sweep_gain(profile: str, sweeps: tuple[str, ...], over: str = "dt") -> tuple[str, dict | None, dict]:
    """At the sweep point where LLM-CRDT's mean per-seed gain over DT (``over="benchmarks"``: over
    the strongest other method there) is largest (the claim's "up to" point, as the claims page
    picks it, :func:`~uavdc_core.report.rules.largest`): where, the per-seed gain there, and the row's
    :attr:`ForestRow.spread`, the range over every point in the claims row's words (B14-2). The point is written as the text and the caption write it ("D_max =
    20 MB"): a row's label is text, not an axis (review 9, B9-9: it wrote Mbit beside a caption in MB)."""
    from .claim_words import seeds_outcome_words
    from .results import load_results

    points, pairs, spreads = {}, {}, []
    for s in sweeps:
        r = load_results(f"04_system_settings_{s}", profile)
        if r:
            ref, gains = sweep_gains(r["methods"], r.get("gain_over_dt_pct"), over)
            points |= {(s, v): g for v, g in gains.items()}
            pairs |= {(s, v): (r["methods"]["llm_crdt"][v], ref[v]) for v in gains}
            if len(gains) > 1:   # one point is its own range: the sentence gives it with its interval
                spreads.append(range_words(gains, s))
    if not points:
        return "not run", None, {}
    s, v = largest(points)
    g, o = points[s, v]   # the point's outcome and seeds, as every other gain's (B15-7)
    return point_words(s, v), g, {"spread": "; ".join(spreads), "seeds": seeds_outcome_words(o, *pairs[s, v])}


def _scheduler_gain(profile: str) -> tuple[str, dict | None, dict]:
    """Algorithm 1's per-seed gain over the baseline scheduler it beats by most (LLM-CRDT flying, page 06),
    with its outcome, seeds and range over page 06's sweep (:attr:`ForestRow.seeds`, B15-7, B15-8), and the
    other baselines' gains, negative ones included: the figure's summary (:attr:`ForestRow.others`, "over
    remaining-data-aware and channel-gain-aware +0.3 % (−11.2 to +11.8 %) each, undecided": each gain with its interval
    and outcome, review 15, B15-6) and the sentence's words (:attr:`ForestRow.others_words`,
    :func:`_others_words`); baselines with one summary are named together."""
    from .claim_words import baseline_words, fmt_pct, sweep_range, sweep_range_words
    from .results import load_results

    r = load_results("06_scheduler_comparison", profile) or {}
    paired = {s: g for s, g in (r.get("table_i_paired") or {}).get("llm_crdt", {}).items() if g.get("gain_pct")}
    if not paired:
        return "not run", None, {}
    sweep = (r.get("gain_pct"), r.get("parameter") or "n_devices")
    said = {s: baseline_words(s, g, r.get("table_i"), *sweep) for s, g in paired.items()}
    best = max(paired, key=lambda s: paired[s]["gain_pct"]["mean"])
    by_gain: dict[tuple[str, str], list[str]] = {}   # (gain, outcome): the baselines it is said of
    for s in paired:
        if s != best:
            by_gain.setdefault((fmt_pct(paired[s]["gain_pct"]), WORD[said[s][1]]), []).append(SCHEDULER_NAMES.get(s, s))
    rest = "; ".join(f"over {and_list(names)} {g}{' each' * (len(names) > 1)}, {o}" for (g, o), names in by_gain.items())
    others = {s: g for s, g in paired.items() if s != best}
    return f"over {SCHEDULER_NAMES.get(best, best)}", paired[best]["gain_pct"], {
        "others": rest, "others_words": _others_words(others, r.get("table_i"), *sweep),
        "seeds": baseline_words(best, paired[best], r.get("table_i"))[0], "across": sweep_range_words(sweep[0], best, sweep[1]),
        # the label's range (B16-7; one point is no range), the sentence's being ``across``
        "spread": sweep_range(sweep[0], best, sweep[1]) if len(sweep[0] or {}) > 1 else ""}


def _others_words(paired: dict[str, dict], table_i: dict | None, sweep: dict | None = None,
                  parameter: str = "n_devices") -> str:
    """The other baselines' gains as the claims row's scheduler clause says them, by the one rule
    (:func:`~.claim_words.scheduler_words`): "+0.3 ± 11.5 % over remaining-data-aware: undecided, per
    seed −1.07 %, +0.84 %: level on every seed (within ±5 %)"; baselines whose words are the same (the
    same gains, outcome and seeds) are named together ("over each of remaining-data-aware and
    channel-gain-aware: …"), each with its range over page 06's sweep (review 15, B15-8); "" with none."""
    from .claim_words import scheduler_words
    return "; ".join(scheduler_words(paired, table_i, SCHEDULER_NAMES, sweep, parameter, why=False)[0])


def table_ii_gain(setting: str, reference: str = "0") -> float | None:
    """The gain in % of LLM-CRDT at LoRA ``setting`` over ``reference`` ("16", "full", "0", as page 07's
    results key them) that the paper's Table II (GPT-2) implies, rounded as the LoRA row prints it
    (:func:`~.claim_words.table_ii_words`); None for a rank the table lacks."""
    from .grids import rank

    a, b = _paper.TABLE_II.get(rank(setting)), _paper.TABLE_II.get(rank(reference))
    return None if a is None or b is None else round(100 * (a.efficiency / b.efficiency - 1), 1)


def _table_gain_rows(profile: str, claim, verdict: str) -> list[ForestRow]:
    """The rows of a claim of :data:`_TABLE_GAIN_CLAIMS`: each setting's paired gain over its reference
    (page 07's per-seed efficiencies, :func:`~.rules.seed_gain`) against the paper's derived gain; a
    setting this build's grid lacks has no row, and every row is kept without an interval where page 07
    has not run."""
    from .claim_words import seeds_outcome_words
    from .results import load_results
    from .rules import outcome, seed_gain

    e = (load_results(claim.page, profile) or {}).get("efficiency")
    rows = []
    for setting, label, ref in _TABLE_GAIN_CLAIMS[claim.fn.__name__]:
        paper = table_ii_gain(setting, ref)
        if paper is None or (e is not None and (setting not in e or ref not in e)):
            continue
        over = "full fine-tuning" if setting == "full" else f"r = {setting}"
        rows.append(ForestRow(claim.text, label, claim.page, f"of {over} over r = {ref}",
                              seed_gain(e[setting], e[ref]) if e else None, paper, verdict,
                              figure_where="□: the gain the paper's Table II implies, GPT-2", derived=True,
                              seeds=seeds_outcome_words(outcome(e[setting], e[ref]), e[setting], e[ref]) if e else ""))
    return rows


def forest_rows(profile: str) -> list[ForestRow]:
    """Every claim the figure can show, from the results of ``profile`` (the claims page's verdicts,
    the pages' per-seed values); rows without an interval are kept (:attr:`ForestRow.has_interval`)."""
    from .claims import CLAIMS
    from .results import load_results

    verdicts = {row["claim"]: row["verdict"] for row in (load_results("09_claims", profile) or {}).get("rows", [])}
    rows = []
    for c in CLAIMS:
        if c.fn.__name__ in _TABLE_GAIN_CLAIMS:
            rows += _table_gain_rows(profile, c, verdicts.get(c.text, NOT_TESTED))
        if c.fn.__name__ not in _GAIN_CLAIMS:
            continue
        label, sweeps, paper, over = _GAIN_CLAIMS[c.fn.__name__]
        where, ours, extra = _sweep_gain(profile, sweeps, over) if sweeps else _scheduler_gain(profile)
        rows.append(ForestRow(c.text, label, c.page, where, ours, paper, verdicts.get(c.text, NOT_TESTED), **extra))
    return rows


def _axis_limit(rows: list[ForestRow]) -> float:
    """Half the x range: room for every mean and every paper figure, not for every interval."""
    reach = [abs(r.ours["mean"]) for r in rows] + [abs(r.paper) for r in rows]
    return 1.3 * max(reach + [10.0])


def plot_forest(ax, rows: list[ForestRow]) -> list[ForestRow]:
    """Draw ``rows`` (those with an interval) on ``ax``, top to bottom; returns the rows whose
    interval runs past the axis and is cut there (an arrow at the cut end)."""
    from matplotlib.lines import Line2D

    lim, cut = _axis_limit(rows), []
    left = -min(lim, 105.0)  # no gain lies below -100 %: the axis does not run into what cannot be
    for y, r in enumerate(reversed(rows)):
        colour, m, lo, hi = VERDICT_COLOUR.get(r.verdict, "0.45"), r.ours["mean"], r.ours["low"], r.ours["high"]
        low_cut = lo < left or r.ours.get("floor") is not None   # cut by the axis, or at -100 % (rules.seed_gain)
        ax.plot([max(lo, left), min(hi, lim)], [y, y], color=colour, lw=2, solid_capstyle="butt", zorder=2)
        ax.plot(m, y, "o", color=colour, ms=7, zorder=3)
        for end, marker in ((hi > lim and lim, ">"), (low_cut and max(lo, left), "<")):
            if end:
                ax.plot(end, y, marker, color=colour, ms=7, zorder=3, clip_on=False)
        if hi > lim or low_cut:
            cut.insert(0, r)
        ax.plot(r.paper, y, "s" if r.derived else "D", mfc="white", mec="k", mew=1.5, ms=7, zorder=4)
    ax.axvline(0, color="k", lw=1, zorder=1)
    ax.set_xlim(left, lim)
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r.figure_label for r in reversed(rows)])
    ax.set_xlabel("gain (%)")
    ax.grid(axis="y", visible=False)
    handles = [Line2D([], [], color=c, marker="o", lw=2, label=f"ours, {v.replace(' at this profile', '')}")
               for v, c in VERDICT_COLOUR.items() if any(r.verdict == v for r in rows)]
    handles.append(Line2D([], [], ls="", marker="D", mfc="white", mec="k", mew=1.5, label="the paper's claimed gain"))
    if any(r.derived for r in rows):
        handles.append(Line2D([], [], ls="", marker="s", mfc="white", mec="k", mew=1.5,
                              label="the gain the paper's Table II implies"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.55 / (0.7 * len(rows))), ncol=3, frameon=False)
    return cut


def gain_words(s: dict) -> str:
    """A gain summary in words: "+12.3 % (95 % interval −4.0 to +28.6 %)"."""
    return f"{s['mean']:+.1f} % (95 % interval {s['low']:+.1f} to {s['high']:+.1f} %{floor_words(s)})".replace("-", "−")


def gain_sentence(f: ForestRow, after: str = "") -> str:
    """A row's gain as a closing section says it, with its outcome and per-seed reading as every other gain
    has (:attr:`ForestRow.seeds`; review 15, B15-7): "our paired gain over random is +2.4 % (95 % interval
    −7.9 to +12.7 %): undecided, per seed +5.95 %, +1.12 %: above on 1 of 2 seeds (…); across the sweep of N
    on the … page (not judged): from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points; +0.3 ± 11.5 % over each of
    remaining-data-aware and channel-gain-aware: undecided, per seed …" (:attr:`ForestRow.others_words`), or,
    for a sweep's row, its range over every point, then the point set against the paper's number: "our
    paired gain runs from +37.0 % (ω_max = 0.8 rad) to +170.6 % (ω_max = 1.0 rad), 2 points; at ω_max = 1.0
    rad, where it is largest, it is …" (B14-2); ``after`` follows the main gain's words (the paper's, say)."""
    if f.spread and _at_point(f):   # the schedulers' range is their ``across``, after the paper's number
        main = f"our paired gain runs {f.spread}; at {f.where}, where it is largest, it is"
    else:
        main = f"our paired gain {_where(f)} is"
    seeds = f": {f.seeds}" if f.seeds else ""
    return f"{main} {gain_words(f.ours)}{seeds}{after}" + "".join(
        f"; {w}" for w in (f.across, f.others_words or f.others) if w)


def _at_point(f: ForestRow) -> bool:
    """Whether a row's ``where`` is a sweep's point ("ω_max = 1.0 rad"), not a comparison (schedulers, LoRA)."""
    return not f.where.startswith(("over ", "of "))


def _where(f: ForestRow) -> str:
    """A row's ``where`` after a gain or an interval: "at ω_max = 1.0 rad", "over random" (review 23, B23-1)."""
    return f"at {f.where}" if _at_point(f) else f.where


def claim_sentence(rows: list[ForestRow], theirs: str = "") -> str:
    """Every row of one claim (the LoRA claim has two) as a closing section says it, joined by "; ",
    each against the paper's figure, a derived one named as what the paper's Table II implies:
    "our paired gain of r = 16 over r = 0 is −15.2 % (…), against the 96.3 % that the paper's Table II
    implies; …". ``theirs`` follows each paper's figure (" (at its Table I; ours at this build's system)")."""
    def against(f: ForestRow) -> str:   # where the paper's number lies against our interval (review 21, B21-5)
        pos = paper_position(f.paper, f.ours) if f.ours else None
        lies = f", which lies {pos} our 95 % interval {_where(f)}" if pos else ""   # that gain's, not a sweep's range
        return (f", against the {f.paper:g} % that the paper's Table II implies" if f.derived
                else f", against the paper's {f.paper:g} %") + theirs + lies
    return "; ".join(gain_sentence(f, against(f)) for f in rows)


def _caption(shown: list[ForestRow], left: list[ForestRow], cut: list[ForestRow], profile: str) -> str:
    from .claim_words import SCHEDULER_PAGE
    from .claims import CLAIMS
    from .pages import doc_link

    others = len(CLAIMS) - len({r.claim for r in shown + left})   # a claim may have several rows (LoRA)
    derived = any(r.derived for r in shown)
    # the schedulers' label gives its range too, its page named by its title (review 16, B16-5, B16-7)
    text = (f"The paper's percentage claims against this build ({profile} profile). Each row: our paired gain, the "
            "mean over training seeds of each seed's difference (its model against the same seed's model, on the same "
            "evaluation episodes) in % of the reference's mean, with its 95 % t-interval, coloured by the claims page's verdict; the open diamond is the "
            "gain the paper states for it; the vertical line is no gain. A sweep's row draws its point of largest gain, "
            "as the claims table reads the paper's number there (for an “up to”, and for a number the paper states "
            "of a whole sweep, whose claims row also sets each (point, seed) pair against it); its label names that point, "
            "then the range of our gain over every point of the sweep, from the smallest mean to the largest, as the "
            "claims table gives it; every point is on its page. The schedulers' row is Algorithm 1's largest gain of the "
            f"three; its label gives that gain's range over the sweep of the {doc_link(SCHEDULER_PAGE)} page "
            "and names the other two, each with its paired gain (its mean, then its 95 % interval's ends) and its "
            "outcome as the claims table reads it.")
    if derived:
        text += (" The LoRA rows are our paired gains of a rank over r = 0 (the frozen backbone); their open square is "
                 "the gain that the paper's Table II efficiencies (GPT-2) imply, the book's arithmetic: the paper states "
                 "the efficiencies, not the gains.")
    from ..profiles import load_profile
    from .pages import is_table_i, system_words
    system = load_profile(profile).system
    if not is_table_i(system):
        text += (f" Ours come from {system_words(system)}, the paper's from its Table I: the "
                 f"{'diamonds and squares' if derived else 'diamonds'} mark what the paper reports, not the same measurement.")
    if cut:
        same: dict[str, list[str]] = {}  # rows with one gain (the same models) are named together
        for r in cut:
            same.setdefault(gain_words(r.ours), []).append(r.label)
        text += " Cut at the axis (arrow): " + "; ".join(
            (f"{' and '.join(labels)} (the same models): {g}" if len(labels) > 1 else f"{labels[0]}: {g}")
            for g, labels in same.items()) + "."
    if left:
        text += (" Left off, with no interval at this profile: " + "; ".join(
            f"{r.label} ({'its page has not run' if r.ours is None else 'one seed'})" for r in left) + ".")
    return text + (f" The {others} other claims state no gain in % (nor a table of efficiencies that implies one) and "
                   "are on the claims page." if others else "")


def forest_markdown(profile: str, out_dir: Path) -> str:
    """Draw the figure into ``out_dir``/:data:`FOREST_FILE` and return the MyST figure that shows it
    (or a note, where no claim has an interval at ``profile``)."""
    from matplotlib.figure import Figure

    rows = forest_rows(profile)
    shown = [r for r in rows if r.has_interval]
    left = [r for r in rows if not r.has_interval]
    if not shown:
        return (":::{note}\nNo claim of the paper's percentage gains has an interval at profile "
                f"**{profile}** in this build (its pages have not run, or ran with one seed): no summary figure.\n:::\n")
    fig = Figure(figsize=(6.5, 1.0 + 0.7 * len(shown)))
    ax = fig.add_subplot()
    ax.grid(True, alpha=0.3)
    cut = plot_forest(ax, shown)
    fig.savefig(Path(out_dir) / FOREST_FILE, bbox_inches="tight")
    return (f":::{{figure}} {FOREST_FILE}\n:name: {FOREST_LABEL}\n:width: 100%\n"
            f":alt: forest plot of the paper's claimed gains against this build's\n\n"
            f"{_caption(shown, left, cut, profile)}\n:::\n")


def write_forest(profile: str, out_dir: Path) -> Path:
    """``out_dir``/forest.md, which the landing page includes: :func:`forest_markdown`."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "forest.md"
    path.write_text(forest_markdown(profile, out_dir))
    return path

"""The y axis of an efficiency panel, set by what the panel shows, not by its widest error bar.

With two training seeds a 95 % interval is 12.7 half-ranges wide, so one error bar can reach two to
four times the efficiency ceiling; an axis scaled to it squashes every bar and curve into the bottom
of the panel. :func:`cap_error_bars` scales each panel to its bars, curves, seeds' dots and reference
lines (plus a margin), cuts the error bars that reach above, marks each cut one with a triangle at the
top edge, and returns them, so that :func:`cut_words` can say in the caption which bars are cut and
where their intervals end. :class:`~.views.Figure` applies it to every figure of the book.

Plotting only: no experiment logic lives here.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import re
from dataclasses import dataclass

import numpy as np

__all__ = ["CutBar", "error_bars", "cap_error_bars", "cut_words", "text_unit", "MARGIN", "ALLOW", "CUT_GID",
           "CUT_ENDS_LISTED", "list_cut_ends_in"]


def text_unit(unit: str) -> str:
    """An axis' unit as a caption writes it: the axes name the paper's MB by its reading ("Mbit",
    "MByte", :func:`~.plotting.data_unit`), the text and tables keep "MB" (every banner says so)."""
    return re.sub(r"\bM(?:bit|Byte)\b", "MB", unit)

MARGIN = 1.15
"""The top of a panel with cut error bars: this factor above the highest thing it shows."""
ALLOW = 1.5
"""An error bar reaching up to this factor above the highest thing a panel shows is shown whole."""
CUT_GID = "cut-error-bar"
"""The marks of cut error bars (so that a second pass neither counts nor doubles them)."""
CUT_ENDS_LISTED = "_uavdc_cut_ends_listed_in"
"""The attribute of a matplotlib figure that names where its cut bars' upper ends are listed already
(:func:`list_cut_ends_in`): its caption then gives their count and that pointer, not the list."""
SPREAD_PT = 7.0
"""How far apart (points) the marks of cut error bars are drawn at least: a mark is 6 points wide, so
bars cut at one x (or nudged a few points apart) each keep a mark of their own (review 7, item 13)."""


def list_cut_ends_in(fig, where: str):
    """Say that ``fig``'s cut error bars have their upper ends listed in ``where`` ("the captions of the
    sweep pages' figures"), so that its caption counts them and points there (:func:`cut_words`)."""
    setattr(fig, CUT_ENDS_LISTED, where)
    return fig


@dataclass(frozen=True)
class CutBar:
    """An error bar cut at the top of its panel: what it belongs to and where its interval ends."""
    name: str
    upper: float
    top: float
    unit: str = ""
    listed: str = ""
    """Where the upper end is listed already (:func:`list_cut_ends_in`); "": in this caption."""


def error_bars(means, cis):
    """Error bars of 95 % intervals, clipped at zero (an efficiency is never negative)."""
    lo = [0.0 if ci is None or np.isnan(ci) else min(ci, max(m, 0.0)) for m, ci in zip(means, cis)]
    hi = [0.0 if ci is None or np.isnan(ci) else ci for ci in cis]
    return np.array([lo, hi])


def _containers(ax):
    """(error-bar container, its series' label) of each error-bar set drawn on ``ax``; a bar chart's
    error bars carry no label of their own, their bars' container does."""
    from matplotlib.container import BarContainer, ErrorbarContainer

    owner = {id(c.errorbar): c.get_label() for c in ax.containers
             if isinstance(c, BarContainer) and getattr(c, "errorbar", None) is not None}
    return [(c, owner.get(id(c), c.get_label())) for c in ax.containers
            if isinstance(c, ErrorbarContainer) and c.has_yerr and not c.has_xerr]  # vertical intervals only


def _shown_extent(ax, skip: set[int]) -> tuple[float, float]:
    """The lowest and highest y of what ``ax`` shows, error bars left out: bars, lines, markers."""
    ys = [np.asarray(line.get_ydata(), float) for line in ax.lines
          if id(line) not in skip and line.get_gid() != CUT_GID and line.get_visible()]
    ys += [np.array([p.get_y(), p.get_y() + p.get_height()]) for p in ax.patches if hasattr(p, "get_height")]
    flat = np.concatenate([y.ravel() for y in ys]) if ys else np.zeros(0)
    flat = flat[np.isfinite(flat)]
    return (float(flat.min()), float(flat.max())) if flat.size else (0.0, 0.0)


def _ends(container) -> list[tuple[float, float, float]]:
    """(x, lower end, upper end) of each error bar of a container."""
    _, _, cols = container.lines
    if not cols:
        return []
    return [(float(seg[:, 0].mean()), float(seg[:, 1].min()), float(seg[:, 1].max()))
            for seg in cols[0].get_segments() if len(seg)]


def _x_name(ax, x: float) -> str:
    """What the reader sees under ``x``: the nearest tick's label, with the axis' symbol where it has one
    and its unit where the label ends in one ("share of the SAC dataset (%)": "20 %")."""
    ticks = np.asarray(ax.get_xticks(), float)
    labels = [t.get_text() for t in ax.get_xticklabels()]
    if not len(ticks) or len(labels) != len(ticks):
        return f"{x:g}"
    from .plotting import SWEEP_AXIS
    from .rules import point_value
    tick = labels[int(np.argmin(np.abs(ticks - x)))]
    unit = re.findall(r"\(([^()$]+)\)\s*$", ax.get_xlabel())
    sweep = next((k for k, v in SWEEP_AXIS.items() if v == ax.get_xlabel()), None)
    if sweep and re.fullmatch(r"\d+(?:\.\d+)?", tick.replace("\u2212", "-")):  # a sweep's point, as the text writes it
        tick = point_value(sweep, float(tick))
    elif unit and tick:
        tick = f"{tick} {text_unit(unit[-1])}"
    symbol = re.findall(r"\$[^$]+\$", ax.get_xlabel())
    numeric = bool(re.match(r"[\d\u2212-]", tick))   # a named setting ("full fine-tuning") is not "r = ..."
    return f"{symbol[-1]} = {tick}" if symbol and tick and numeric else tick


def _panels(fig_or_ax) -> list[list]:
    """The axes to scale together: each group of axes that share their y axis."""
    from matplotlib.figure import FigureBase

    axes = list(fig_or_ax.axes) if isinstance(fig_or_ax, FigureBase) else [fig_or_ax]
    groups: list[list] = []
    for ax in axes:
        if not any(ax in g for g in groups):
            groups.append([a for a in axes if a is ax or ax.get_shared_y_axes().joined(ax, a)])
    return groups


def _cap_group(group: list, titled: bool) -> list[CutBar]:
    """Scale one group of axes that share y; cut and mark the error bars above it."""
    found = [(ax, c, label) for ax in group if ax.get_yscale() == "linear" for c, label in _containers(ax)]
    if not found:
        return []
    for ax in group:
        for line in [ln for ln in ax.lines if ln.get_gid() == CUT_GID]:
            line.remove()
    skip = {id(cap) for _, c, _ in found for cap in c.lines[1]}
    lows, highs = zip(*(_shown_extent(ax, skip) for ax in group))
    ends = [(ax, label, x, lo, hi) for ax, c, label in found for x, lo, hi in _ends(c)]
    lowest = min([*lows, 0.0] + [lo for *_, lo, _ in ends])  # nothing is cut at the bottom
    shown, highest = max(highs), max([hi for *_, hi in ends], default=0.0)
    if shown <= 0 or highest <= ALLOW * shown:  # every interval fits: show them whole
        top = 1.05 * max(shown, highest)
    else:  # the panel shows its content; intervals that reach far above it are cut
        top = max([MARGIN * shown] + [1.02 * hi for *_, hi in ends if hi <= ALLOW * shown])
    if top <= 0:
        return []
    for ax in group:
        ax.set_ylim(lowest, top)
    units = [u for ax in group for u in re.findall(r"\(([^()]+)\)\s*$", ax.get_ylabel())]
    cuts, marks = [], []
    for ax, label, x, _, hi in ends:
        if hi <= top * (1 + 1e-9):
            continue
        marks.append((ax, x))
        where = [ax.get_title(loc="left") or ax.get_title()] if titled else []
        series = [label] if label and not label.startswith("_") else []
        cuts.append(CutBar(", ".join(p for p in where + series + [_x_name(ax, x)] if p), hi, top,
                           units[0] if units else "", getattr(ax.figure, CUT_ENDS_LISTED, "")))
    _mark_cuts(marks, top)
    return cuts


def _mark_cuts(marks: list[tuple], top: float) -> None:
    """A triangle at the top edge over each cut error bar (``marks``: its axes and x); marks closer than
    :data:`SPREAD_PT` on one axes are spread sideways around their middle, so that every cut bar shows
    a mark of its own, as the caption counts them."""
    from matplotlib.transforms import offset_copy

    for ax in dict.fromkeys(a for a, _ in marks):
        xs = sorted(x for a, x in marks if a is ax)
        lo, hi = ax.get_xlim()
        per_pt = (hi - lo) / max(ax.get_window_extent().width * 72 / ax.figure.dpi, 1.0)  # data x per point
        clusters: list[list[float]] = []
        for x in xs:   # neighbours closer than a mark's width form one cluster
            if clusters and (x - clusters[-1][-1]) / per_pt < SPREAD_PT:
                clusters[-1].append(x)
            else:
                clusters.append([x])
        for c in clusters:
            middle = np.mean(c) / per_pt
            for j, x in enumerate(c):
                shift = middle + SPREAD_PT * (j - (len(c) - 1) / 2) - x / per_pt if len(c) > 1 else 0.0
                mark, = ax.plot([x], [top], "^", color="k", ms=6, clip_on=False, zorder=20, gid=CUT_GID)
                if shift:  # set after plotting, so that the data limits are the mark's own x and top
                    mark.set_transform(offset_copy(ax.transData, ax.figure, x=shift, units="points"))


def cap_error_bars(fig_or_ax) -> list[CutBar]:
    """Scale each panel of a figure (or one axes) to what it shows (bars, lines, dots, reference
    lines; error bars left out). Where an error bar reaches more than :data:`ALLOW` times as high,
    the top is :data:`MARGIN` times that height (or just above the highest error bar within
    :data:`ALLOW`), and the error bars above it are cut there and marked with a triangle; otherwise
    every error bar is shown whole. Axes that share y are scaled together; a log-scaled axis is
    left alone. Running it twice gives the same figure.

    :returns: the cut error bars, in drawing order.
    """
    groups = _panels(fig_or_ax)
    titled = sum(1 for g in groups for ax in g if _containers(ax)) > 1
    return [cut for g in groups for cut in _cap_group(g, titled)]


def cut_words(cuts) -> str:
    """The caption's sentence for the error bars cut at the top of their panel: from a count (how
    many), or from :func:`cap_error_bars`'s list (which ones, and where their intervals end)."""
    n = cuts if isinstance(cuts, int) else len(cuts)
    if not n:
        return ""
    words = (f" {n} error bar{'s' * (n > 1)} reach{'es' * (n == 1)} above the panel and {'are' if n > 1 else 'is'} "
             "cut at its top")
    if isinstance(cuts, int):
        return words + ", so that the means stay readable."
    listed = {c.listed for c in cuts}
    if len(listed) == 1 and "" not in listed:  # listed already elsewhere: the count and a pointer, one sentence
        return (f"{words} (marked ▲), so that the means stay readable; the upper end{'s' * (n > 1)} of "
                f"{'their intervals are' if n > 1 else 'its interval is'} given in {listed.pop()}.")
    unit = f" {text_unit(cuts[0].unit)}" if cuts[0].unit and all(c.unit == cuts[0].unit for c in cuts) else ""
    ends = "; ".join(f"{c.name}: {c.upper:.3f}" for c in cuts)
    return (f"{words} (marked ▲), so that the means stay readable; the upper end{'s' * (n > 1)} of "
            f"{'their intervals' if n > 1 else 'its interval'}{f' ({unit.strip()})' if unit else ''}: {ends}.")

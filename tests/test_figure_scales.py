"""An efficiency panel is scaled to what it shows, not to its widest error bar (issue 32, item 11):
an interval two to four times the ceiling is cut at the top, marked, and named in the caption with
where it ends, on every figure of the book (they all pass through views.Figure)."""
from __future__ import annotations

import matplotlib

matplotlib.use("agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from uavdc_core.report import plotting as P  # noqa: E402
from uavdc_core.report.panel_scale import ALLOW, CUT_GID, MARGIN, cap_error_bars  # noqa: E402
from uavdc_core.report.views import Figure  # noqa: E402


def _summary(mean: float, ci: float, values=None) -> dict:
    return {"mean": mean, "ci95": ci, "values": values or [mean - 0.01, mean + 0.01]}


def _method_bars(ci_of_sac_n: float):
    fig, ax = plt.subplots()
    summary = {"bc": _summary(0.30, 0.02), "sac_n": _summary(0.40, ci_of_sac_n), "llm_crdt": _summary(0.50, 0.03)}
    P.plot_method_bars(ax, summary, {"planner (full knowledge)": 0.55, "efficiency ceiling": 0.60})
    return fig, ax


def test_an_error_bar_far_above_the_bars_does_not_set_the_axis():
    fig, ax = _method_bars(ci_of_sac_n=2.0)   # SAC-N's interval ends at 2.4 MB/J, four times the ceiling
    top = ax.get_ylim()[1]
    assert top == pytest.approx(MARGIN * 0.60)   # the ceiling, the highest thing shown, plus the margin
    marks = [line for line in ax.lines if line.get_gid() == CUT_GID]
    assert len(marks) == 1 and marks[0].get_xdata()[0] == pytest.approx(1.0)   # one triangle, on SAC-N's bar


def test_the_caption_names_the_cut_bar_and_where_its_interval_ends():
    fig, _ = _method_bars(ci_of_sac_n=2.0)
    caption = Figure(fig, "x", "Energy efficiency.").caption
    assert "1 error bar reaches above the panel" in caption
    # a caption is text: it writes the paper's MB, as every banner says, where the axis writes Mbit (review 5, item 13)
    assert "SAC-N: 2.400" in caption and "(MB/J)" in caption and "Mbit" not in caption
    assert "BC:" not in caption and "LLM-CRDT:" not in caption   # only the cut bar is named


def test_error_bars_that_fit_are_shown_whole_and_not_mentioned():
    fig, ax = _method_bars(ci_of_sac_n=0.3)   # ends at 0.7, within ALLOW of the ceiling
    assert ax.get_ylim()[1] >= 0.7 and ax.get_ylim()[1] <= ALLOW * 0.60
    assert Figure(fig, "x", "Energy efficiency.").caption == "Energy efficiency."


def test_capping_twice_gives_the_same_figure():
    fig, ax = _method_bars(ci_of_sac_n=2.0)
    first, ylim = cap_error_bars(fig), ax.get_ylim()
    assert cap_error_bars(fig) == first and ax.get_ylim() == ylim
    assert sum(line.get_gid() == CUT_GID for line in ax.lines) == 1


def test_panels_sharing_y_are_scaled_together_and_named_by_their_titles():
    res = {v: {s: {"llm_crdt": {"mean": 0.2, "ci95": 1.0 if v == 20 else 0.01}, "planner": {"mean": 0.4, "ci95": 0.01}}
               for s in P.SCHEDULER_STYLE} for v in (10, 20)}
    fig, axes = plt.subplots(1, 2)
    cut = P.plot_schedulers(axes, res, [10, 20], "number of devices $N$")
    assert cut == len(P.SCHEDULER_STYLE) and axes[0].get_ylim() == axes[1].get_ylim()
    caption = Figure(fig, "x", "Fig. 7.").caption
    assert "LLM-CRDT flying, random, $N$ = 20: 1.200" in caption and "the planner flying" not in caption


def test_a_bar_chart_drawn_by_a_page_itself_is_capped_by_its_figure():
    # page 07's ranks figure draws its own bars (categorical x); its Figure still cuts and names them
    fig, ax = plt.subplots()
    means = [0.3, 0.35]
    ax.bar(["0", "16"], means, yerr=P.error_bars(means, [0.02, 1.4]), label="LLM-CRDT (ours)")
    ax.set_xlabel("LoRA rank $r$")
    ax.set_ylabel("energy efficiency (MB/J)")
    caption = Figure(fig, "x", "Ranks.").caption
    assert "LLM-CRDT (ours), $r$ = 16: 1.750" in caption
    assert ax.get_ylim()[1] == pytest.approx(MARGIN * 0.35)


def test_horizontal_intervals_and_log_axes_are_left_alone():
    fig, ax = plt.subplots()
    ax.errorbar([0.1, 0.2], [0, 1], xerr=[5.0, 0.1], fmt="o")
    ax.set_xlim(-1, 1)
    assert cap_error_bars(fig) == [] and ax.get_xlim() == (-1, 1)
    fig, ax = plt.subplots()
    ax.errorbar([0, 1], [1.0, 2.0], yerr=[0.1, 50.0])
    ax.set_yscale("log")
    before = ax.get_ylim()
    assert cap_error_bars(fig) == [] and ax.get_ylim() == before


def test_every_error_bar_of_a_sweep_is_listed_once():
    fig, ax = plt.subplots()
    points = {m: {10: {"mean": 0.3, "ci95": 1.5}, 20: {"mean": 0.4, "ci95": 0.05}} for m in ("dt", "llm_crdt")}
    P.plot_sweep(ax, points, "context length $K$")
    cuts = cap_error_bars(fig)
    assert [c.name for c in cuts] == ["DT, $K$ = 10", "LLM-CRDT, $K$ = 10"]
    assert all(c.upper == pytest.approx(1.8) for c in cuts) and np.isfinite(cuts[0].top)


def test_a_cut_bar_is_named_with_its_axis_unit():
    """Review 4, item 27: "LLM-DT, 20: 0.782" on the data-quantity figure read as 20 what; the name
    carries the x axis' unit where its label ends in one."""
    fig, ax = plt.subplots()
    points = {"llm_dt": {20.0: {"mean": 0.3, "ci95": 1.5}, 100.0: {"mean": 0.4, "ci95": 0.05}}}
    P.plot_sweep(ax, points, "share of the SAC dataset (%)")
    assert [c.name for c in cap_error_bars(fig)] == ["LLM-DT, 20 %"]
    fig, ax = plt.subplots()
    P.plot_sweep(ax, {"llm_dt": {20.0: {"mean": 0.3, "ci95": 1.5}, 30.0: {"mean": 0.4, "ci95": 0.05}}},
                 "maximum data amount $D_{\\max}$ (MB)")
    assert [c.name for c in cap_error_bars(fig)] == ["LLM-DT, $D_{\\max}$ = 20 MB"]

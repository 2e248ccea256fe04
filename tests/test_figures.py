"""The figures keep one look per method (issue 23): a legend never draws a method in another's
colour, nor a dataset or a scheduler in a method's; error bars never squash the curves."""
from __future__ import annotations

import matplotlib

matplotlib.use("agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from uavdc_core.report import plotting as P  # noqa: E402

FAMILY = ["dt", "llm_dt", "llm_crdt"]


def _quality():
    return {"sac": {m: {"mean": 1.0, "ci95": 0.1} for m in FAMILY}, "td3": {m: {"mean": 0.8, "ci95": 0.1} for m in FAMILY}}


def test_a_legend_in_another_methods_colour_is_caught():
    # The dataset-quality figure as it was: a bar container's legend takes its first bar's colour (DT's).
    fig, ax = plt.subplots()
    for j, d in enumerate(_quality()):
        ax.bar(np.arange(3) + 0.4 * j, [1, 1, 1], 0.4, color=[P.STYLE[m]["color"] for m in FAMILY], label=f"{d.upper()} dataset")
    ax.set_xticks(np.arange(3), [P.label(m) for m in FAMILY])
    ax.legend()
    assert [p.split(" is drawn")[0] for p in P.legend_problems(fig)] == ["legend entry 'SAC dataset'",
                                                                          "legend entry 'TD3 dataset'"]
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], color=P.STYLE["sac"]["color"], label="DT")
    ax.legend()
    assert "not in DT's" in P.legend_problems(fig)[0]


def test_the_books_figures_keep_their_colours():
    fig, ax = plt.subplots()
    P.plot_dataset_quality(ax, _quality(), FAMILY)
    assert not P.legend_problems(fig)
    fig, axes = plt.subplots(1, 2)
    res = {v: {s: {"llm_crdt": {"mean": 1.0, "ci95": 0.2}, "planner": {"mean": 2.0, "ci95": 0.1}}
               for s in P.SCHEDULER_STYLE} for v in (10, 20)}
    P.plot_schedulers(axes, res, [10, 20], "N")
    assert not P.legend_problems(fig)
    assert len(fig.legends[0].get_texts()) == len(P.SCHEDULER_STYLE)      # one entry per scheduler, not eight
    fig, ax = plt.subplots()
    P.plot_scheduler_bars(ax, {s: res[10][s] for s in P.SCHEDULER_STYLE})
    assert not P.legend_problems(fig)


def test_a_figure_without_methods_may_use_any_colour():
    # the system model's figures (coverage in red): no method on them, so nothing to misread
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], color=P.STYLE["llm_crdt"]["color"], label="coverage")
    ax.legend()
    assert not P.legend_problems(fig)


def test_pages_refuse_a_misleading_legend():
    from uavdc_core.report.pages import figure
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], color=P.STYLE["dt"]["color"], label="SAC dataset")
    ax.set_xticks([0, 1], ["DT", "LLM-DT"])
    ax.legend()
    with pytest.raises(ValueError, match="SAC dataset"):
        figure(fig, "x", "caption")


def test_a_wide_error_bar_is_cut_not_followed():
    fig, ax = plt.subplots()
    points = {m: {10: {"mean": 0.3, "ci95": 1.5}, 20: {"mean": 0.4, "ci95": 0.05}} for m in FAMILY}
    cut = P.plot_sweep(ax, points, "N")
    assert cut == 3 and ax.get_ylim()[1] == pytest.approx(0.4 * 1.15)   # the means fill the panel
    assert "3 error bars reach above the panel" in P.cut_words(cut) and P.cut_words(0) == ""

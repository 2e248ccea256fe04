"""Figures drawn the way the paper draws them (lines with markers, grids, MB/J on the y axis).

Plotting only: no experiment logic lives here (and this module does not enter cache keys).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

from ..sim.config import SystemConfig
from ..sim.physics import achievable_rate, channel_gain, dbm_to_watt, max_range_speed, min_power_speed, propulsion_power

__all__ = ["plot_layout", "plot_power", "plot_channel", "plot_trajectories", "table", "plot_learning_curves",
           "plot_log", "plot_method_bars", "plot_sweep", "plot_system_settings", "legend_outside", "style",
           "STYLE", "REFERENCE_STYLE", "SCHEDULER_STYLE", "SWEEP_AXIS", "MARKERS", "label"]

MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*", "<", ">"]

# One look per method, on every figure of the book. LLM-CRDT (the paper's method) is the only red
# one, with a star, a thicker line and drawn on top.
STYLE: dict[str, dict] = {
    "td3": {"color": "#1f77b4", "marker": "v"},
    "sac": {"color": "#ff7f0e", "marker": "^"},
    "td3_bc": {"color": "#2ca02c", "marker": "s"},
    "sac_n": {"color": "#9467bd", "marker": "P"},
    "bc": {"color": "#8c564b", "marker": "D"},
    "dt": {"color": "#17becf", "marker": "o"},
    "llm_dt": {"color": "#e377c2", "marker": "X"},
    "llm_crdt": {"color": "#d62728", "marker": "*", "lw": 2.4, "ms": 10, "zorder": 10},
}
# The references (not learned): black and grey, dashed or dotted, no markers.
REFERENCE_STYLE: dict[str, dict] = {
    "planner": {"color": "k", "ls": "--", "lw": 1.2},
    "upper bound": {"color": "0.45", "ls": ":", "lw": 1.5},
    "random": {"color": "0.6", "ls": "-.", "lw": 1.2},
}
# Page 06's schedulers (the UAV flown by LLM-CRDT): Algorithm 1 in LLM-CRDT's emphasis.
SCHEDULER_STYLE: dict[str, dict] = {
    "optimal": {"color": "#d62728", "marker": "*", "lw": 2.4, "ms": 10, "zorder": 10},
    "random": {"color": "#7f7f7f", "marker": "o"},
    "data_aware": {"color": "#1f77b4", "marker": "s"},
    "gain_aware": {"color": "#2ca02c", "marker": "^"},
}
# The axis of each system-settings sweep: symbol and unit.
SWEEP_AXIS = {"n_devices": "number of devices $N$", "d_max": "maximum data amount $D_{\\max}$ (MB)",
              "omega_max": "maximum azimuth angle $\\omega_{\\max}$ (rad)", "height": "flight height $H$ (m)"}
EFFICIENCY = "energy efficiency (MB/J)"


def plot_layout(ax, env, points=None) -> None:
    """Devices, the region, and coverage discs of radius R_max at ``points`` (default: start)."""
    from matplotlib.patches import Circle

    cfg = env.cfg
    ax.scatter(env.device_xy[:, 0], env.device_xy[:, 1], s=12, color="tab:blue", label="IoT devices")
    pts = np.atleast_2d(points if points is not None else [cfg.start_xy])
    for i, p in enumerate(pts):
        ax.add_patch(Circle(tuple(p), cfg.coverage_radius, fill=True, alpha=0.12, color="tab:red",
                            label="coverage, $R_{\\max}$" if i == 0 else None))
        covered = env.covered(p)
        ax.scatter(env.device_xy[covered, 0], env.device_xy[covered, 1], s=14, color="tab:red")
        ax.plot(*p, "^", color="tab:red", ms=7)
    ax.set_xlim(0, cfg.x_max)
    ax.set_ylim(0, cfg.y_max)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    legend_outside(ax, where="below", ncol=2)


def plot_power(ax, cfg: SystemConfig) -> None:
    """P(v) over [0, V_max] with the hover power, the minimum-power and the maximum-range speeds."""
    v = np.linspace(0.0, cfg.v_max, 400)
    ax.plot(v, propulsion_power(v, cfg), color="k", label="$P(v)$, eq. (2)")
    ax.axhline(cfg.hover_power_w, ls="--", color="tab:gray", label=f"hover $P_1+P_2$ = {cfg.hover_power_w:.2f} W")
    v_star, p_star = min_power_speed(cfg)
    ax.plot(v_star, p_star, "o", color="tab:red", label=f"min power: {p_star:.1f} W at {v_star:.1f} m/s")
    v_r, e_r = max_range_speed(cfg)
    ax.plot(v_r, float(propulsion_power(v_r, cfg)), "s", color="tab:blue",
            label=f"max range: {e_r:.2f} J/m at {v_r:.1f} m/s")
    ax.set_xlabel("speed $v$ (m/s)")
    ax.set_ylabel("propulsion power (W)")
    ax.grid(alpha=0.3)
    legend_outside(ax)


def plot_channel(ax_gain, ax_rate, cfg: SystemConfig) -> None:
    """Expected channel gain (eq. 6) and rate on one RB at mean interference (eq. 7) vs distance."""
    d = np.linspace(0.0, 2.0 * cfg.coverage_radius, 300)
    g = channel_gain(d, cfg)
    ax_gain.semilogy(d, g, color="k")
    ax_gain.set_xlabel("horizontal distance (m)")
    ax_gain.set_ylabel("channel gain $g$")
    i_w = 0.0 if cfg.interference_dbm is None else float(dbm_to_watt(cfg.interference_dbm))
    ax_rate.plot(d, achievable_rate(g, i_w, cfg) / cfg.data_unit_bits, color="k")
    ax_rate.set_xlabel("horizontal distance (m)")
    ax_rate.set_ylabel("rate on one RB (MB/s)")
    for ax in (ax_gain, ax_rate):
        ax.axvline(cfg.coverage_radius, ls="--", color="tab:red", label="$R_{\\max}$")
        ax.grid(alpha=0.3)
    legend_outside(ax_rate)


def plot_trajectories(axes, env, episodes: dict) -> None:
    """One panel per named EpisodeResult: devices and the UAV's path."""
    for ax, (name, ep) in zip(np.atleast_1d(axes), episodes.items()):
        ax.scatter(env.device_xy[:, 0], env.device_xy[:, 1], s=10, color="tab:blue")
        ax.plot(ep.trajectory[:, 0], ep.trajectory[:, 1], "-", color="tab:red", lw=1)
        ax.plot(*ep.trajectory[0], "o", color="k", ms=6)
        ax.set_title(f"{name}: {ep.episode_return:.2f} MB/J, {ep.length} slots", fontsize=9)
        ax.set_xlim(0, env.cfg.x_max)
        ax.set_ylim(0, env.cfg.y_max)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
    np.atleast_1d(axes)[0].set_ylabel("y (m)")



def label(method: str) -> str:
    """The paper's name of a method (LLM-CRDT, SAC-N), never its key."""
    from ..pipeline.experiments import LABELS
    return LABELS.get(method, method)


_label = label


def style(name: str, i: int = 0) -> dict:
    """Line/marker keyword arguments of a method (or reference) with its label."""
    if name in STYLE:
        kw = {"lw": 1.5, "ms": 6, "zorder": 3, **STYLE[name]}
        return {**kw, "label": label(name)}
    if name in REFERENCE_STYLE:
        return {**REFERENCE_STYLE[name], "label": name}
    return {"marker": MARKERS[i % len(MARKERS)], "lw": 1.5, "ms": 6, "label": name}


def legend_outside(ax, where: str = "right", ncol: int = 1) -> None:
    """A legend beside the axes (or below a figure), never over the data."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return
    if where == "right":
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    else:
        ax.figure.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=ncol, fontsize=8,
                         frameon=False)


def _fmt_cell(v, fmt: str) -> str:
    if v is None:
        return "–"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return "–" if np.isnan(v) else fmt.format(v)
    if isinstance(v, (int, np.integer)):
        return f"{int(v):,}" if fmt in ("{:,}", "int") else (fmt.format(v) if "d" in fmt or "," in fmt else str(v))
    return str(v)


def table(rows: dict, columns: list[str] | None = None, fmt: str | dict = "{:.3f}", index: str = "",
          caption: str | None = None, name: str | None = None, align: str = "left"):
    """A Markdown table (rendered by the book) from ``{row name: {column: value}}``.

    :param fmt: one format for every float, or ``{column: format}`` (one precision per column;
        columns not named get ``{:.3f}``). Missing values and ``None`` are shown as "–", booleans as
        yes/no.
    :param caption: with ``name``, a numbered table (label ``tbl-<name>``) with this caption.
    """
    from IPython.display import Markdown

    columns = columns or list(dict.fromkeys(c for r in rows.values() for c in r))
    fmts = fmt if isinstance(fmt, dict) else {}
    default = "{:.3f}" if isinstance(fmt, dict) else fmt

    lines = ["| " + " | ".join([index] + columns) + " |", "|:--|" + "--:|" * len(columns)]
    lines += ["| " + " | ".join([str(r_name)] + [_fmt_cell(r.get(c, float("nan")), fmts.get(c, default))
                                                for c in columns]) + " |"
              for r_name, r in rows.items()]
    body = "\n".join(lines)
    if caption is None:
        return Markdown(body)
    label_line = f":name: tbl-{name}\n" if name else ""
    return Markdown(f":::{{table}} {caption.strip()}\n{label_line}:align: {align}\n\n{body}\n:::\n")


def _yerr(means, cis):
    """Error bars of 95 % intervals, clipped at zero (an efficiency is never negative)."""
    lo = [0.0 if ci is None or np.isnan(ci) else min(ci, max(m, 0.0)) for m, ci in zip(means, cis)]
    hi = [0.0 if ci is None or np.isnan(ci) else ci for ci in cis]
    return np.array([lo, hi])


def _budget_x(steps: np.ndarray, x: str) -> np.ndarray:
    return steps / steps[-1] if x == "fraction" and len(steps) and steps[-1] > 0 else steps


def _x_label(x: str, unit: str = "training steps") -> str:
    return "fraction of the training budget" if x == "fraction" else unit


def plot_learning_curves(ax, records: dict, ylabel: str = "episode energy efficiency (MB/J)", x: str = "steps",
                         unit: str = "training steps", legend: bool = True) -> None:
    """Mean over training seeds of each method's evaluation curve, with a min-max band.

    :param x: ``"steps"``, or ``"fraction"`` of each method's own budget (methods with very
        different step counts on one axis).
    """
    for i, (m, rs) in enumerate(records.items()):
        curves = [r["curve"] for r in rs if r["curve"].get("steps")]
        if not curves:
            continue
        n = min(len(c["steps"]) for c in curves)
        steps = _budget_x(np.asarray(curves[0]["steps"][:n], dtype=float), x)
        ys = np.array([c["returns"][:n] for c in curves])
        kw = style(m, i)
        ax.plot(steps, ys.mean(0), **{**kw, "ms": kw.get("ms", 6) * 0.7})
        if len(ys) > 1:
            ax.fill_between(steps, ys.min(0), ys.max(0), alpha=0.12, color=kw.get("color"))
    ax.set_xlabel(_x_label(x, unit))
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if legend:
        legend_outside(ax)


def plot_log(ax, records: dict, key: str, ylabel: str, smooth: int = 10, logy: bool = False, x: str = "steps",
             legend: bool = True) -> None:
    """A training metric (e.g. ``losses/action_mse``) over steps (or the fraction of each method's
    budget), mean over seeds, smoothed."""
    for i, (m, rs) in enumerate(records.items()):
        logs = [r["log"] for r in rs if r["log"].get(key)]
        if not logs:
            continue
        n = min(len(lg[key]) for lg in logs)
        steps = np.asarray(logs[0]["step"][:n], dtype=float)
        y = np.nanmean(np.array([lg[key][:n] for lg in logs], dtype=float), axis=0)
        k = max(1, min(smooth, n // 5))
        if k > 1:
            y = np.convolve(y, np.ones(k) / k, mode="valid")
            steps = steps[k - 1:]
        kw = style(m, i)
        kw["ms"] = kw.get("ms", 6) * 0.6
        ax.plot(_budget_x(steps, x), y, markevery=max(1, len(y) // 8), **kw)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(_x_label(x))
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    if legend:
        legend_outside(ax)


def plot_method_bars(ax, summary: dict, reference: dict | None = None, paper: dict | None = None) -> None:
    """Energy efficiency of each method: mean over training seeds (bar, in the method's colour),
    each seed's score (dots), the 95 % interval clipped at zero, reference lines, and the paper's
    numbers as hollow diamonds where it states them."""
    names = list(summary)
    x = np.arange(len(names))
    means = [summary[m]["mean"] for m in names]
    yerr = _yerr(means, [summary[m]["ci95"] for m in names])
    colours = [style(m)["color"] if m in STYLE else "tab:gray" for m in names]
    ax.bar(x, means, yerr=yerr, capsize=3, color=colours, alpha=0.55,
           edgecolor=["k" if m == "llm_crdt" else "none" for m in names], linewidth=1.5)
    for i, m in enumerate(names):
        vals = summary[m].get("values") or []
        if vals:
            ax.plot(np.full(len(vals), i) + np.linspace(-0.15, 0.15, len(vals)), vals, ".", color="k", ms=4,
                    label="one training seed" if i == 0 else None, zorder=5)
    for name, value in (reference or {}).items():
        key = "upper bound" if "bound" in name else ("planner" if "planner" in name else "random")
        ax.axhline(value, **{**REFERENCE_STYLE[key], "label": name})
    for m, value in (paper or {}).items():
        if m in names:
            ax.plot(names.index(m), value, "D", mfc="none", mec="k", ms=8, label=f"the paper: {label(m)}")
    ax.set_xticks(x, [label(m) for m in names], rotation=30, ha="right")
    ax.set_ylabel(EFFICIENCY)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3, axis="y")
    legend_outside(ax)


def plot_sweep(ax, points: dict, xlabel: str, reference: dict | None = None, ylabel: str = EFFICIENCY,
               legend: bool = True, styles: dict | None = None) -> None:
    """Lines with markers over a swept value, one per series, 95 % CI error bars clipped at zero;
    the x ticks are the swept values.

    :param points: {series name (a method key or a label): {x value: {"mean": ..., "ci95": ...}}}.
    :param reference: the same shape, drawn dashed (the planner, the upper bound).
    :param styles: {series name: style keywords} for series that are not methods.
    """
    xs_all: list = []
    for i, (name, series) in enumerate(points.items()):
        xs = [float(x) for x in series]
        xs_all += xs
        means = [series[x]["mean"] for x in series]
        kw = {**style(name, i), **((styles or {}).get(name, {}))}
        ax.errorbar(xs, means, yerr=_yerr(means, [series[x]["ci95"] for x in series]), capsize=3, **kw)
    for name, series in (reference or {}).items():
        key = "upper bound" if "bound" in name else ("planner" if "planner" in name else "random")
        ax.plot([float(x) for x in series], [series[x]["mean"] for x in series], **{**REFERENCE_STYLE[key], "label": name})
    ticks = sorted(set(xs_all))
    if ticks:
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if legend:
        legend_outside(ax)


def plot_system_settings(axes, sweeps: dict) -> None:
    """The paper's Fig. 5: one panel per sweep ((a) N, (b) D_max, (c) omega_max, (d) H), from the
    results files of page 04, and one legend for all four.

    :param sweeps: {sweep name: results of ``04_system_settings_<sweep>``}.
    """
    for k, (ax, (sweep, r)) in enumerate(zip(np.ravel(axes), sweeps.items())):
        reference = {"planner (full knowledge)": {v: ref["planner"] for v, ref in r["reference"].items()},
                     "upper bound": {v: ref["upper_bound"] for v, ref in r["reference"].items()}}
        plot_sweep(ax, r["methods"], SWEEP_AXIS[sweep], reference, legend=False)
        ax.set_title(f"({'abcd'[k]})", loc="left")
    legend_outside(np.ravel(axes)[0], where="below", ncol=5)

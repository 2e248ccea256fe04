"""Figures drawn the way the paper draws them (lines with markers, grids, MB/J on the y axis).

Plotting only: no experiment logic lives here (and this module does not enter cache keys).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

from .config import SystemConfig
from .physics import achievable_rate, channel_gain, dbm_to_watt, max_range_speed, min_power_speed, propulsion_power

__all__ = ["plot_layout", "plot_power", "plot_channel", "plot_trajectories", "table", "plot_learning_curves",
           "plot_log", "plot_method_bars", "plot_sweep", "MARKERS"]

MARKERS = ["o", "s", "^", "v", "D", "P", "X", "*", "<", ">"]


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
    ax.legend(loc="upper right", fontsize=8)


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
    ax.legend(fontsize=8)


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
        ax.legend(fontsize=8)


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


def table(rows: dict, columns: list[str] | None = None, fmt: str = "{:.4g}", index: str = ""):
    """A Markdown table (rendered by the book) from ``{row name: {column: value}}``."""
    from IPython.display import Markdown

    columns = columns or list(dict.fromkeys(c for r in rows.values() for c in r))

    def cell(v):
        if isinstance(v, (float, np.floating)):
            return "–" if np.isnan(v) else fmt.format(v)
        return str(v)

    lines = ["| " + " | ".join([index] + columns) + " |", "|" + "---|" * (len(columns) + 1)]
    lines += ["| " + " | ".join([str(name)] + [cell(r.get(c, float("nan"))) for c in columns]) + " |"
              for name, r in rows.items()]
    return Markdown("\n".join(lines))


def _label(method: str) -> str:
    from .experiments import LABELS
    return LABELS.get(method, method)


def plot_learning_curves(ax, records: dict, ylabel: str = "episode energy efficiency (MB/J)") -> None:
    """Mean over training seeds of each method's evaluation curve, with a min-max band."""
    for i, (m, rs) in enumerate(records.items()):
        curves = [r["curve"] for r in rs if r["curve"].get("steps")]
        if not curves:
            continue
        n = min(len(c["steps"]) for c in curves)
        steps = np.asarray(curves[0]["steps"][:n], dtype=float)
        ys = np.array([c["returns"][:n] for c in curves])
        ax.plot(steps, ys.mean(0), marker=MARKERS[i % len(MARKERS)], ms=4, label=_label(m))
        if len(ys) > 1:
            ax.fill_between(steps, ys.min(0), ys.max(0), alpha=0.15)
    ax.set_xlabel("training steps")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def plot_log(ax, records: dict, key: str, ylabel: str, smooth: int = 10, logy: bool = False) -> None:
    """A training metric (e.g. ``losses/action_mse``) over steps, mean over seeds, smoothed."""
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
        ax.plot(steps, y, label=_label(m), marker=MARKERS[i % len(MARKERS)], ms=3, markevery=max(1, len(y) // 8))
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel("training steps")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def plot_method_bars(ax, summary: dict, reference: dict | None = None, paper: dict | None = None) -> None:
    """Energy efficiency of each method (mean and 95 % CI over training seeds), reference lines,
    and the paper's numbers as hollow markers where it states them."""
    names = list(summary)
    x = np.arange(len(names))
    means = [summary[m]["mean"] for m in names]
    errs = [0.0 if np.isnan(summary[m]["ci95"]) else summary[m]["ci95"] for m in names]
    ax.bar(x, means, yerr=errs, capsize=3, color=["tab:gray"] * 5 + ["tab:blue", "tab:orange", "tab:red"][: max(0, len(names) - 5)])
    for name, value in (reference or {}).items():
        ax.axhline(value, ls="--", lw=1, color="k" if "bound" in name else "tab:green", label=name)
    for m, value in (paper or {}).items():
        if m in names:
            ax.plot(names.index(m), value, "D", mfc="none", mec="k", ms=8, label=f"paper: {_label(m)} {value:.2f}")
    ax.set_xticks(x, [_label(m) for m in names], rotation=30)
    ax.set_ylabel("energy efficiency (MB/J)")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)


def plot_sweep(ax, points: dict, xlabel: str, reference: dict | None = None,
               ylabel: str = "energy efficiency (MB/J)") -> None:
    """Lines with markers over a swept value, one per series, 95 % CI error bars.

    :param points: {series name: {x value: {"mean": ..., "ci95": ...}}}.
    :param reference: the same shape, drawn dashed (the planner, the upper bound).
    """
    for i, (name, series) in enumerate(points.items()):
        xs = list(series)
        ax.errorbar(xs, [series[x]["mean"] for x in xs],
                    yerr=[0 if np.isnan(series[x]["ci95"]) else series[x]["ci95"] for x in xs],
                    marker=MARKERS[i % len(MARKERS)], ms=5, capsize=3, label=_label(name))
    for j, (name, series) in enumerate((reference or {}).items()):
        xs = list(series)
        ax.plot(xs, [series[x]["mean"] for x in xs], ls="--", color=["k", "tab:gray", "tab:green"][j % 3], label=name)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)

"""Figures drawn the way the paper draws them (lines with markers, grids, MB/J on the y axis).

Plotting only: no experiment logic lives here (and this module does not enter cache keys).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

from ..sim.config import SystemConfig
from ..sim.physics import achievable_rate, channel_gain, dbm_to_watt, max_range_speed, min_power_speed, propulsion_power
from .panel_scale import cap_error_bars, cut_words, error_bars, list_cut_ends_in  # the axis every efficiency panel shares

__all__ = ["plot_layout", "plot_power", "plot_channel", "plot_trajectories", "table", "plot_learning_curves",
           "plot_log", "plot_method_bars", "plot_sweep", "plot_system_settings", "legend_outside", "style",
           "STYLE", "REFERENCE_STYLE", "SCHEDULER_STYLE", "SWEEP_AXIS", "MARKERS", "label", "legend_problems",
           "plot_schedulers", "plot_dataset_quality", "cut_words", "SCHEDULER_NAMES", "plot_scheduler_bars",
           "system_settings_figure", "error_bars", "reference_key", "NUDGE", "NUDGED", "nudged_words", "MB", "data_unit", "EFFICIENCY"]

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
    "efficiency ceiling": {"color": "0.45", "ls": ":", "lw": 1.5},
    "random": {"color": "0.6", "ls": "-.", "lw": 1.2},
}
# Page 06's schedulers (the UAV flown by LLM-CRDT): Algorithm 1, the paper's, in LLM-CRDT's emphasis;
# the baselines in colours that no method has, so that no scheduler reads as a method.
SCHEDULER_STYLE: dict[str, dict] = {
    "optimal": {"color": "#d62728", "marker": "*", "lw": 2.4, "ms": 10, "zorder": 10},
    "random": {"color": "#7f7f7f", "marker": "o"},
    "data_aware": {"color": "#bcbd22", "marker": "s"},
    "gain_aware": {"color": "#393b79", "marker": "^"},
}
SCHEDULER_NAMES = {"optimal": "Algorithm 1 (optimal)", "random": "random", "data_aware": "remaining-data-aware",
                   "gain_aware": "channel-gain-aware"}
# Legend entries that share a method's look on purpose: the paper's scheduler is drawn as the paper's method.
_SHARED_LOOK = {SCHEDULER_NAMES["optimal"]: "llm_crdt"}


def data_unit(bits: float) -> str:
    """The paper's data unit "MB" as a figure's axis writes it, read as ``bits`` bits: a wireless
    reader takes "MB" for a megabyte, so an axis names the reading (10^6 bits "Mbit", 8·10^6 bits
    "MByte"); any other reading keeps the paper's "MB" (the banner of every page says how many bits)."""
    return {1e6: "Mbit", 8e6: "MByte"}.get(float(bits), "MB")


MB = data_unit(SystemConfig().data_unit_bits)
"""The data unit of every axis of the book (the profiles keep the paper's reading, ``data_unit_bits``)."""
# The axis of each system-settings sweep: symbol and unit.
SWEEP_AXIS = {"n_devices": "number of devices $N$", "d_max": f"maximum data amount $D_{{\\max}}$ ({MB})",
              "omega_max": "maximum azimuth angle $\\omega_{\\max}$ (rad)", "height": "flight height $H$ (m)"}
EFFICIENCY = f"energy efficiency ({MB}/J)"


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
    ax_rate.set_ylabel(f"rate on one RB ({data_unit(cfg.data_unit_bits)}/s)")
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
        ax.set_title(f"{name}: {ep.episode_return:.2f} {MB}/J, {ep.length} slots", fontsize=9)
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


def reference_key(name: str) -> str:
    """The look of a reference line, from its name: the efficiency ceiling, the planner or the random policy."""
    return "efficiency ceiling" if "ceiling" in name else ("planner" if "planner" in name else "random")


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


def _seen_colour(handle) -> str | None:
    """The colour a reader sees in a legend entry: a line's, a marker's where there is no line, a
    patch's face (its edge where it is hollow)."""
    from matplotlib.colors import to_hex
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    try:
        if isinstance(handle, Line2D):
            if handle.get_linestyle() not in ("None", "none", "", " "):
                return to_hex(handle.get_color())
            face = handle.get_markerfacecolor()
            return to_hex(handle.get_markeredgecolor() if str(face).lower() == "none" else face)
        if isinstance(handle, Patch):
            face = handle.get_facecolor()
            return to_hex(handle.get_edgecolor() if face[3] == 0 else face, keep_alpha=False)
    except ValueError:
        return None
    return None


def legend_problems(fig) -> list[str]:
    """Legend entries that misread the book's one look per method: a method's entry not in its
    colour, or another entry (a dataset, a scheduler) in a method's colour without naming it."""
    from matplotlib.colors import to_hex

    own = {to_hex(v["color"]): m for m, v in STYLE.items()}
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    names = {label(m) for m in STYLE}
    shown = [t.get_text() for ax in fig.axes for t in ax.get_xticklabels() + ax.get_yticklabels()] + \
            [t.get_text() for lg in legends for t in lg.get_texts()] + [ax.get_title(loc="left") for ax in fig.axes]
    if not any(n in text for text in shown for n in names):
        return []  # no method on this figure (the system model's): its colours cannot be misread as one
    out = []
    for lg in legends:
        for handle, text in zip(lg.legend_handles, lg.get_texts()):
            name, colour = text.get_text(), _seen_colour(handle)
            if colour is None:
                continue
            method = next((m for m in STYLE if label(m) == name), None)
            if method is not None and colour != to_hex(STYLE[method]["color"]):
                out.append(f"legend entry {name!r} is drawn in {colour}, not in {label(method)}'s {STYLE[method]['color']}")
            elif method is None and colour in own and label(own[colour]) not in name \
                    and _SHARED_LOOK.get(name) != own[colour]:
                out.append(f"legend entry {name!r} is drawn in {label(own[colour])}'s colour {colour}")
    return out


def _fmt_cell(v, fmt: str) -> str:
    if v is None:
        return "–"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    # a number's sign is the true minus (U+2212), as every mean ± interval of the book prints it
    if isinstance(v, (float, np.floating)):
        return "–" if np.isnan(v) else fmt.format(v).replace("-", "−")
    if isinstance(v, (int, np.integer)):
        return (f"{int(v):,}" if fmt in ("{:,}", "int") else (fmt.format(v) if "d" in fmt or "," in fmt else str(v))
                ).replace("-", "−")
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

    def prose(c: str) -> bool:   # a column of sentences (the claims page's rules) reads left-aligned, numbers right
        cells = [r.get(c) for r in rows.values()]
        return all(isinstance(v, str) for v in cells) and any(len(v) > 60 for v in cells)
    lines = ["| " + " | ".join([index] + columns) + " |", "|:--|" + "".join(":--|" if prose(c) else "--:|" for c in columns)]
    lines += ["| " + " | ".join([str(r_name)] + [_fmt_cell(r.get(c, float("nan")), fmts.get(c, default))
                                                for c in columns]) + " |"
              for r_name, r in rows.items()]
    body = "\n".join(lines)
    if caption is None:
        return Markdown(body)
    label_line = f":name: tbl-{name}\n" if name else ""
    return Markdown(f":::{{table}} {caption.strip()}\n{label_line}:align: {align}\n\n{body}\n:::\n")


def _budget_x(steps: np.ndarray, x: str) -> np.ndarray:
    return steps / steps[-1] if x == "fraction" and len(steps) and steps[-1] > 0 else steps


def _x_label(x: str, unit: str = "training steps") -> str:
    return "fraction of the training budget" if x == "fraction" else unit


def plot_learning_curves(ax, records: dict, ylabel: str = f"episode energy efficiency ({MB}/J)", x: str = "steps",
                         unit: str = "training steps", legend: bool = True, reference: dict | None = None) -> None:
    """Mean over training seeds of each method's evaluation curve, with a min-max band.

    :param x: ``"steps"``, or ``"fraction"`` of each method's own budget (methods with very
        different step counts on one axis).
    :param reference: {name: summary or value} of policies scored on the same evaluation episodes (the
        random policy, the planner), each drawn as a horizontal line in its reference look, so that a
        curve can be read against them (review 7, item 1: an untrained agent already above random).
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
    for name, value in (reference or {}).items():
        ax.axhline(value["mean"] if isinstance(value, dict) else value,
                   **{**REFERENCE_STYLE[reference_key(name)], "label": name})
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
    yerr = error_bars(means, [summary[m]["ci95"] for m in names])
    colours = [style(m)["color"] if m in STYLE else "tab:gray" for m in names]
    ax.bar(x, means, yerr=yerr, capsize=3, color=colours, alpha=0.55,
           edgecolor=["k" if m == "llm_crdt" else "none" for m in names], linewidth=1.5)
    for i, m in enumerate(names):
        vals = summary[m].get("values") or []
        if vals:
            ax.plot(np.full(len(vals), i) + np.linspace(-0.15, 0.15, len(vals)), vals, ".", color="k", ms=4,
                    label="one training seed" if i == 0 else None, zorder=5)
    for name, value in (reference or {}).items():
        ax.axhline(value, **{**REFERENCE_STYLE[reference_key(name)], "label": name})
    for m, value in (paper or {}).items():
        if m in names:
            ax.plot(names.index(m), value, "D", mfc="none", mec="k", ms=8, label=f"the paper: {label(m)}")
    ax.set_xticks(x, [label(m) for m in names], rotation=30, ha="right")
    ax.set_ylabel(EFFICIENCY)
    ax.grid(alpha=0.3, axis="y")
    cap_error_bars(ax)
    legend_outside(ax)


NUDGE = 0.02
"""How far apart :func:`plot_sweep` draws the methods of a sweep along x (a share of the gap between
its values), so that LLM-DT's line does not hide under LLM-CRDT's where the two coincide."""
def nudged_words(what: str = "methods") -> str:
    """The caption's note on :data:`NUDGE`, naming what the lines are ("methods", "backbones")."""
    return f"The lines are nudged sideways so that {what} that coincide stay visible."


NUDGED = nudged_words()


def plot_sweep(ax, points: dict, xlabel: str, reference: dict | None = None, ylabel: str = EFFICIENCY,
               legend: bool = True, styles: dict | None = None, dodge: float = NUDGE) -> int:
    """Lines with markers over a swept value, one per series, 95 % CI error bars clipped at zero;
    the x ticks are the swept values. The y axis spans the means and reference lines: an error bar
    that reaches far above it is cut at the top of the panel (:func:`~.panel_scale.cap_error_bars`).

    :param points: {series name (a method key or a label): {x value: {"mean": ..., "ci95": ...}}}.
    :param reference: the same shape, drawn dashed (the planner, the efficiency ceiling).
    :param styles: {series name: style keywords} for series that are not methods.
    :param dodge: shift of each series along x, as a share of the smallest gap between x values,
        so that series that coincide stay visible (by default :data:`NUDGE`, as every sweep of the book:
        a caller's caption says so with :data:`NUDGED`; 0 draws each series at its value).
    :returns: how many error bars are cut at the top (for the caption to say so).
    """
    xs_all = sorted({float(x) for series in points.values() for x in series})
    gap = min(np.diff(xs_all)) if len(xs_all) > 1 else 1.0
    for i, (name, series) in enumerate(points.items()):
        shift = dodge * gap * (i - (len(points) - 1) / 2)
        xs = [float(x) + shift for x in series]
        means = [series[x]["mean"] for x in series]
        yerr = error_bars(means, [series[x]["ci95"] for x in series])
        kw = {**style(name, i), **((styles or {}).get(name, {}))}
        ax.errorbar(xs, means, yerr=yerr, capsize=3, **kw)
    for name, series in (reference or {}).items():
        ax.plot([float(x) for x in series], [series[x]["mean"] for x in series],
                **{**REFERENCE_STYLE[reference_key(name)], "label": name})
    if xs_all:
        ax.set_xticks(xs_all, [f"{t:g}" for t in xs_all])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    cut = cap_error_bars(ax)
    if legend:
        legend_outside(ax)
    return len(cut)


def plot_system_settings(axes, sweeps: dict) -> int:
    """The paper's Fig. 5: one panel per sweep ((a) N, (b) D_max, (c) omega_max, (d) H), from the
    results files of page 04, and one legend for all four.

    :param sweeps: {sweep name: results of ``04_system_settings_<sweep>``}.
    :returns: how many error bars are cut at the top of their panel.
    """
    cut = 0
    for k, (ax, (sweep, r)) in enumerate(zip(np.ravel(axes), sweeps.items())):
        reference = {"planner (full knowledge)": {v: ref["planner"] for v, ref in r["reference"].items()},
                     "efficiency ceiling": {v: ref["upper_bound"] for v, ref in r["reference"].items()}}
        cut += plot_sweep(ax, r["methods"], SWEEP_AXIS[sweep], reference, legend=False, dodge=NUDGE)
        ax.set_title(f"({'abcd'[k]})", loc="left")
    legend_outside(np.ravel(axes)[0], where="below", ncol=5)
    return cut


def plot_schedulers(axes, res: dict, values: list, xlabel: str) -> int:
    """The paper's Fig. 7 in two panels that share their y axis: the UAV flown by LLM-CRDT (left)
    and by the full-knowledge planner (right), one line per scheduler, each nudged along x so that
    schedulers that coincide stay visible; one legend of the four schedulers.

    :param res: {value: {scheduler: {"llm_crdt": summary, "planner": summary}}}.
    :returns: how many error bars are cut at the top.
    """
    for ax, ctrl, title in zip(axes, ("llm_crdt", "planner"), ("LLM-CRDT flying", "the planner flying")):
        points = {SCHEDULER_NAMES[s]: {v: res[v][s][ctrl] for v in values} for s in SCHEDULER_STYLE}
        styles = {SCHEDULER_NAMES[s]: kw for s, kw in SCHEDULER_STYLE.items()}
        plot_sweep(ax, points, xlabel, legend=False, styles=styles, dodge=0.04)
        ax.set_title(title, loc="left")
    if not axes[0].get_shared_y_axes().joined(axes[0], axes[1]):
        axes[1].sharey(axes[0])  # one scale for both fliers
    axes[1].set_ylabel("")
    cut = cap_error_bars(axes[0].figure)
    legend_outside(axes[0], where="below", ncol=4)
    return len(cut)


def plot_dataset_quality(ax, q: dict, methods: list[str]) -> None:
    """The paper's Fig. 6 (b): one pair of bars per method, in the method's colour, the SAC dataset
    solid and the TD3 dataset hatched; the legend says which is which in grey, never in a method's
    colour (the x ticks name the methods).

    :param q: {dataset: {method: summary}}.
    """
    from matplotlib.patches import Patch

    width = 0.38
    look = {"sac": {"alpha": 0.9, "hatch": None}, "td3": {"alpha": 0.45, "hatch": "//"}}
    for j, d in enumerate(q):
        xs = np.arange(len(methods)) + (j - 0.5) * width
        means = [q[d][m]["mean"] for m in methods]
        ax.bar(xs, means, width, yerr=error_bars(means, [q[d][m]["ci95"] for m in methods]), capsize=3,
               color=[style(m)["color"] for m in methods], edgecolor="k", label=f"{d.upper()} dataset", **look[d])
    ax.set_xticks(np.arange(len(methods)), [label(m) for m in methods])
    ax.set_ylabel(EFFICIENCY)
    ax.grid(alpha=0.3, axis="y")
    cap_error_bars(ax)
    ax.legend(handles=[Patch(facecolor="0.6", edgecolor="k", label=f"{d.upper()} dataset", **look[d]) for d in q],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)


def plot_scheduler_bars(ax, t1: dict) -> None:
    """The paper's Fig. 7 at one system: a pair of bars per scheduler, in the scheduler's colour,
    the UAV flown by LLM-CRDT (solid) and by the planner (hatched); the legend says which is which
    in grey (the x ticks name the schedulers).

    :param t1: {scheduler: {"llm_crdt": summary, "planner": summary}}.
    """
    from matplotlib.patches import Patch

    names = list(SCHEDULER_STYLE)
    x = np.arange(len(names))
    look = {"llm_crdt": {"alpha": 1.0, "hatch": None}, "planner": {"alpha": 0.45, "hatch": "//"}}
    who = {"llm_crdt": "LLM-CRDT", "planner": "the planner"}
    for off, ctrl in ((-0.2, "llm_crdt"), (0.2, "planner")):
        means = [t1[s][ctrl]["mean"] for s in names]
        ax.bar(x + off, means, 0.4, yerr=error_bars(means, [t1[s][ctrl]["ci95"] for s in names]), capsize=3,
               color=[SCHEDULER_STYLE[s]["color"] for s in names], edgecolor="k", lw=0.6,
               label=f"{who[ctrl]} flying", **look[ctrl])
    ax.set_xticks(x, [SCHEDULER_NAMES[s] for s in names], rotation=12)
    ax.set_ylabel(EFFICIENCY)
    ax.grid(alpha=0.3, axis="y")
    cap_error_bars(ax)
    ax.legend(handles=[Patch(facecolor="0.6", edgecolor="k", label=f"{who[ctrl]} flying", **look[ctrl])
                       for ctrl in ("llm_crdt", "planner")],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)


def system_settings_figure(prof):
    """The claims page's Fig. 5 from the four results files of page 04 (a :class:`~.views.Figure`),
    or the sentence that names the sweeps that have not run (a :class:`~.views.Text`)."""
    import matplotlib.pyplot as plt

    from . import pages
    from .results import load_results
    from .views import Figure, Text
    sweeps = {s: load_results(f"04_system_settings_{s}", prof) for s in ("n_devices", "d_max", "omega_max", "height")}
    if not all(sweeps.values()):
        return Text("Fig. 5 needs the results of all four system-settings pages at this profile; missing: "
                    + ", ".join(pages.TITLES[f"04_system_settings_{s}"] for s, r in sweeps.items() if not r) + ".")
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    # each sweep page's caption lists its cut bars' upper ends: this one counts them and points there
    list_cut_ends_in(fig, "the captions of the sweep pages' figures ("
                     + ", ".join(f"{{numref}}`fig-p04-{s}`" for s in sweeps) + ")")
    plot_system_settings(axes, sweeps)
    fig.tight_layout()
    return Figure(fig, "p09-fig5",
                  "Comparison between LLM-CRDT and the benchmarks on different system settings (the paper's Fig. 5): "
                  "(a) the number of IoT devices $N$; (b) the maximum data amount $D_{\\max}$; (c) the maximum azimuth "
                  "angle $\\omega_{\\max}$; (d) the flight height $H$. "
                  + pages.intervals(prof, study="sweeps", what="error bars")
                  + " Dashed: the full-knowledge planner; dotted: the efficiency ceiling. " + NUDGED)

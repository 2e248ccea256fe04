"""Page 01's figures, tables and sentences, each from the page's one measurement
(:func:`system_model`), and the results it writes (:func:`results`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import pages
from .results import SystemModelResults
from .views import Figure, Table, Text

__all__ = ["SystemModel", "system_model", "table1", "layout_figure", "power_figure", "channel_figure", "lp_table",
           "lp_text", "lp_sizes_words", "trajectories_figure", "reference_rows", "reference_table", "table1_ceiling", "ceiling_text", "planner_words",
           "results", "found_words"]


@dataclass
class SystemModel:
    """What page 01 measures: the environment of the profile, the LP against the Hungarian algorithm,
    the two reference policies' episodes and the efficiency ceilings."""
    profile: Any
    env: Any
    seed: int
    lp_instances: int
    check: dict[str, dict[str, float]]
    """:func:`uavdc_core.sim.allocator.compare_methods` per size."""
    runs: dict[str, list]
    """The reference policies' episodes (:func:`uavdc_core.pipeline.experiments.reference_episodes`)."""
    bounds: list[float]
    """The ceiling of this build's system on each evaluation episode."""
    table1_bounds: list[float]
    """The ceiling of Table I's system on each evaluation episode."""
    table1_planner: list[float]
    """The full-knowledge planner's return on Table I's system on each evaluation episode (this build's
    own planner episodes where its system is Table I's): what a flight that knows every device's data
    reaches of the ceiling the claims page audits the paper against."""

    @property
    def worst_gap(self) -> float:
        return max(v["max_gap"] for v in self.check.values())


def system_model(prof, seed: int = 0, lp_instances: int = 100) -> SystemModel:
    """Check the page's parameters and measure everything page 01 shows."""
    from .. import energy_efficiency_upper_bound
    from ..checks import check_int
    from ..pipeline import experiments as ex
    from ..sim.allocator import compare_methods
    from ..sim.config import SystemConfig
    from ..sim.evaluation import make_env
    check_int("seed", seed, 0)
    check_int("lp_instances", lp_instances, 1)
    cfg, ev = prof.system, prof.evaluation
    env = make_env(cfg, layout_seed=ev.layout_seed)
    check = compare_methods(np.random.default_rng(seed), instances=lp_instances)
    runs = ex.reference_episodes(prof)  # the episodes of every page's reference numbers
    bounds = [energy_efficiency_upper_bound(cfg, ep.total_data) for ep in runs["random"]]
    paper_cfg = SystemConfig()  # Table I of the paper
    paper_env = make_env(paper_cfg, layout_seed=ev.layout_seed)
    table1_bounds = [energy_efficiency_upper_bound(paper_cfg, paper_env.reset(seed=s)[1]["total_data"])
                     for s in ev.seeds]
    if pages.is_table_i(cfg):
        table1_planner = [ep.episode_return for ep in runs["planner"]]
    else:
        from ..sim.evaluation import evaluate
        from ..sim.policies import HoverPlanner
        table1_planner = [float(v) for v in evaluate(HoverPlanner(), paper_env, ev.seeds)]
    return SystemModel(prof, env, seed, lp_instances, check, runs, bounds, table1_bounds, table1_planner)


def table1(m: SystemModel) -> Text:
    return Text(pages.table1(m.profile.system, name="p01-table1").data)


def layout_figure(m: SystemModel) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_layout
    cfg, ev = m.profile.system, m.profile.evaluation
    fig, ax = plt.subplots(figsize=(5, 5))
    probe = np.array([[cfg.x_max / 4, cfg.y_max / 4], [cfg.x_max / 2, cfg.y_max / 2],
                      [0.75 * cfg.x_max, 0.6 * cfg.y_max]])
    plot_layout(ax, m.env, probe)
    return Figure(fig, "p01-layout",
                  f"The region ($X_{{\\max}} \\times Y_{{\\max}}$ = {cfg.x_max:g} m × {cfg.y_max:g} m) with its $N$ = "
                  f"{cfg.n_devices} devices (layout seed {ev.layout_seed}) and the coverage disc of radius $R_{{\\max}} = "
                  f"H\\tan\\omega_{{\\max}}$ = {cfg.coverage_radius:.1f} m at three UAV positions (triangles); covered "
                  "devices in red.")


def power_figure(m: SystemModel) -> Figure:
    import matplotlib.pyplot as plt

    from ..sim.physics import max_range_speed, min_power_speed, propulsion_power
    from .plotting import plot_power
    cfg = m.profile.system
    v_star, p_star = min_power_speed(cfg)
    v_range, j_per_m = max_range_speed(cfg)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    plot_power(ax, cfg)
    return Figure(fig, "p01-power",
                  f"Propulsion power $P(v)$ of eq. (2) over $[0, V_{{\\max}}]$: hovering costs "
                  f"{float(propulsion_power(0.0, cfg)):.2f} W, the minimum {p_star:.2f} W is reached at $v^*$ = "
                  f"{v_star:.2f} m/s, and the energy per metre is lowest, {j_per_m:.2f} J/m, at {v_range:.2f} m/s.")


def channel_figure(m: SystemModel) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import data_unit, plot_channel
    cfg = m.profile.system
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.3))
    plot_channel(a1, a2, cfg)
    fig.tight_layout()
    return Figure(fig, "p01-channel",
                  "Left: the expected channel gain of eq. (6) against the horizontal distance from the UAV; right: the "
                  f"rate of one RB (eq. 7) at the mean interference, in the paper's MB/s, 1 MB being "
                  f"{cfg.data_unit_bits:,.0f} bits here (the axis writes {data_unit(cfg.data_unit_bits)}/s). The dashed "
                  "line is the coverage radius $R_{\\max}$.")


def lp_table(m: SystemModel) -> Table:
    return Table({size.replace("x", " × "): {"largest gap (MB)": r["max_gap"], "Hungarian (ms)": r["hungarian_ms"],
                                              "LP (ms)": r["lp_ms"], "LP / Hungarian time": r["lp_ms"] / r["hungarian_ms"]}
                  for size, r in m.check.items()}, index="$N \\times M$",
                 fmt={"largest gap (MB)": "{:.1e}", "Hungarian (ms)": "{:.3f}", "LP (ms)": "{:.2f}",
                      "LP / Hungarian time": "{:.0f}"},
                 caption=f"The LP route of Algorithm 1 (HiGHS) against the Hungarian algorithm on {m.lp_instances} "
                         f"random instances per size (seed {m.seed}): the largest difference of their optimal values, "
                         "and the mean time of one instance.", name="p01-lp")


def lp_text(m: SystemModel) -> Text:
    """The sizes the LP check solved, from its results (review 14, B14-3), and how far the two optima part."""
    return Text(f"The sizes solved: {lp_sizes_words(m.check)}. Over {m.lp_instances} instances per size, the two "
                "optimal values "
                + ("**agree to the last bit** on every instance." if m.worst_gap == 0 else
                   f"differ by at most **{m.worst_gap:.1e} MB**."))


def lp_sizes_words(check: dict[str, Any]) -> str:
    """Each size of the LP check (``check``'s "NxM" keys) against the paper's and by devices against RBs:
    "100 × 10, the paper's ($N$ = 100, $M$ = 10); 5 × 10, fewer devices than RBs; 10 × 10, as many"."""
    from ..sim.config import SystemConfig
    paper = SystemConfig()
    words = []
    for size in check:
        n, rbs = map(int, size.split("x"))
        if (n, rbs) == (paper.n_devices, paper.n_rbs):
            words.append(f"{n} × {rbs}, the paper's ($N$ = {n}, $M$ = {rbs})")
        else:
            words.append(f"{n} × {rbs}, " + ("fewer devices than RBs" if n < rbs else "as many devices as RBs"
                                              if n == rbs else "more devices than RBs"))
    return "; ".join(words)


def trajectories_figure(m: SystemModel) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_trajectories
    seeds = m.profile.evaluation.seeds
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.3))
    plot_trajectories(axes, m.env, {name: eps[0] for name, eps in m.runs.items()})
    fig.tight_layout()
    return Figure(fig, "p01-trajectories",
                  f"The path of the random policy (left) and of the full-knowledge planner (right) on the first "
                  f"evaluation episode (seed {seeds[0]}); the dot is the start. Each title gives the episode's energy "
                  "efficiency and length.")


def reference_rows(m: SystemModel) -> dict[str, dict[str, float]]:
    """The two reference policies and the ceiling, one row each."""
    from .. import mean_ci
    rows = {}
    for name, eps in m.runs.items():
        s = mean_ci([e.episode_return for e in eps])
        rows[name] = {"energy efficiency (MB/J)": s["mean"], "± 95 % half-width (MB/J)": s["ci95"],
                      "share of the ceiling (%)": 100 * s["mean"] / np.mean(m.bounds),
                      "data collected (%)": 100 * np.mean([e.collected_fraction for e in eps]),
                      "slots used": np.mean([e.length for e in eps])}
    rows["efficiency ceiling"] = {"energy efficiency (MB/J)": float(np.mean(m.bounds)),
                                  "± 95 % half-width (MB/J)": mean_ci(m.bounds)["ci95"], "share of the ceiling (%)": 100.0,
                                  "data collected (%)": 100.0}
    return rows


def reference_table(m: SystemModel) -> Table:
    seeds = m.profile.evaluation.seeds
    return Table(reference_rows(m), index="policy",
                 fmt={"energy efficiency (MB/J)": "{:.3f}", "± 95 % half-width (MB/J)": "{:.3f}",
                      "share of the ceiling (%)": "{:.1f}", "data collected (%)": "{:.1f}", "slots used": "{:.1f}"},
                 caption=f"The two reference policies on the {len(seeds)} fixed evaluation episodes (seeds "
                         f"{seeds[0]}–{seeds[-1]}): mean and 95 % confidence interval over episodes, against the "
                         "efficiency ceiling.", name="p01-reference")


def table1_ceiling(m: SystemModel) -> dict[str, Any]:
    b = m.table1_bounds
    return {"mean": float(np.mean(b)), "min": float(np.min(b)), "max": float(np.max(b)), "per_episode": b,
            "seeds": list(m.profile.evaluation.seeds),
            "planner": {"mean": float(np.mean(m.table1_planner)), "per_episode": list(m.table1_planner)}}


def ceiling_text(m: SystemModel) -> Text:
    from ..sim.config import SystemConfig
    from ..sim.physics import min_power_speed
    from .audit import expected_ceiling
    paper_cfg, cfg = SystemConfig(), m.profile.system
    t, e = table1_ceiling(m), expected_ceiling()
    return Text(f"On the {len(t['seeds'])} evaluation episodes, the ceiling of Table I's system is **{t['mean']:.3f} "
                f"MB/J** on average ({t['min']:.3f} to {t['max']:.3f} per episode, with "
                f"$\\min_v P(v)$ = {min_power_speed(paper_cfg)[1]:.2f} W and $\\delta$ = {paper_cfg.slot_s:g} s)"
                + ("." if cfg == paper_cfg else "; this build's system differs from Table I, and its own ceiling is "
                   f"{np.mean(m.bounds):.3f} MB/J.")
                + f" Over {e['draws']:,} draws of Table I's data its expected ceiling is **{e['mean']:.3f} MB/J**, "
                  f"with a per-episode standard deviation of {e['sd']:.3f}: the claims page audits the paper's numbers "
                  "against this expected ceiling first, and against these episodes' ceilings second."
                + planner_words(t, e, cfg))


def planner_words(t: dict[str, Any], e: dict[str, Any], system=None) -> str:
    """The full-knowledge planner flown on Table I's system (``t``: :func:`table1_ceiling`) against the expected
    ceiling ``e``, the flight the claims page sets the paper's default point beside (review 11, B11-1); ``system``:
    this build's, which says whether that system is also the one it trains on (review 14, B14-12)."""
    from .audit import table_i_flight
    p = t.get("planner")
    if not p:
        return ""
    per = ", ".join(f"{v:.3f}" for v in p["per_episode"])
    return (f" The full-knowledge planner, flying {table_i_flight(system)} on the same "
            f"{len(p['per_episode'])} episodes, "
            f"reaches **{p['mean']:.3f} MB/J** ({per} per episode), {100 * p['mean'] / e['mean']:.1f} % of that "
            "expected ceiling: a flight that knows every device's data and position, which the claims page sets "
            "beside the paper's default point.")


def results(m: SystemModel) -> SystemModelResults:
    """What page 01 writes for the claims page and the tests."""
    from ..sim.physics import min_power_speed, propulsion_power
    cfg = m.profile.system
    v_star, p_star = min_power_speed(cfg)
    return SystemModelResults(
        hover_power_w=float(propulsion_power(0.0, cfg)), min_power={"speed": v_star, "power_w": p_star},
        coverage_radius_m=cfg.coverage_radius, allocator_check=m.check, lp_hungarian_max_gap=m.worst_gap,
        reference={("upper bound" if k == "efficiency ceiling" else k):  # the results file's key, kept
                   {"mean": v["energy efficiency (MB/J)"], "ci95": v["± 95 % half-width (MB/J)"]}
                   for k, v in reference_rows(m).items()},
        upper_bound=float(np.mean(m.bounds)), upper_bound_per_episode=m.bounds, table1_ceiling=table1_ceiling(m),
        eval_seeds=m.profile.evaluation.seeds)


def found_words(res: dict, system, untrained: dict[str, dict] | None = None) -> str:
    """Page 01's closing words beyond Remark 1's row, from its results (``res``, as a dict) at this
    build's ``system``: what the two reference policies bracket, and where the behaviour agents start
    before any update (``untrained``: page 02's :func:`~.behaviour_page.untrained_scores`), why this
    build's ceiling differs from Table I's, and what the LP route costs beside the Hungarian algorithm's
    same optimum."""
    from ..sim.config import SystemConfig
    from ..sim.physics import min_power_speed
    ref, bound, t1 = res.get("reference") or {}, res.get("upper_bound"), (res.get("table1_ceiling") or {}).get("mean")
    words = []
    if bound and "planner" in ref and "random" in ref:
        p, r = ref["planner"]["mean"], ref["random"]["mean"]
        words.append(f"The best efficiency any policy reaches on this build's system lies between the full-knowledge "
                     f"planner's {p:.3f} MB/J ({100 * p / bound:.1f} % of the ceiling) and the ceiling's {bound:.3f}; "
                     f"flying at random reaches {r:.3f} ({100 * r / bound:.1f} %)" + _untrained_clause(untrained, r, bound))
    paper = SystemConfig()
    if bound and t1 and system != paper:
        # the ceiling is all the data over one slot's least energy: it scales with N D_max / (delta min P)
        scale = lambda c: c.n_devices * c.d_max / (c.slot_s * min_power_speed(c)[1])  # noqa: E731
        words.append(f"Table I's ceiling on the same episodes, {t1:.3f} MB/J, is {t1 / bound:.1f} times this build's: "
                     f"the ceiling counts all the devices' data over one slot's least energy, so it scales with "
                     f"$N D_{{\\max}}$ (here $N$ = {system.n_devices}, $D_{{\\max}}$ = {system.d_max:g} MB; Table I: "
                     f"{paper.n_devices}, {paper.d_max:g} MB), which alone gives {scale(paper) / scale(system):.1f} "
                     "times; the rest is the draw of the devices' data.")
    lp = res.get("allocator_check") or {}
    if lp and res.get("lp_hungarian_max_gap") == 0:
        times = [v["lp_ms"] / v["hungarian_ms"] for v in lp.values()]
        words.append(f"With the same optimum on every instance, the LP route costs {min(times):.0f} to "
                     f"{max(times):.0f} times the Hungarian algorithm's time, so the environment finds Algorithm 1's "
                     "allocation with the Hungarian algorithm.")
    return " ".join(words)


def _untrained_clause(untrained: dict[str, dict] | None, random: float, bound: float) -> str:
    """The end of :func:`found_words`' first sentence: the random policy is not the floor of "has
    learned where to fly" where an agent before any update already scores above it (review 7, item 1)."""
    from ..pipeline.experiments import LABELS
    from .pages import doc_link
    if not untrained:
        return "."
    top = max(untrained, key=lambda a: untrained[a]["mean"])
    u = untrained[top]["mean"]
    link = doc_link("02_behaviour_policies", "the behaviour policies page")
    if u <= random:
        return (f"; the agents before any update reach less (the untrained {LABELS[top]} agent "
                f"{u:.3f}, {link}), so a learned method must beat the random policy to show that it has learned "
                "where to fly.")
    return (f"; the untrained {LABELS[top]} agent (step 0: its actor before any update) already reaches {u:.3f} "
            f"by the means ({100 * u / bound:.1f} % of the ceiling, on the same episodes; {link}), so beating the random policy "
            "does not show that a method has learned where to fly: passing the untrained agent comes closer.")

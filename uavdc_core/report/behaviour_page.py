"""Page 02's figures and tables of the offline datasets and of its methods."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

import numpy as np

from .views import Figure, Table, Text
from ..pipeline import experiments as ex

__all__ = ["datasets_figure", "dataset_stats", "datasets_table", "heading_shares", "heading_figure", "heading_table",
           "methods_figure", "methods_table", "random_words", "online_parts", "params_words", "collecting_checkpoints",
           "collecting_how", "collecting_clause", "collecting_text", "seed_datasets", "BEHAVIOUR_ORDER", "SECTOR",
           "learning_figure", "untrained_scores", "untrained_name", "untrained_rows", "untrained_words",
           "UNTRAINED_COLLECTOR", "untrained_collector_words", "untrained_seeds", "collector_gains",
           "collector_trained_words", "collector_match_words", "quality_premise_words"]


def datasets_figure(cfg, env, datasets: dict[str, Any]) -> Figure:
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    from .plotting import MB, style
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    axes = axes.ravel()
    for algo, d in datasets.items():
        colour = style(algo)["color"]
        axes[0].hist(d.returns, bins=20, alpha=0.6, color=colour, label=f"{algo.upper()} dataset")
        axes[1].hist(d.lengths, bins=20, alpha=0.6, color=colour, label=f"{algo.upper()} dataset")
    axes[0].set_xlabel(f"episode return ({MB}/J)")
    axes[1].set_xlabel("episode length (slots)")
    for ax in axes[:2]:
        ax.set_ylabel("episodes")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    axes[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    for ax, (algo, d) in zip(axes[2:], datasets.items()):
        xy = d.observations[:, :2] * [cfg.x_max, cfg.y_max]
        ax.hist2d(xy[:, 0], xy[:, 1], bins=25, range=[[0, cfg.x_max], [0, cfg.y_max]], cmap="magma", cmin=1)
        ax.scatter(env.device_xy[:, 0], env.device_xy[:, 1], s=4, color="tab:cyan")
        ax.set_title(f"{algo.upper()} dataset: UAV positions visited")
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.tight_layout()
    n_sac, n_td3 = datasets["sac"].n_episodes, datasets["td3"].n_episodes
    sizes = f"{n_sac} episodes each" if n_sac == n_td3 else f"SAC's {n_sac} episodes, TD3's {n_td3}"
    return Figure(fig, "p02-datasets",
                  f"The two offline datasets, SAC's and TD3's ({sizes}): the distribution of their episode returns "
                  "and lengths, and the UAV positions each visited (the brighter, the more often; devices in cyan).")


def dataset_stats(datasets: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {algo.upper(): {"episodes": d.n_episodes, "transitions": int(d.lengths.sum()),
                           "mean return (MB/J)": float(d.returns.mean()), "std (MB/J)": float(d.returns.std()),
                           "max return (MB/J)": float(d.returns.max()), "mean length (slots)": float(d.lengths.mean()),
                           "collection mode": d.metadata.get("collection_mode")}
            for algo, d in datasets.items()}


def datasets_table(stats: dict[str, dict[str, Any]]) -> Table:
    return Table(stats, index="dataset", fmt={"mean length (slots)": "{:.1f}"},
                 caption="The offline datasets: size, and the returns of their episodes.", name="p02-datasets")


def _heading_histogram(cfg, d) -> tuple[np.ndarray, np.ndarray]:
    from ..sim.env import action_to_control
    theta = np.array([action_to_control(a, cfg)[0] for a in d.actions[::5]])
    counts, edges = np.histogram(theta, bins=16, range=(0, 2 * np.pi))
    return counts / counts.sum(), edges


def heading_shares(cfg, datasets: dict[str, Any]) -> dict[str, dict[str, float]]:
    """How concentrated each dataset's headings are: the largest share of actions in one 45° sector."""
    out = {}
    for algo, d in datasets.items():
        share, _ = _heading_histogram(cfg, d)
        out[algo.upper()] = {"largest 45° sector (share of actions)": float(np.max(share[::2] + share[1::2])),
                             "uniform would be": 1 / 8}
    return out


def heading_figure(cfg, datasets: dict[str, Any]) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import style
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.2), subplot_kw={"projection": "polar"})
    for ax, (algo, d) in zip(axes, datasets.items()):
        share, edges = _heading_histogram(cfg, d)
        ax.bar(edges[:-1], share, width=edges[1] - edges[0], align="edge", alpha=0.7, color=style(algo)["color"])
        ax.plot(np.linspace(0, 2 * np.pi, 100), np.full(100, 1 / 16), "k--", lw=0.8)
        ax.set_yticklabels([])
        ax.set_title(f"{algo.upper()} dataset: heading of every fifth action")
    fig.tight_layout()
    return Figure(fig, "p02-heading",
                  "The heading $\\theta$ of every fifth action in each dataset, as shares of 16 sectors (east at 0°, "
                  "counter-clockwise; the radius is the share); the dashed circle is a uniform heading (1/16 per "
                  "sector).")


def heading_table(shares: dict[str, dict[str, float]]) -> Table:
    return Table(shares, index="dataset", name="p02-heading",
                 caption="How concentrated the headings are: the largest share of actions in one 45° sector, against "
                         "a uniform heading. A 45° sector is two adjacent sectors of {numref}`fig-p02-heading` merged "
                         "(east to 45°, 45° to 90°, …), so its share is the sum of their two bars.")


def learning_figure(prof, online: dict[str, list[dict]], ref: dict[str, Any]) -> Figure:
    """The paper's Fig. 6 (a): the agents' learning curves, beside the random policy and the planner on
    the same evaluation episodes, so that where an agent starts and ends between them can be seen."""
    import matplotlib.pyplot as plt

    from .pages import intervals
    from .plotting import REFERENCE_STYLE, plot_learning_curves
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for name, key in (("planner (full knowledge)", "planner"), ("random policy", "random")):
        ax.axhline(ref[key]["mean"], **{**REFERENCE_STYLE[key], "label": name})
    plot_learning_curves(ax, {a: online[a] for a in BEHAVIOUR_ORDER if a in online}, unit="environment steps")
    from ..learn.agents import BehaviourConfig
    starts = prof.section("behaviour", BehaviourConfig).learning_starts   # no update before it: the curve is flat
    later = sorted({x for a in online for r in online[a] for x in (r.get("curve") or {}).get("steps") or []
                    if 0 < x <= starts})
    before = (f"every point up to learning_starts = {starts:,} steps (step 0, {', '.join(f'{x:,}' for x in later)}: the "
              "flat first segment) is" if later else "the first point (step 0) is")
    return Figure(fig, "p02-behaviour",
                  "Learning performance of the behaviour policies (the paper's Fig. 6 (a)): energy efficiency on the "
                  f"evaluation episodes over environment steps; {before} each agent before any update. Dashed: the full-knowledge planner; dash-dotted: the random policy (both on the same "
                  f"episodes, their means over them). {intervals(prof, what='band', kind='range')}")


def methods_figure(prof, summary: dict[str, Any], ref: dict[str, Any]) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_method_bars
    ev = prof.evaluation
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    plot_method_bars(ax, summary, {"planner (full knowledge)": ref["planner"]["mean"],
                                   "efficiency ceiling": ref["upper_bound"]["mean"]})
    return Figure(fig, "p02-methods",
                  "Energy efficiency of the methods of this page on the evaluation episodes: bars are the mean over "
                  "training seeds, dots each seed's model, error bars the 95 % confidence interval over training seeds "
                  f"(clipped at zero); {len(ev.train_seeds)} training seeds, {ev.episodes} evaluation episodes, last "
                  "checkpoints. Dashed: the full-knowledge planner; dotted: the efficiency ceiling.")


def online_parts(prof) -> dict[str, dict[str, int]] | None:
    """What the records' parameter count of SAC and TD3 holds (every weight of the agent's networks):
    {algo: {"trained": actor and twin critics, "targets": their frozen target copies}}, counted on the
    profile's networks built afresh; None for the SB3 backend (its policy holds targets as well)."""
    from ..learn.agents import BehaviourConfig
    from ..learn.online_rl import AgentNetworks
    from ..sim.evaluation import make_env
    cfg = prof.section("behaviour", BehaviourConfig)
    if cfg.backend == "sb3":
        return None
    env = make_env(prof.system, layout_seed=prof.evaluation.layout_seed)
    obs, act = env.observation_space.shape[0], env.action_space.shape[0]
    out = {}
    for algo in ex.ONLINE:
        net = AgentNetworks(algo, obs, act, tuple(cfg.net_arch), cfg.features_of(algo))
        trained = sum(p.numel() for p in net.parameters() if p.requires_grad)
        out[algo] = {"trained": int(trained), "targets": int(sum(p.numel() for p in net.parameters()) - trained)}
    return out


def params_words(prof, summary: dict[str, Any]) -> str:
    """What SAC's and TD3's parameter counts include, computed (:func:`online_parts`): their frozen
    target copies, which no gradient trains and which the offline methods' counts leave out."""
    parts = online_parts(prof)
    if parts is None:
        return ("SAC's and TD3's counts are every weight of the SB3 policy, their frozen target copies included, which "
                "no gradient trains; the offline methods' counts leave their target copies out.")
    bits = [f"{ex.LABELS[a]} {summary[a]['n_trainable']:,} = {p['trained']:,} trained (actor and twin critics) + "
            f"{p['targets']:,} in frozen target copies" + ("" if p["trained"] + p["targets"] == summary[a]["n_trainable"]
                                                           else " (the record counts otherwise)")
            for a, p in parts.items() if a in summary]
    return ("SAC's and TD3's counts are every weight of the agent's networks, their frozen target copies included, "
            "which no gradient trains: " + "; ".join(bits) + ". The offline methods' counts leave their target "
            "copies out.")


def methods_table(prof, summary: dict[str, Any], ref: dict[str, Any], untrained: dict[str, dict] | None = None) -> Table:
    """Every method of page 02 beside the references: the agents before any update (``untrained``,
    :func:`untrained_scores`), the random policy, the planner and the ceiling."""
    bound, episodes = ref["upper_bound"]["mean"], prof.evaluation.episodes
    rows = {ex.LABELS[m]: {"energy efficiency (MB/J)": s["mean"], "± 95 % half-width (MB/J)": s["ci95"], "seeds": s["n"],
                           "share of the ceiling (%)": 100 * s["mean"] / bound, "train time (s)": s["wall_s"],
                           "parameters": s["n_trainable"]}
            for m, s in summary.items()}
    rows |= untrained_rows(untrained or {}, bound)
    for name in ("random", "planner"):
        rows[name] = {"energy efficiency (MB/J)": ref[name]["mean"], "± 95 % half-width (MB/J)": ref[name]["ci95"],
                      "seeds": f"{episodes} episodes", "share of the ceiling (%)": 100 * ref[name]["mean"] / bound}
    rows["efficiency ceiling"] = {"energy efficiency (MB/J)": bound, "± 95 % half-width (MB/J)": ref["upper_bound"]["ci95"],
                                  "seeds": f"{episodes} episodes", "share of the ceiling (%)": 100.0}
    before = (" The untrained rows are each agent before any update (step 0 of {numref}`fig-p02-behaviour`), over "
              "training seeds: the floor a learned method must pass to show that it has learned where to fly."
              if untrained else "")
    return Table(rows, index="method",
                 fmt={"share of the ceiling (%)": "{:.1f}", "train time (s)": "{:.1f}", "parameters": "{:,}"},
                 caption="Every method of this page on the same evaluation episodes; the intervals of the learned "
                         "methods are over training seeds, those of the random policy and the planner over evaluation "
                         f"episodes.{before} {params_words(prof, summary)}", name="p02-methods")


# -- the agents before any update: the floor of "has learned where to fly" (review 7, item 1) -------------
def untrained_scores(curves: dict[str, list[dict]]) -> dict[str, dict]:
    """Each behaviour agent before any update: step 0 of its learning curve on the evaluation episodes
    (``curves``: {method: [each seed's curve]}, as page 02's results hold them), its mean and interval
    over training seeds; only agents whose every curve starts at step 0 (the offline methods' start later)."""
    from ..sim.evaluation import mean_ci
    return {a: mean_ci([c["returns"][0] for c in curves[a]]) for a in ex.ONLINE
            if curves.get(a) and all((c.get("steps") or [None])[0] == 0 for c in curves[a])}


def untrained_name(algo: str, article: str = "the ") -> str:
    """``algo`` at step 0, its actor before any update: "the untrained SAC agent", one name (review 22, B22-4)."""
    return f"{article}untrained {ex.LABELS[algo]} agent"


def untrained_rows(untrained: dict[str, dict], bound: float, key: str = "energy efficiency (MB/J)") -> dict[str, dict]:
    """The rows of :func:`untrained_scores` in a methods table whose efficiency column is ``key``."""
    return {untrained_name(a, "") + " (step 0)": {key: u["mean"], "± 95 % half-width (MB/J)": u["ci95"], "seeds": u["n"],
                                 "share of the ceiling (%)": 100 * u["mean"] / bound} for a, u in untrained.items()}


def _episodes_words(u: dict, random: dict) -> str:
    """Where an agent's interval overlaps the random policy's, what does separate them: every seed's mean
    above every random episode's return ("", where the intervals are disjoint or the episodes unknown)."""
    from .verdicts import overlap
    eps, vals = random.get("values") or [], u.get("values") or []
    if not (eps and vals) or not overlap(u, random):
        return ""
    if min(vals) > max(eps):
        return f" (intervals overlapping; each seed's mean above every one of random's {len(eps)} episodes)"
    return " (intervals overlapping: not shown above it)"


def untrained_words(methods: dict[str, dict], untrained: dict[str, dict], random: dict) -> str:
    """Page 02's closing words on the floor of "has learned where to fly": the agents before any update against the
    random policy (:func:`untrained_scores`), which methods pass the higher of them by the means, and where each agent's
    last checkpoint ends below its own untrained start, seed by seed beside the paired change (review 16, B16-1)."""
    from .pages import fmt_ci
    from .rules import and_list, seed_sides
    from .verdicts import EQUAL_MARGIN
    if not untrained:
        return ""
    per = lambda u: ", ".join(f"{v:.3f}" for v in u.get("values") or [])  # noqa: E731
    rnd, top = random["mean"], max(untrained, key=lambda a: untrained[a]["mean"])
    # by the means only: the intervals overlap random's, which the rows above read as "not shown" (review 8, B-8)
    # a mean within ±5 % of random's is no mean above it (review 11, B11-2), nor "level" (review 15, B15-3)
    from .study_pages import CLOSE, MEAN_SIDE, mean_side
    side = lambda x: {1: "above", -1: "below", 0: f"{MEAN_SIDE[0]} ({CLOSE}) to"}[  # noqa: E731
        mean_side(100 * (x / rnd - 1)) if rnd > 0 else 0]
    at = "; ".join(f"{ex.LABELS[a]} {fmt_ci(u)} (per seed {per(u)}), by the means {side(u['mean'])} the random "
                   f"policy's {rnd:.3f}" + _episodes_words(u, random) for a, u in untrained.items())
    passed = [ex.LABELS[m] for m, x in methods.items()
              if untrained[top]["mean"] > 0 and mean_side(100 * (x["mean"] / untrained[top]["mean"] - 1)) == 1]
    words = [f"Before any update (step 0 of {{numref}}`fig-p02-behaviour`, the same evaluation episodes, by the means "
             f"over training seeds): {at}."]
    if side(untrained[top]["mean"]) == "above":
        words.append("Beating the random policy therefore does not show that a method has learned where to fly: an "
                     f"untrained agent already lies above it by the means. By the means, above {untrained_name(top)}'s "
                     f"{untrained[top]['mean']:.3f} (beyond +{100 * EQUAL_MARGIN:g} %): {', '.join(passed) or 'none'}.")
    from .paired_reading import paired_beside, paired_groups, paired_intervals
    ends, pairs = {}, {}
    for a, u in untrained.items():   # a seed counts below its start only beyond the margin (rules.seed_sides)
        sides, last = seed_sides(methods.get(a) or {}, u), (methods.get(a) or {}).get("values") or []
        if below := [f"{x:.3f} → {y:.3f}" for x, y, side in zip(u["values"], last, sides) if side == -1]:
            on = "every seed" if len(below) == len(sides) else f"{len(below)} of the {len(sides)} seeds"
            ends[ex.LABELS[a]], pairs[ex.LABELS[a]] = f"{ex.LABELS[a]} on {on} ({', '.join(below)})", (methods[a], u)
    for o, ks in paired_groups(pairs).items():   # "lowers" only where the paired change lies below too (review 16, B16-1)
        words.append(("Training lowers an agent" if o == -1 else "An agent's last checkpoint lies") + " below its own "
                     f"untrained start (step 0 → last checkpoint, beyond the ±{100 * EQUAL_MARGIN:g} % margin): "
                     + and_list([ends[k] for k in ks]) + paired_beside(o, -1, paired_intervals(pairs, ks))
                     + ("." if o == -1 else f": that training lowers {'it' if len(ks) == 1 else 'them'} is not shown."))
    return " ".join(words)


def random_words(methods: dict[str, dict], random: dict) -> str:
    """The page's methods against the random policy: first by the means, then as the claims page
    reads them (disjoint 95 % intervals, :func:`~.verdicts.compare`), so that neither list reads as
    shown where only the means put it there."""
    from .pages import fmt_ci
    from .plotting import label
    from .rules import signed
    from .study_pages import CLOSE, MEAN_SIDE, mean_side
    from .verdicts import EQUAL_MARGIN, compare

    rnd = random["mean"]
    # each mean's gain over random's read by the ±5 % margin of every per-seed count (review 11, B11-2)
    gain = {m: 100 * (x["mean"] / rnd - 1) if rnd > 0 else float("nan") for m, x in methods.items()}
    means = {o: ", ".join(f"{label(m)} {fmt_ci(x)}" + (f" ({signed(gain[m])})" if o == 0 else "")
                          for m, x in methods.items() if mean_side(gain[m]) == o) or "none" for o in (1, 0, -1)}
    side = {m: compare(x, random) for m, x in methods.items()}
    named = {o: ", ".join(label(m) for m, s in side.items() if s == o) or "none" for o in (1, -1, 0)}
    verb = lambda o: "is" if "," not in named[o] else "are"  # noqa: E731
    shown = [f"{named[o]} {verb(o)} shown to fly {w}" for o, w in ((1, "better than at random"), (-1, "worse than at random"))
             if named[o] != "none"]
    return (f"On this page's evaluation episodes (MB/J), by the means alone, {MEAN_SIDE[1]} than the random policy's {rnd:.3f} "
            f"(beyond +{100 * EQUAL_MARGIN:g} %): {means[1]}; {MEAN_SIDE[0]} to it ({CLOSE}): {means[0]}; {MEAN_SIDE[-1]} "
            f"(beyond −{100 * EQUAL_MARGIN:g} %): {means[-1]}. By the intervals, as the claims page reads a method against "
            f"the random policy (disjoint 95 % intervals; the random policy's, {fmt_ci(random)}, is over evaluation "
            f"episodes): above it: {named[1]}; below it: {named[-1]}; overlapping it: {named[0]}. "
            + (f"At this profile's budget {' and '.join(shown)}." if shown else
               "At this profile's budget no method of this page is shown to fly better than at random, nor worse."))


# -- what collected the datasets, every training seed's ------------------------------------------------
def collecting_checkpoints(prof) -> dict[str, dict[str, Any]] | None:
    """Per agent, the checkpoint that collected each training seed's dataset
    (:func:`~uavdc_core.pipeline.datasets.collect_dataset` asks for ``checkpoint="selected"``): its env
    steps of the run's, its validation return, its returns on the evaluation episodes (MB/J, stored by
    the agent's cache entry when it was trained) and their mean and interval over seeds; whether it was
    chosen on validation (``keep_best``) or is the last. Read from the cache, nothing trained; None
    where an agent's entry is missing."""
    from .. import cache
    from ..learn.agents import behaviour_key, load_behaviour
    from ..sim.evaluation import mean_ci

    out = {}
    for algo in ex.ONLINE:
        seeds = []
        for seed in prof.evaluation.train_seeds:
            entry = cache.lookup_key(behaviour_key(prof, algo, seed))
            if entry is None:
                return None
            agent = load_behaviour(entry, "selected")
            steps, val = np.asarray(agent.curve["steps"]), np.asarray(agent.curve.get("val_return", []), float)
            at, zero = np.flatnonzero(steps == agent.selected_steps), np.flatnonzero(steps == 0)
            # step 0 on the same evaluation episodes: whether the collector is shown trained (collector_gains)
            start = np.asarray(agent.curve.get("mean_return", []), float)
            seeds.append({"seed": int(seed), "steps": int(agent.selected_steps), "of_steps": int(steps[-1]),
                          "validation": float(val[at[0]]) if at.size and val.size and np.isfinite(val[at[0]]) else None,
                          "validation_episodes": int(agent.config.val_episodes),
                          "efficiency": agent.final_efficiency, "keep_best": bool(agent.config.keep_best),
                          "untrained": float(start[zero[0]]) if zero.size and start.size > zero[0] else None})
        out[algo] = {"per_seed": seeds, **mean_ci([x["efficiency"] for x in seeds])}
    return out


def collecting_how(collecting: dict[str, Any], algo: str, note: bool = True) -> str:
    """How ``algo``'s collecting checkpoints were chosen: "best on 5 validation episodes of its seed:
    steps 400, 400 of 600", or "the last ones: keep_best is off"; ``note=False`` leaves out what step 0
    means, for a sentence that says it next (:func:`untrained_collector_words`: once, not twice)."""
    c = collecting[algo]["per_seed"]
    steps, total = ", ".join(str(x["steps"]) for x in c), ", ".join(sorted({str(x["of_steps"]) for x in c}))
    # step 0 is the policy before any training: a reader would not guess that it collected data
    untrained = (f"; step 0 is its actor before any update, so {UNTRAINED_COLLECTOR[algo]} flew its data"
                 if note and any(x["steps"] == 0 for x in c) else "")
    return (f"best on {c[0]['validation_episodes']} validation episodes of its seed: steps {steps} of {total}{untrained}"
            if all(x["keep_best"] for x in c) else "the last ones: keep_best is off")


def collecting_clause(collecting: dict[str, Any], algo: str, note: bool = True) -> str:
    """What collected ``algo``'s datasets, as a clause for a sentence or a claim row: "the checkpoints
    that collected the datasets (best on 5 validation episodes of its seed: steps 400, 400 of 600)
    0.323 ± 0.017" (``note``: :func:`collecting_how`'s)."""
    from .pages import fmt_ci
    return (f"the checkpoints that collected the datasets ({collecting_how(collecting, algo, note)}) "
            f"{fmt_ci(collecting[algo])}")


def collecting_text(collecting: dict[str, Any] | None, last: dict[str, dict], curves: dict | None = None) -> Text:
    """Page 02 §2.2's computed sentence: which checkpoint of each agent collected its datasets, against
    the last checkpoint that the page's tables and figures score (``last``: their summaries), and against
    each seed's step 0 (:func:`collector_trained_words`; ``curves``, page 02's, where the record lacks it)."""
    from .pages import fmt_ci

    if collecting is None:
        return Text("The cache holds no entry of a behaviour agent of this profile, so which checkpoint collected the "
                    "datasets is not shown here.")
    chosen = all(x["keep_best"] for c in collecting.values() for x in c["per_seed"])
    lead = ("The datasets are not collected by the checkpoints this page scores: each agent collects with the curve "
            "point that scored best on validation episodes of its own training seed (`keep_best`), while every table "
            "and figure here, and every later page's SAC and TD3, shows the last checkpoint." if chosen else
            "Each agent collects its datasets with its last checkpoint (`keep_best` is off), the one this page scores.")
    # an agent whose step 0 collected is said so once, by the closing sentence (review 9, B9-9)
    unt = {a: untrained_collector_words(collecting, a) for a in BEHAVIOUR_ORDER if a in collecting}
    per = "; ".join(f"{ex.LABELS[a]}: {collecting_clause(collecting, a, note=not unt[a])}, the last checkpoints "
                    f"{fmt_ci(last[a])}" for a in BEHAVIOUR_ORDER if a in collecting and a in last)
    # a collector that some update shaped may still fly level with step 0 (review 10, B10-1): said per seed
    unt = " ".join(f"{w}." for w in [*unt.values(), *(collector_trained_words(collecting, a, (curves or {}).get(a))
                                                       for a in BEHAVIOUR_ORDER if a in collecting)] if w)
    return Text(f"{lead} On the evaluation episodes (MB/J), {per}." + (f" {unt}" if unt else ""))


UNTRAINED_COLLECTOR = {"td3": "the untrained TD3 agent (+ exploration noise)", "sac": "the untrained SAC agent (its actions sampled)"}
"""What flies a dataset that step 0 collected, per agent (TD3 adds Gaussian noise, SAC samples its policy)."""


def untrained_seeds(collecting: dict | None) -> list[int]:
    """The training seeds whose datasets an agent's step-0 checkpoint collected: its actor before any
    update (``collecting``: one agent's record, as :func:`collecting_checkpoints` gives it)."""
    return [x["seed"] for x in (collecting or {}).get("per_seed", []) if x["steps"] == 0]


def untrained_collector_words(collecting: dict[str, Any] | None, algo: str = "td3") -> str:
    """Where step 0 collected some seed's ``algo`` datasets, which seeds and what that means beside the
    paper, whose TD3 data come from a trained agent (Section V-B: "we employ a trained TD3 agent"):
    "On every seed (2 of 2) no update had shaped the TD3 actor that flew the TD3 datasets ..."; ""
    where every seed's collector was trained (or nothing is known)."""
    from .rules import and_list
    seeds = list(map(str, untrained_seeds((collecting or {}).get(algo))))
    if not seeds:
        return ""
    n = len(collecting[algo]["per_seed"])
    on = "every seed" if len(seeds) == n else f"seed{'s' * (len(seeds) > 1)} {and_list(seeds)}"
    name = ex.LABELS[algo]
    return (f"On {on} ({len(seeds)} of {n}) no update had shaped the {name} actor that flew the {name} datasets (its "
            f"step 0 scored best on validation), where the paper's {name} data come from a trained {name} agent")


def collector_gains(collecting: dict | None, curves: list[dict] | None = None) -> list[tuple[int, int, float, int]]:
    """Each training seed's collecting checkpoint of one agent (``collecting``: its record, as
    :func:`collecting_checkpoints` gives it) against that seed's step 0 of the same agent's learning curve, on the
    same evaluation episodes (the record's ``untrained``, else ``curves``: that agent's curves as page 02's results
    hold them, in seed order): (seed, its steps, its own gain in %, its side by the one per-seed rule,
    :func:`~.rules.seed_sides`); [] where some seed's score or step 0 is unknown (review 10, B10-1)."""
    from .rules import own_gains, seed_sides
    per, curves = (collecting or {}).get("per_seed") or [], curves or []

    def start(i: int, x: dict) -> float | None:
        if x.get("untrained") is not None:
            return x["untrained"]
        c = curves[i] if i < len(curves) else {}
        return c["returns"][0] if (c.get("steps") or [None])[0] == 0 else None

    a = {"values": [x.get("efficiency") for x in per]}
    b = {"values": [start(i, x) for i, x in enumerate(per)]}
    if not per or None in a["values"] or None in b["values"]:
        return []
    sides, gains = seed_sides(a, b), own_gains(a, b)
    return [(x["seed"], x["steps"], g, s) for x, g, s in zip(per, gains, sides)] if len(gains) == len(sides) else []


def collector_trained_words(collecting: dict[str, Any] | None, algo: str, curves: list[dict] | None = None) -> str:
    """Where some update shaped ``algo``'s collecting checkpoints (steps > 0; step 0 is said by
    :func:`untrained_collector_words`), each seed's against that seed's untrained actor (:func:`collector_gains`):
    "... lie above it on seed 0 (step 400: +9.6 %) and level with it on seed 1 (step 400: +1.2 %, inside ±5 %):
    so on seed 1 (1 of 2) the SAC datasets' collector is not shown trained"; "" where nothing is known."""
    from .rules import and_list, signed
    from .verdicts import EQUAL_MARGIN
    rows = [r for r in collector_gains((collecting or {}).get(algo), curves) if r[1] > 0]
    if not rows:
        return ""
    name, m, n = ex.LABELS[algo], f"±{100 * EQUAL_MARGIN:g} %", len(collecting[algo]["per_seed"])
    side = {1: "above it", 0: "level with it", -1: "below it"}
    parts = [f"{side[s]} on seed {seed} (step {st}: {signed(g)}{f', inside {m}' if s == 0 else ''})"   # B16-3
             for seed, st, g, s in rows]
    weak = [str(seed) for seed, _, _, s in rows if s <= 0]
    return (f"Against {untrained_name(algo)} (each seed's step 0 of the same learning curve, on the same evaluation "
            f"episodes), the {name} checkpoints that collected the datasets lie {and_list(parts)}"
            + (f": so on seed{'s' * (len(weak) > 1)} {and_list(weak)} ({len(weak)} of {n}) the {name} datasets' "
               f"collector is not shown trained, by the {m} rule" if weak else f", each seed beyond {m}"))


BEHAVIOUR_ORDER = ("sac", "td3")
"""The paper's order of the behaviour agents: SAC collects the main datasets, TD3 the weaker (Fig. 6 (a))."""
SECTOR = "largest 45° sector (share of actions)"
"""The heading statistic of :func:`heading_shares`, as every seed's dataset records it."""


def seed_datasets(prof) -> dict[str, dict[str, dict[str, float]]]:
    """Every training seed's SAC and TD3 dataset ({algo: {seed: ...}}): the mean and spread of its episodes'
    returns (MB/J) and its largest heading share (:data:`SECTOR`); the page's table and figures show seed
    0's, the closing section compares them all (review 6, item 7). Each is collected where the cache lacks
    it (the agents are the page's own): what the page reports must not depend on which other pages ran."""
    from ..pipeline.experiments import full_dataset

    out: dict[str, dict[str, dict[str, float]]] = {}
    for algo in ex.ONLINE:
        for seed in prof.evaluation.train_seeds:
            d = full_dataset(prof, algo, seed)
            out.setdefault(algo, {})[str(seed)] = {
                "mean return (MB/J)": float(d.returns.mean()), "std (MB/J)": float(d.returns.std()),
                SECTOR: heading_shares(prof.system, {algo: d})[algo.upper()][SECTOR]}
    return out


def collector_match_words(dt: dict | None, collector: dict) -> str:
    """DT trained on the TD3 data (``dt``) against the checkpoint that flew them (``collector``, page 02's
    score of it on the same evaluation episodes), paired by training seed: Theorem 1's "DT ≈ its behaviour
    policy", said met only where the claims' test of equality holds (:func:`~.verdicts.paired_equal`), else what it
    and the seeds show (review 15, B15-2: "reproduces" was said of DT above it on every seed); "" without per-seed values."""
    from .claim_words import comparison_words
    from .rules import paired_difference, sides_words
    from .verdicts import HELD, paired_equal
    if not dt or len(dt.get("values") or []) < 2 or len(collector.get("values") or []) != len(dt["values"]):
        return ""
    (held, note), seeds = paired_equal(paired_difference(dt, collector), collector["mean"], "the collector's mean"), \
        sides_words(dt, collector)
    tail = ("Imitating a near-constant action plus noise reproduces that collector (" + note + ": Theorem 1's “DT ≈ "
            "its behaviour policy”, seen on the TD3 data), so DT's score on these data may reflect a collector easy "
            "to imitate, not better data." if held == HELD else
            f"Theorem 1's “DT ≈ its behaviour policy” is not shown on the TD3 data: {note}"
            + (f"; seed by seed, DT against that collector: {seeds}" if seeds else "") + ".")
    return (f"What DT learns from them: trained on the TD3 data it scores {dt['mean']:.3f} MB/J against that "
            f"collector's {collector['mean']:.3f} on the same evaluation episodes ("
            + comparison_words(dt, collector, "DT − the collector") + "). " + tail)


def quality_premise_words(r02: dict) -> str:
    """Whether the dataset-quality claim's premise (the TD3 datasets the weaker, flown by a trained TD3
    agent, as the paper's) holds at this build, from page 02's datasets and collecting checkpoints."""
    from .rules import and_list
    from .verdicts import EQUAL_MARGIN
    data, col = r02.get("seed_datasets") or {}, r02.get("collecting") or {}
    ret = {a: {s: d["mean return (MB/J)"] for s, d in (data.get(a) or {}).items()} for a in ("sac", "td3")}
    seeds = [s for s in ret["sac"] if s in ret["td3"]]
    if not seeds or not col.get("td3"):
        return ""
    weaker = [s for s in seeds if ret["td3"][s] < ret["sac"][s]]
    untrained = list(map(str, untrained_seeds(col["td3"])))
    # a trained checkpoint level with step 0 is no trained agent either (review 10, B10-1)
    level = [str(x[0]) for x in collector_gains(col["td3"], (r02.get("curves") or {}).get("td3")) if x[1] > 0 and x[3] <= 0]
    n = len(seeds)
    fails = bool(untrained or level) or sum(ret["td3"][s] for s in seeds) >= sum(ret["sac"][s] for s in seeds)
    return (f"The dataset-quality claim's premise, weaker TD3 data from a trained TD3 agent (the paper's), "
            f"{'fails' if fails else 'holds'} here: the TD3 datasets are the weaker by their mean return on "
            + (f"seed{'s' * (len(weaker) > 1)} {and_list(weaker)} ({len(weaker)} of {n})" if weaker else f"no seed (of {n})")
            + (f", and on seed{'s' * (len(untrained) > 1)} {and_list(untrained)} ({len(untrained)} of {n}) the "
               "untrained TD3 agent flew them" if untrained else "")
            + (f", and on seed{'s' * (len(level) > 1)} {and_list(level)} ({len(level)} of {n}) their collector "
               f"is not shown above the untrained TD3 agent (its step 0, by the ±{100 * EQUAL_MARGIN:g} % rule)" if level else "")
            + ("." if untrained or level else ", each flown by a trained TD3 checkpoint."))

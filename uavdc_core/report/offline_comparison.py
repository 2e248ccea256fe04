"""Page 03's tables, figures and sentences, each from the page's one measurement
(:func:`uavdc_core.pipeline.comparison.main_comparison`), and the results it writes
(:func:`results`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

from . import claim_words, pages, paper
from .backbone_pages import backbone_once_words
from .results import OfflineComparisonResults
from .views import Figure, Printed, Shown, Table, Text
from .critic_trust_page import learned_words, spread_words, trust_table, trust_text  # noqa: F401  (page 03 shows them)
from .policy_actions import COMPONENTS, actions_table, actions_words, entropy_words  # noqa: F401  (page 03 shows them)
from .q_guided_page import q_guided_table  # noqa: F401  (page 03 shows it)
from .greedy_seeds import greedy_seed_words, greedy_side, near_conclusion, near_data_words
from ..pipeline.critic_trust import choice
from ..pipeline import experiments as ex
from ..pipeline.comparison import MainComparison

__all__ = ["PAPER", "shown_paper", "dt_config", "backbone_text", "learning_figure", "methods_figure", "methods_table",
           "same_means_text", "params_table", "budget_table", "check_power_table", "averaging_table", "sac_n_figure",
           "actions_table", "sac_n_text",
           "critics_figure", "critic_table", "paired_table", "critic_effect_text", "tuning_tables",
           "q_guided_table", "dt_table", "verdict_text", "results", "GREEDY_BASE_WORDS", "greedy_figure", "greedy_table",
           "greedy_text", "trust_table", "trust_text", "pull_ratio", "late_pull_ratio"]

PAPER = {"llm_crdt": paper.LLM_CRDT_DEFAULT}
"""The paper's Table II, r = 16: its only number for the default setting."""


def shown_paper(c: MainComparison) -> dict[str, float]:
    """The paper's number beside ours only on the paper's system."""
    return PAPER if pages.is_table_i(c.profile.system) else {}


def dt_config(c: MainComparison):
    from ..learn.crdt import DTConfig
    return c.profile.section("dt", DTConfig)


def backbone_text(c: MainComparison) -> Text:
    dtcfg = dt_config(c)
    return Text(
        f"**Backbone used for the numbers on this page:** {pages.describe_backbone(c.backbone)}. "
        f"The regularisation weight is used in its **{dtcfg.lam_mode}** form with λ = {dtcfg.lam:g}: "
        + ("the Q term is divided by the detached mean |Q| of the batch (as TD3+BC and QT do), so λ keeps one "
           "meaning whatever the scale of the rewards — with slot rewards of order 1e-3 MB/J the paper's literal "
           "term with λ = 1 would be negligible against the action loss." if dtcfg.lam_mode == "normalised"
           else "−λ times the mean of Q over the batch and the window, beside L_DT averaged the same way: the ratio "
                "of the paper's two sums over the window (eq. 25).")
        + " The other settings of the DT family are in {numref}`tbl-p03-dt`.")


def learning_figure(c: MainComparison) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import legend_outside, plot_learning_curves, plot_log
    offline = {m: c.records[m] for m in ex.BASELINES[::-1] + ex.DT_FAMILY}
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    plot_log(a, offline, "losses/action_mse", "action prediction error", logy=True, x="fraction", legend=False)
    plot_learning_curves(b, offline, x="fraction", legend=False)
    a.set_title("(a) action prediction error", loc="left")
    b.set_title("(b) evaluation episode reward", loc="left")
    fig.tight_layout()
    legend_outside(a, where="below", ncol=6)
    return Figure(fig, "p03-learning",
                  "Comparison of learning performance for offline RL approaches (the paper's Fig. 4): (a) the action-prediction "
                  "error on training batches (log scale, smoothed), (b) the energy efficiency on the evaluation episodes, against "
                  f"the fraction of each method's training budget ({pages.steps_words(c.profile, offline)}). {pages.intervals(c.profile, what='band', kind='range')}")


def methods_figure(c: MainComparison) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_method_bars
    ev, shown = c.profile.evaluation, shown_paper(c)
    fig, ax = plt.subplots(figsize=(7, 4))
    plot_method_bars(ax, c.summary, {"planner (full knowledge)": c.reference["planner"]["mean"],
                                     "efficiency ceiling": c.upper_bound}, shown)
    return Figure(fig, "p03-methods",
                  "Energy efficiency of the eight methods on the evaluation episodes: bars are the mean over "
                  f"{len(ev.train_seeds)} training seeds, dots each seed's model, error bars the 95 % confidence interval "
                  f"over training seeds (clipped at zero), {ev.episodes} evaluation episodes, last checkpoints. Dashed: "
                  "the full-knowledge planner; dotted: the efficiency ceiling"
                  + ("; hollow diamond: the paper's LLM-CRDT (Table II, r = 16)." if shown else "."))


def methods_table(c: MainComparison) -> Table:
    from .behaviour_page import untrained_rows, untrained_scores
    shown, bound, ev, planner, data = shown_paper(c), c.upper_bound, c.profile.evaluation, c.reference["planner"], c.behaviour
    versus = lambda m, s: ({"the paper (MB/J)": shown.get(m), "ours − the paper": s["mean"] - shown[m] if m in shown  # noqa: E731
                            else None} if shown else {})
    rows = {ex.LABELS[m]: {"ours (MB/J)": s["mean"], "± 95 % half-width (MB/J)": s["ci95"], **versus(m, s), "seeds": s["n"],
                           "share of the ceiling (%)": 100 * s["mean"] / bound, "train time (s)": s["wall_s"]}
            for m, s in c.summary.items()}
    # the floor of "has learned where to fly" is the agents before any update, not the random policy (review 7)
    records = getattr(c, "records", None) or {}   # a comparison read back without its records has no curves
    rows |= untrained_rows(untrained_scores({m: [r["curve"] for r in records[m]] for m in ex.ONLINE if m in records}),
                           bound, key="ours (MB/J)")
    for name, ref in (("random", c.reference.get("random")), ("planner (full knowledge)", planner)):
        if ref is None:
            continue
        rows[name] = {"ours (MB/J)": ref["mean"], "± 95 % half-width (MB/J)": ref["ci95"], "seeds": f"{ev.episodes} episodes",
                      "share of the ceiling (%)": 100 * ref["mean"] / bound}
    rows["SAC datasets (behaviour)"] = {"ours (MB/J)": data["mean"], "± 95 % half-width (MB/J)": data["ci95"], "seeds": data["n"],
                                        "share of the ceiling (%)": 100 * data["mean"] / bound}
    rows["efficiency ceiling"] = {"ours (MB/J)": bound, "± 95 % half-width (MB/J)": c.reference["upper_bound"]["ci95"],
                                  "seeds": f"{ev.episodes} episodes", "share of the ceiling (%)": 100.0}
    return Table(rows, index="method", fmt={"the paper (MB/J)": "{:.4f}", "ours − the paper": "{:+.3f}",
                                            "share of the ceiling (%)": "{:.1f}", "train time (s)": "{:.1f}"},
                 caption="The eight methods, the agents before any update (step 0 of their learning curves), the "
                         "random policy, the planner, the SAC datasets' own episodes and the ceiling: "
                         + ("ours beside the paper's where it states one" if shown else
                            "ours alone: the paper measured Table I's system, and these were measured at "
                            f"{pages.system_words(c.profile.system)}")
                         + "; intervals over training seeds (the datasets: the mean return of each seed's dataset; "
                         "the random policy and the planner: over evaluation episodes). " + train_time_words(c), name="p03-methods")


def train_time_words(c: MainComparison) -> str:
    """What the train-time column holds, by the ``dt`` section and :func:`~.learn.crdt.training.train_dt`, the results
    holding no split of it (review 16, B16-8: LLM-CRDT's 17.1 s against LLM-DT's 0.4 s at the same steps, no word why)."""
    d = dt_config(c)
    return (f"Train time (s): a model's wall-clock seconds, mean over training seeds; for the DT family from building it "
            f"to its last step, its learning-curve evaluations left out{backbone_once_words(d.backbone)}, "
            + ("each graph compiled on its first call, cached for later jobs (dt.compile)" if d.compile else
               "nothing compiled (dt.compile off)") + f". Beyond LLM-DT's {d.steps} steps, LLM-CRDT's holds"
            + (f" its critics' warm-up before the first step (dt.critic_warmup: {d.critic_warmup}) and," if d.critic_warmup else "")
            + f" at each step the target DT's pass, the update of its {d.n_critics} critics (dt.critic_updates: {d.critic_updates})"
            + (f" with their conservative penalty ({d.cql_samples} drawn actions a row)" if d.critic_cql > 0 else "")
            + ", the critic term's pass through a critic and the soft update of the target critics and the target DT. "
            # a one-off cost lands in whichever row trained first in its process (review 27, B27-2: 17.1 s against the
            # same job's 0.5-1.2 s at the study points)
            "A model trained first in its process also holds that process's one-off costs, such as the backbone's "
            "conversion or first check, so a gap between two rows can be one-off, not per step.")


def same_means_text(c: MainComparison) -> Text | None:
    """Two methods of :func:`methods_table` whose means print alike by chance, said as chance
    (:func:`~.pages.same_means`); None where there are none."""
    words = pages.same_means_words(c.summary)
    return Text(words) if words else None


def params_table(c: MainComparison) -> Table:
    from .behaviour_page import online_parts, params_words
    parts = online_parts(c.profile) or {}
    # SAC's and TD3's records count their frozen target copies, which no gradient trains: the trainable
    # column holds what their updates train, the total everything their networks hold
    trained = {m: parts[m]["trained"] if m in parts else s["n_trainable"] for m, s in c.summary.items()}
    targets = "; ".join(f"{ex.LABELS[a]} {c.summary[a]['n_total']:,} = {p['trained']:,} trained (actor and twin critics) "
                        f"+ {p['targets']:,} in frozen target copies" for a, p in parts.items() if a in c.summary)
    return Table({ex.LABELS[m]: {"trainable": trained[m], "total": s["n_total"],
                                 "trainable (%)": 100 * trained[m] / s["n_total"] if s["n_total"] else None}
                  for m, s in c.summary.items()}, index="method",
                 fmt={"trainable": "{:,}", "total": "{:,}", "trainable (%)": "{:.2f}"},
                 caption="Parameters of each trained model: the LLM family trains only its adapters, encoder, decoder "
                         "(and critics). A decision transformer's total leaves out its backbone's token-embedding table, "
                         "which it never reads (it feeds the backbone its own tokens). "
                         + (f"SAC's and TD3's totals hold their frozen target copies, which no gradient trains, and "
                            f"their trainable column leaves them out: {targets}. The offline methods' counts leave "
                            "their target copies out." if targets else
                            params_words(c.profile, c.summary).replace("counts are", "counts (and their 100 %) are")),
                 name="p03-params")


def budget_table(c: MainComparison) -> Table:
    prof = c.profile
    return Table({ex.LABELS[m]: pages.budget_row(b) for m, b in c.plateau.items()}, index="method", fmt="{:.3f}",
                 caption=f"The budget check: each method's score at half and at full budget on "
                         f"{pages.check_episode_words(prof)}; the change is the mean over "
                         f"{len(prof.evaluation.train_seeds)} training seeds of each seed's change, with its 95 % "
                         "interval, against a margin of 5 % of the full budget's mean. LLM-CRDT's verdict includes its "
                         "critics' check." + pages.decide_legend(), name="p03-budget")


def check_power_table(c: MainComparison) -> Table:
    from .check_power import power_table
    return power_table(c.plateau, len(c.profile.evaluation.train_seeds), ex.LABELS, "p03-check-power")


def averaging_table(c: MainComparison) -> Table | Printed:
    probes = c.probes
    if not probes:
        return Printed(f"no weight-average probe was committed for the {c.profile.name} profile "
                       "(scripts/probe_weight_average.py)")
    rows = {}
    for r in probes:
        by_step = {row["step"]: row for row in r["rows"]}
        half, full = by_step[r["steps"] // 2], by_step[r["steps"]]
        jitter = {k: float(np.abs(np.diff([row[k] for row in r["rows"]])).mean()) for k in ("last iterate", "average 0.99")}
        rows[f"{ex.LABELS[r['method']]} seed {r['seed']}, {r['steps']} steps, lr x{r['lr_scale']:g}"] = {
            "last iterate: half / full": f"{half['last iterate']:.3f} / {full['last iterate']:.3f}",
            "average: half / full": f"{half['average 0.99']:.3f} / {full['average 0.99']:.3f}",
            "mean jump between checkpoints: last / average": f"{jitter['last iterate']:.3f} / {jitter['average 0.99']:.3f}"}
    made = sorted({(r["cpu_family"], r["precision"], r["commit"][:7]) for r in probes})
    every = " or ".join(str(e) for e in sorted({r["rows"][1]["step"] - r["rows"][0]["step"] for r in probes}))
    return Table(rows, index="training run (validation seeds)", name="p03-averaging",
                 caption="Why the decision transformers are scored on averaged weights: the last iterate and the moving "
                         "average of the weights (decay at most 0.99, ramped in) along one training run each, scored on "
                         f"{len(probes[0]['validation_seeds'])} validation episodes every {every} steps "
                         "(MB/J; scripts/probe_weight_average.py, book/tuning/). Made by "
                         + "; ".join(f"{f}, {p}, commit {m}" for f, p, m in made) + ".")


def sac_n_figure(c: MainComparison) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import MB, plot_log
    sac_n = {"sac_n": c.records["sac_n"]}
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.3))
    plot_log(axes[0], sac_n, "sac_n/alpha", "temperature $\\alpha$", logy=True, legend=False)
    plot_log(axes[1], sac_n, "sac_n/entropy", "policy entropy (nats)", legend=False)
    axes[1].axhline(c.target_entropy, color="0.45", ls=":", lw=1.5, label="target")
    plot_log(axes[2], sac_n, "q/mean", f"mean Q (reward scale x {MB}/J)", legend=False)
    plot_log(axes[2], sac_n, "q/policy", f"mean Q (reward scale x {MB}/J)", legend=False)
    axes[2].lines[-1].set(ls="--", color="k", marker="", lw=1.0)   # the two nearly coincide
    axes[2].legend(["SAC-N: Q on the data's actions", "SAC-N: Q on the policy's actions"], fontsize=8)
    plot_log(axes[3], sac_n, "q/std", "std of Q across the N critics", legend=False)
    for ax, t in zip(axes, "abcd"):
        ax.set_title(f"({t})", loc="left")
    fig.tight_layout()
    return Figure(fig, "p03-sac-n",
                  "SAC-N during training: (a) the entropy temperature (log scale), (b) the policy's entropy and its "
                  "target (dotted), (c) the critics' mean Q on the dataset's actions (solid) and on the policy's own "
                  "actions (black, dashed), (d) the spread of Q across the N critics on the dataset's actions; means over "
                  "training seeds, smoothed. These are the models of {numref}`fig-p02-sacn` on the behaviour page, "
                  "which draws the smallest critic's Q instead and no entropy target (so its entropy axis spans "
                  "the curve alone).")


def sac_n_text(c: MainComparison) -> Text:
    last, b = c.sac_n_last, c.plateau["sac_n"]
    q = {k: pages.minus(f"{last[k]:.1f}") for k in ("q/policy", "q/mean")}   # a critic's Q may be negative
    return Text(
        f"At its last step SAC-N's temperature is {last['sac_n/alpha']:.3f} and its entropy "
        + pages.minus(f"{last['sac_n/entropy']:.2f} (target {c.target_entropy:g})")
        + f"; its critics value the policy's own actions at {q['q/policy']} against "
        f"{q['q/mean']} on the data's, and differ across the ensemble by {last['q/std']:.2f} — "
        f"{100 * last['q/std'] / max(abs(last['q/mean']), 1e-9):.1f} % of Q. "
        + entropy_words(last["sac_n/entropy"], c.target_entropy) + actions_words(c.actions)
        + ("The critics barely disagree, so the minimum over them is no more pessimistic than one critic, and "
           "nothing holds the actor to the data's actions. " if last["q/std"] < 0.01 * abs(last["q/mean"]) else "")
        + f"Its score moved by {pages.minus(format(b['change'], '+.3f'))} MB/J from half to full budget "
        + ("(at plateau)." if b["at_plateau"] else
           f"(the change over seeds, its mean ± 95 % half-width {pages.fmt_ci({'mean': b['change'], 'ci95': b['change_ci95']})}: "
           f"{b['status']} against a "
           f"margin of ±{b['margin']:.3f}): not shown to be at its plateau, so no claim that compares it is judged at "
           "this profile."))


def critics_figure(c: MainComparison) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import MB, legend_outside, plot_log
    crdt = {"llm_crdt": c.records["llm_crdt"]}
    ratio = {"llm_crdt": [{**r, "log": {**r["log"], "pull ratio": pull_ratio(r["log"])}} for r in c.records["llm_crdt"]]}
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5))
    axes = axes.ravel()
    plot_log(axes[0], crdt, "losses/critic", "critic loss (eq. 24)", logy=True, legend=False)
    plot_log(axes[1], crdt, "q/mean", f"mean Q of predicted actions ({MB}/J)", legend=False)
    plot_log(axes[2], {m: c.records[m] for m in ex.DT_FAMILY}, "losses/action_mse", "action error (L_DT)", logy=True,
             legend=False)
    plot_log(axes[3], ratio, "pull ratio", "critic term's pull / L_DT's", logy=True, legend=False)
    fig.tight_layout()
    legend_outside(axes[2], where="below", ncol=3)
    return Figure(fig, "p03-critics",
                  "LLM-CRDT's critic loss (eq. 24, log scale), the mean of $Q_{\\phi_1}$ on the DT's predicted "
                  "actions over training steps, the action error of the three DT variants, and how hard eq. (25)'s "
                  "critic term pulls the DT's actions against its MSE term: the norm of its gradient with respect to "
                  "$\\hat a$ over the norm of $L_{DT}$'s (log scale); means over training seeds, smoothed.")


def pull_ratio(log: dict) -> list[float]:
    """Per step, the norm of eq. (25)'s critic term's gradient on a^ over that of L_DT (NaN where the
    log has none: LLM-DT, lambda = 0, or a model logged before the gradients were)."""
    n = len(log["step"])
    q, dt = (np.asarray(log.get(k, [np.nan] * n), float) for k in ("grad/q_term", "grad/dt"))
    with np.errstate(divide="ignore", invalid="ignore"):
        return (q / dt).tolist()


def _finite_or_none(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None  # NaN is not JSON


def late_pull_ratio(c: MainComparison, share: float = 0.1) -> float:
    """:func:`pull_ratio` over the last ``share`` of training: its median per seed, then the mean over seeds."""
    per_seed = [np.nanmedian(r[-max(1, int(share * len(r))):]) if np.isfinite(r).any() else np.nan
                for r in (np.asarray(pull_ratio(rec["log"])) for rec in c.records["llm_crdt"])]
    return float(np.mean(per_seed))


def critic_table(c: MainComparison) -> Table:
    from ..pipeline.critic import HELD_OUT_EPISODES
    ev = c.evidence
    return Table({f"seed {s}": {"Q / return (half, log)": e["q_over_return_half"],
                                "Q / return (full, log)": e["q_over_return_full"],
                                "Q / return (held out)": e["q_over_return"], "correlation (held out)": e["correlation"],
                                "pull (held out)": e["pull"], "DT action preferred (%)": 100 * e["pull_positive_share"],
                                "TD loss (half)": e["td_loss_half"], "TD loss (full)": e["td_loss_full"]}
                  for s, e in ev.items()}, index="LLM-CRDT model",
                 fmt={"DT action preferred (%)": "{:.0f}", "TD loss (half)": "{:.2e}", "TD loss (full)": "{:.2e}"},
                 caption=f"What LLM-CRDT's critics have learned, per training seed (read at the end of this section): held out = "
                         f"{HELD_OUT_EPISODES} episodes of the seed's own SAC agent on reset seeds its dataset never "
                         f"used ({segments_words(c)}); log = the training log at half and at "
                         f"full budget. The critics' own budget check (mean Q, half against full): "
                         f"{c.critic_check['status']}.", name="p03-critic")


def segments_words(c: MainComparison) -> str:
    """Table 3.5's held-out sample (review 9, B9-8): Algorithm 2's sampler draws segments with replacement, each
    scored at its last step, so they are not that many independent steps but draws from at most episodes × slots."""
    from ..pipeline.critic import HELD_OUT_EPISODES
    n, T = next(iter(c.evidence.values()))["segments"], c.profile.system.horizon
    return (f"{n} segments drawn with replacement by Algorithm 2's sampler, each scored at its last step, from at most "
            f"{HELD_OUT_EPISODES * T} distinct slots: {HELD_OUT_EPISODES} episodes × {T} slots")


def _per_seed(d: dict, fmt: str = "{:+.3f}") -> str:
    return ", ".join(pages.minus(fmt.format(v)) for v in d["values"])


def paired_table(c: MainComparison) -> Table:
    name = lambda key: " − ".join(ex.LABELS[m] for m in key.split("-"))  # noqa: E731
    rows = {name(k): {"per seed (MB/J)": _per_seed(d), "mean ± 95 % CI (MB/J)": pages.fmt_ci(d)}
            for k, d in c.paired.items()}
    rows |= {f"{ex.LABELS[m]} − its dataset": {"per seed (MB/J)": _per_seed(d), "mean ± 95 % CI (MB/J)": pages.fmt_ci(d)}
             for m, d in c.above_data.items()}
    return Table(rows, index="paired difference", name="p03-paired",
                 caption=f"Paired differences over the {len(c.profile.evaluation.train_seeds)} training seeds (seed by "
                         "seed, on the same evaluation episodes): what the critic adds to LLM-DT, what LLM-DT's frozen "
                         "pre-trained backbone with LoRA adds, and each offline method against the mean return of its own seed's dataset.")


def critic_effect_text(c: MainComparison) -> Text:
    from .rules import effect_words
    d = c.paired["llm_crdt-llm_dt"]
    return Text("The critic's effect at this profile: LLM-CRDT − LLM-DT = " + pages.fmt_ci(d) + " MB/J, "
                + effect_words(d, c.summary["llm_dt"]["mean"], "LLM-DT", "the critic") + "."
                + f" Its critics' scale (held out, mean over seeds): Q / return = "
                f"{np.mean([e['q_over_return'] for e in c.evidence.values()]):.2f} ("
                + ", ".join(f"seed {k}: {e['q_over_return']:.2f}" for k, e in c.evidence.items()) + ")."
                + (f" Over the last tenth of training eq. (25)'s critic term pulls the DT's actions with "
                   f"{100 * ratio:.3g} % of the force of its MSE term (the norms of their gradients with respect to "
                   "$\\hat a$, median over those steps, mean over seeds; {numref}`fig-p03-critics`)."
                   if np.isfinite(ratio := late_pull_ratio(c)) else "")
                + " " + learned_words(c.evidence, c.critic_check["status"]))


GREEDY_BASE_WORDS = {"behaviour": "around the SAC agent's action (the data's policy)", "dt": "around LLM-CRDT's own action"}
_BASE_NAMES = {"behaviour": "the SAC agent", "dt": "LLM-CRDT's own DT"}


def greedy_figure(c: MainComparison) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import EFFICIENCY, STYLE, legend_outside
    g = c.greedy
    spreads, x = g["spreads"], np.arange(len(g["spreads"]))
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for base, look in (("behaviour", STYLE["sac"]), ("dt", STYLE["llm_crdt"])):
        per_seed = np.array([[v[base][sp] for sp in spreads] for v in g["per_seed"].values()])   # (seeds, spreads)
        for row in per_seed:
            ax.plot(x, row, color=look["color"], lw=0.8, alpha=0.35)
        ax.plot(x, per_seed.mean(axis=0), color=look["color"], marker=look["marker"], lw=2,
                label=f"critic-greedy {GREEDY_BASE_WORDS[base]}")
    ax.set_xticks(x, ["0 (the base)"] + [spread_words(sp) for sp in spreads[1:]])
    ax.set_xlabel("spread of the candidates around the base action")
    ax.set_ylabel(EFFICIENCY)
    ax.grid(alpha=0.3)
    legend_outside(ax, where="below", ncol=1)
    fig.tight_layout()
    return Figure(fig, "p03-greedy",
                  f"Where the critics' ranking of actions holds: in each slot the UAV flies the candidate with the "
                  f"largest $\\min_h Q_{{\\phi_h}}(s, a)$ among {g['candidates']}, drawn around the base action at "
                  f"each spread (Gaussian, clipped to the action box; the base action is one of them) or uniform in "
                  f"the box; spread 0 is the base itself. Thick: the mean over the {len(g['per_seed'])} training "
                  f"seeds' critics, thin: each seed, on {g['episodes']} validation episodes of each seed (never "
                  "evaluation episodes).")


def greedy_table(c: MainComparison) -> Table:
    g = c.greedy
    return Table({f"{spread_words(sp)}, around {_BASE_NAMES[base]}": {"per seed (MB/J)": _per_seed(g["minus_base"][base][sp]),
                                                   "mean ± 95 % CI (MB/J)": pages.fmt_ci(g["minus_base"][base][sp], sign=True)}
                  for base in g["minus_base"] for sp in g["spreads"][1:]
                  if sp != "uniform" or base == next(iter(g["minus_base"]))},  # uniform draws ignore the base: one flight
                 index="candidates, base",
                 caption="The critics' choice minus the action it starts from (spread 0), paired by training seed on "
                         "the same validation episodes: above zero where the critics' ranking improves on the base, "
                         "below where it extrapolates (base: the SAC agent, or LLM-CRDT's own DT; uniform candidates "
                         "ignore the base, so they fly once, against the SAC agent).", name="p03-greedy")


def greedy_text(c: MainComparison) -> Text:
    """What the critic-greedy probe says of eq. (25)'s pull, in two sentences computed from it."""
    from .verdicts import EQUAL_MARGIN
    g = c.greedy
    # uniform draws ignore the base: the table flies them once, against the first base, and so does the text
    shown = {b: [sp for sp in g["spreads"][1:] if sp != "uniform" or b == next(iter(g["minus_base"]))]
             for b in g["minus_base"]}
    words = {b: {sp: greedy_side(g, b, sp) for sp in shown[b]} for b in g["minus_base"]}
    first_below = {b: next((sp for sp in shown[b] if w[sp] == "below the base"), None) for b, w in words.items()}
    parts = [f"{GREEDY_BASE_WORDS[b]}: " + ", ".join(f"{spread_words(sp)} {w[sp]}" for sp in shown[b])
             for b, w in words.items()]
    near = first_below["behaviour"]
    seeds = greedy_seed_words(g)   # the one per-seed rule beside the intervals (review 9, B9-4)
    return Text("The critics' own choice " + "; ".join(parts) + " (by the paired interval over training seeds, as the "
                f"claims page's rules table reads one: undecided where it spans zero and reaches beyond "
                f"±{100 * EQUAL_MARGIN:g} % of the base's score). " + (seeds + " " if seeds else "")
                + ("The probe shows the critics' ranking failing far from the data (candidates uniform in the "
                   "box); near it no interval shows their choice below the data's own action, and "
                   + ("one shows it above: the ranking holds there." if "above the base" in words["behaviour"].values()
                      else "none shows it above either, so that the ranking holds there is not shown.")
                   if near == "uniform" else
                   f"The critics' ranking fails from {spread_words(near)} around the data's actions on, so eq. (25) "
                   "can pull the DT only nearer to the data than that, where its MSE term already holds it."
                   if near and near != g["spreads"][1] else
                   "The critics' ranking fails at the smallest spread around the data's actions, so eq. (25) has "
                   "nowhere to pull the DT that the MSE term does not already hold it." if near else
                   "The critics' ranking holds at every spread tried, so the probe does not explain a nil pull here.")
                + _own_action_words(first_below) + (" " + near_data_words(g)).rstrip() + pull_words(c, near == "uniform"))


def _own_action_words(first_below: dict) -> str:
    """Where the ranking fails around the DT's own action: the reach of eq. (25), whose gradient is taken there."""
    own = {b: sp for b, sp in first_below.items() if b != "behaviour" and sp is not None}
    return "".join(f" {GREEDY_BASE_WORDS[b][0].upper()}{GREEDY_BASE_WORDS[b][1:]} it fails from {spread_words(sp)} on: eq. (25) reads the "
                   "critic's slope at the DT's own action, so only a step smaller than that can follow it."
                   for b, sp in own.items())


def pull_words(c: MainComparison, near_holds: bool) -> str:
    """Where the ranking holds near the data, the weak pull the build shows, referring to :func:`critic_effect_text`'s
    figure, given once (review 16, B16-10)."""
    return (f" {near_conclusion(c.greedy)}; what the build does show is a weak pull: eq. (25)'s critic term's share of "
            "its MSE term's force, given with the critic's effect above ({numref}`fig-p03-critics`)."
            if near_holds and np.isfinite(late_pull_ratio(c)) else "")


def _tuning_table(c: MainComparison) -> Table:
    dtcfg, tuning, runs = dt_config(c), c.tuning, c.tuning_runs
    own = {k: dtcfg.to_dict()[k] for k in ("critic_warmup", "critic_precision", "critic_reward_scale", "critic_updates",
                                           "lam")}
    made = sorted({m for t in tuning.values() for m in t["made_by"]})
    return Table({name + (" (this profile)" if t["overrides"] == own else ""): {
                      "validation (MB/J)": t["validation_return"],
                      "per seed (MB/J)": ", ".join(f"{v:.3f}" for v in t["per_seed"]),
                      "Q / return (held out)": t["q_over_return"], "correlation": t["correlation"], "pull": t["pull"],
                      "DT action preferred (%)": 100 * t["pull_positive_share"], "train time (s)": t["train_wall_s"]}
                  for name, t in tuning.items()}, index="critic setting",
                 fmt={"DT action preferred (%)": "{:.0f}", "train time (s)": "{:.0f}"},
                 caption=f"LLM-CRDT's critic settings on validation seeds: mean return over training seeds "
                         f"{sorted({s for t in tuning.values() for s in t['seeds']})} "
                         f"({len(next(iter(tuning.values()))['per_seed'])} models a row, "
                         f"{len(runs[0]['validation_seeds'])} validation episodes each), and the critics' evidence on "
                         "held-out episodes, as in the critic table above. Measured by scripts/tune_critic.py at "
                         + "; ".join(f"commit {m[0]} ({m[1]}, {m[2]})" for m in made) + "."
                         + _records_config(runs, c.profile.section("dt", type(dtcfg), variant="llm_crdt").steps),
                 name="p03-tuning")


def _records_config(runs: list[dict], steps_now: int) -> str:
    """What the tuning records ran, against this profile's models: they keep the configuration of their
    day, so they compare the critic's settings with each other, not with the models above."""
    steps = sorted({int(r["dt"]["steps"]) for r in runs if "steps" in r.get("dt", {})})
    if not steps:
        return ""
    averaged = all(r["dt"].get("ema", 0.0) for r in runs)
    return (f" The records ran {', '.join(map(str, steps))} steps"
            + ("" if averaged else " of the last iterate, before the averaged weights (dt.ema)")
            + f"; this profile's LLM-CRDT models run {steps_now}.")


def tuning_tables(c: MainComparison) -> Shown | Text:
    """The critic settings tried on validation seeds and the return asked for, both numbered."""
    if not c.tuning:
        name = c.profile.name
        return Text(f"No critic tuning was run at profile {name} (`scripts/tune_critic.py --profile {name}` runs it).")
    ask = Table({name: {f"R^1 = {k}": v for k, v in t["by_target_return"].items()} for name, t in c.tuning.items()},
                index="critic setting", fmt="{:.3f}", name="p03-ask",
                caption="The return asked for (R^1 of Algorithm 3): each model of the table above flown on the same "
                        "validation episodes asking for the mean return of its dataset, its largest (the paper's choice, "
                        "this book's default), 1.1 times the largest, and the planner's mean on those episodes.")
    return Shown((_tuning_table(c), ask))


def dt_table(c: MainComparison) -> Table:
    return Table({k: {"value": v} for k, v in dt_config(c).to_dict().items()}, index="setting (profile section `dt`)",
                 fmt="{:g}", caption=f"The settings of DT, LLM-DT and LLM-CRDT at profile {c.profile.name}.",
                 name="p03-dt")


def _against(word: str) -> str:
    """A paired outcome against the strongest other method as a clause: "above it", "undecided against it",
    "within ±5 % of it"."""
    return f"{word} against it" if word == "undecided" else f"{word} of it" if word.startswith("within") else f"{word} it"


def verdict_text(c: MainComparison) -> Text:
    """LLM-CRDT against the strongest other method, paired by training seed where both have per-seed
    values (the claims page's rule), else on disjoint intervals."""
    from .rules import outcome, seed_gain, seeds_words
    from .verdicts import WORD, WORD_IT, compare
    others = {m: s for m, s in c.summary.items() if m != "llm_crdt"}
    best = max(others, key=lambda m: others[m]["mean"])
    gain = seed_gain(c.summary["llm_crdt"], others[best])
    how = (f"{WORD_IT[compare(c.summary['llm_crdt'], others[best])]}" if gain is None else
           f"{_against(WORD[outcome(c.summary['llm_crdt'], others[best])])}, paired by training seed (its paired gain "
           f"{claim_words.fmt_pct(gain)}{seeds_words(gain, c.summary['llm_crdt'], others[best])})")  # B21-1's one form
    return Text(f"LLM-CRDT reaches {pages.fmt_ci(c.summary['llm_crdt'])} MB/J; the strongest other "
                f"method (the highest mean) is {ex.LABELS[best]} with {pages.fmt_ci(others[best])}: LLM-CRDT is {how}. "
                f"The verdict on the paper's claim, which also needs every model at its plateau, is on "
                f"{pages.doc_link('09_claims', 'the claims page')}.")


def results(c: MainComparison) -> OfflineComparisonResults:
    """What page 03 writes for the claims page and the tests."""
    dtcfg = dt_config(c)
    return OfflineComparisonResults(
        methods=c.summary, budget_check=c.plateau, paper=PAPER, reference=c.reference, upper_bound=c.upper_bound,
        behaviour_dataset=c.behaviour, behaviour_dataset_per_seed=c.dataset_returns, critic_evidence=c.evidence,
        critic_check=c.critic_check, paired=c.paired, above_own_dataset=c.above_data, critic_tuning=c.tuning,
        q_guided=c.q_guided, critic_greedy=c.greedy, pull_ratio=_finite_or_none(late_pull_ratio(c)),
        critic_trust={"variants": c.trust, "choice": choice(c.trust), "data_spread": c.data_spread} if c.trust else None,
        backbone=c.backbone, lam_mode=dtcfg.lam_mode, dt_config=dtcfg.to_dict(),
        curves={m: [r["curve"] for r in rs] for m, rs in c.records.items()}, sac_n_last_log=c.sac_n_last,
        mean_actions={name: a.mean(axis=0).tolist() for name, a in c.actions.items()})

"""Page 06 (the schedulers of Algorithm 1's comparison): its figures, tables and sentences from its
one measurement (:func:`scheduler_study`), and the results it writes (:func:`results`). What the
measurement computes is computed on first use, in the order the page shows it."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from . import pages, paper
from .results import SchedulerComparisonResults
from .rules import PER_SEED, own_gains, seed_gain, seed_sides, sides_words, signed
from .study_pages import CLOSE, MEAN_SIDE, SYMBOL, checked_values, mean_side, mean_words
from .verdicts import EQUAL_MARGIN, WITHIN, WORD, paired_outcome
from .views import Figure, Table, Text
from ..pipeline import studies

__all__ = ["SchedulerStudy", "scheduler_study", "models_text", "table_i_figure", "table_i_gain_pct", "table_i_table",
           "table_i_text", "myopia_words", "contention_text",
           "contended_table", "contended_text", "proxy_matchings_agree", "twin_baselines", "twin_baselines_text",
           "schedulers_figure", "gains", "best_gain", "efficiency_table", "gain_table", "gain_ranges", "side_words",
           "best_gain_words", "best_gain_text", "results"]
BASELINES = ("random", "data_aware", "gain_aware")
FLIERS = ("llm_crdt", "planner")
"""Who flies the UAV in the study: the main comparison's LLM-CRDT models, and the full-knowledge planner."""


@dataclass
class SchedulerStudy:
    """Page 06: LLM-CRDT and the planner under each scheduler, at Table I's setting and across one
    system parameter."""
    profile: Any
    values: list

    @property
    def param(self) -> str:
        return studies.study_config(self.profile).scheduler_sweep

    @property
    def symbol(self) -> str:
        return SYMBOL.get(self.param, self.param)

    @property
    def system(self) -> str:
        """The system's short name: the page gives its values once, in :func:`models_text`."""
        return pages.system_name(self.profile.system)  # "Table I's system" only where it is

    @cached_property
    def table_i(self) -> dict[str, dict[str, dict[str, Any]]]:
        return studies.schedulers_table_i(self.profile)

    @cached_property
    def paired_table_i(self) -> dict[str, dict[str, Any]]:
        return _paired(self.table_i)

    @cached_property
    def rb(self) -> dict[str, float]:
        return studies.rb_contention(self.profile)

    @cached_property
    def rb_llm_crdt(self) -> dict[str, float]:
        """The same count along the main comparison's LLM-CRDT flights (the models of Table I's row)."""
        return studies.rb_contention(self.profile, flown_by="llm_crdt")

    @cached_property
    def contended(self) -> dict[str, dict[str, dict[str, Any]]]:
        """:attr:`table_i` at the contended point (:func:`~uavdc_core.pipeline.studies.contended_profile`)."""
        return studies.schedulers_contended(self.profile)

    @cached_property
    def paired_contended(self) -> dict[str, dict[str, Any]]:
        return _paired(self.contended)

    @property
    def contended_rbs(self) -> int:
        """M at the contended point: the profile's, not read off the flights (the table needs no flight)."""
        return studies.contended_profile(self.profile).system.n_rbs

    @cached_property
    def rb_contended(self) -> dict[str, dict[str, float]]:
        return {who: studies.rb_contention(self.profile, who, contended=True) for who in FLIERS}

    @cached_property
    def res(self) -> dict[Any, dict]:
        return studies.schedulers(self.profile, self.values)


def _paired(table: dict) -> dict[str, dict[str, Any]]:
    """Algorithm 1 against each baseline at one point, for each flier (:func:`~uavdc_core.pipeline.studies.scheduler_gains`)."""
    return {ctrl: studies.scheduler_gains(table, ctrl) for ctrl in FLIERS}


def scheduler_study(prof, values: list | None = None) -> SchedulerStudy:
    """Check page 06's parameters; the schedulers are run when the page first shows them."""
    checked_values("values", values)
    sc = studies.study_config(prof)
    return SchedulerStudy(prof, list(getattr(sc, sc.scheduler_sweep) if values is None else values))


def models_text(s: SchedulerStudy) -> Text:
    seeds = list(s.profile.evaluation.train_seeds)
    return Text(f"The main comparison's system here: {pages.system_words(s.profile.system)}. Its {len(seeds)} LLM-CRDT model{'s' * (len(seeds) > 1)} "
                f"(training seed{'s' * (len(seeds) > 1)} {', '.join(map(str, seeds))}), and the planner, each flown under "
                "the four schedulers.")


def table_i_figure(s: SchedulerStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_scheduler_bars
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    plot_scheduler_bars(ax, s.table_i)
    return Figure(fig, "p06-table-i",
                  f"The schedulers at {s.system} (the paper's Fig. 7 at "
                  + ("its default setting" if pages.is_table_i(s.profile.system) else "the main comparison's system, not "
                     "the paper's default setting") + "): energy efficiency, in each "
                  "scheduler's colour, with the UAV flown by the main comparison's LLM-CRDT (solid) or by the "
                  f"full-knowledge planner (hatched). {pages.intervals(s.profile, what='error bars (LLM-CRDT)', mark='LLM-CRDT bar')} "
                  "Each planner bar is the mean over the evaluation episodes, with its 95 % interval over them.")


def table_i_gain_pct(s: SchedulerStudy) -> dict[str, dict[str, float]]:
    """Algorithm 1's gain over each scheduler at Table I's setting (%, the paired difference in % of the
    baseline's mean, whose mean is (the ratio of the means − 1) × 100)."""
    return {ctrl: {sch: g["gain_pct"]["mean"] if g["gain_pct"] else float("nan") for sch, g in per.items()}
            for ctrl, per in s.paired_table_i.items()}


def table_i_table(s: SchedulerStudy) -> Table:
    return _schedulers_table(s.table_i, s.paired_table_i, f"Each scheduler at {s.system}: the means and 95 % intervals "
                             "of {numref}`fig-p06-table-i`, and", "p06-table-i")


def contended_table(s: SchedulerStudy) -> Table:
    m = s.contended_rbs
    return _schedulers_table(s.contended, s.paired_contended, f"Each scheduler at {s.system} with M = {m} RB"
                             f"{'s' * (m > 1)} a slot, the main comparison's models flying: the means and 95 % "
                             "intervals, and", "p06-contended")


def _schedulers_table(t1: dict, paired: dict, what: str, name: str) -> Table:
    from ..sim.allocator import SCHEDULERS
    from .claim_words import fmt_pct
    from .plotting import SCHEDULER_NAMES as NAMES
    none = {"difference": None, "gain_pct": None}
    return Table({NAMES[sch]: {"LLM-CRDT (MB/J)": pages.fmt_ci(t1[sch]["llm_crdt"]),
                               "planner (MB/J)": pages.fmt_ci(t1[sch]["planner"]),
                               "Algorithm 1 − it, LLM-CRDT (MB/J)": pages.fmt_ci(paired["llm_crdt"].get(sch, none)["difference"]),
                               # a gain in % in its one form, its interval's ends (review 23, B23-2)
                               "Algorithm 1's gain, LLM-CRDT": fmt_pct(paired["llm_crdt"].get(sch, none)["gain_pct"]),
                               "Algorithm 1's gain, planner": fmt_pct(paired["planner"].get(sch, none)["gain_pct"])}
                  for sch in SCHEDULERS}, index="scheduler",
                 caption=f"{what} Algorithm 1 against it, paired: the same LLM-CRDT model on the same evaluation "
                 "episodes under both schedulers, one difference per training seed "
                 f"({len(t1['optimal']['llm_crdt']['values'])} seeds; the interval is over them), and for the planner "
                 "one per episode.", name=name)


def table_i_text(s: SchedulerStudy) -> Text:
    """What :func:`table_i_table` found, LLM-CRDT flying: Algorithm 1 against each baseline, the outcome of its
    paired gain as the claims page reads it, the ratio of the means only "by the means" (review 15, B15-3: a
    +2.4 % mean bolded "level with" beside an interval twice the margin), and whether an interval settles the sign.
    The difference in MB/J carries its own interval, the gain in % its own, each labelled (review 16, B16-10: an
    interval in % beside a number in MB/J): "+0.006 ± 0.025 MB/J; the paired gain's 95 % interval −7.9 to +12.7 %"."""
    from .plotting import SCHEDULER_NAMES as NAMES
    paired, parts, settled = s.paired_table_i["llm_crdt"], [], []
    for sch in BASELINES:
        g = paired[sch]["gain_pct"]
        if not g:
            continue
        # each seed read by the one per-seed rule (rules.seed_sides): ±1 % jitter is level, not a disagreement
        a, b = s.table_i["optimal"]["llm_crdt"], s.table_i[sch]["llm_crdt"]
        own, sides = own_gains(a, b), sides_words(a, b, 2)   # the list's precision (review 20, B20-4)
        diff = pages.fmt_ci(paired[sch]["difference"], sign=True)   # in MB/J, with its own interval (B16-10)
        parts.append(f"over {NAMES[sch]}: **{WORD[paired_outcome(g, 100.0)]}** ({diff} MB/J; the paired gain's 95 % "
                     f"interval {signed(g['low'], '')} to {signed(g['high'])}; {mean_words(g['mean'])}"
                     + (f"; {PER_SEED}: {', '.join(signed(v, ' %', 2) for v in own)}" if own else "")
                     + (f": {sides}" if own and sides else "") + ")")
        if np.isfinite(g["ci95"]) and (g["low"] > 0 or g["high"] < 0):
            settled.append(NAMES[sch])
    n = len(s.table_i["optimal"]["llm_crdt"]["values"])
    sign = (f"The interval excludes zero against {', '.join(settled)} only." if settled else
            f"No interval excludes zero: with {n} training seed{'s' * (n > 1)}, the sign of none of these gaps "
            "is settled.")
    return Text(f"At {s.system}, with LLM-CRDT flying, Algorithm 1 against each baseline, paired by training seed "
                f"({{numref}}`tbl-p06-table-i`; the outcome as the claims page reads it): " + "; ".join(parts)
                + f". {sign}" + myopia_words(s))


def myopia_words(s: SchedulerStudy) -> str:
    """What the paired gains of Table I say beyond LLM-CRDT's sentence, by the claims' reading
    (:func:`~.verdicts.paired_outcome`, the ±5 % margin): for each flier, the baselines whose paired
    interval lies wholly within ±5 % (a decided outcome: level, review 11, B11-2); and why a baseline
    can beat Algorithm 1 over an episode, said only where one does (its interval below zero, beyond the
    margin), the LP optimising each slot on its own. A lead by the means alone (beyond −5 %, the paired
    difference below zero too: where they differ in sign the seeds disagree) is named as not shown."""
    from .plotting import SCHEDULER_NAMES as NAMES
    flier = {"llm_crdt": "LLM-CRDT", "planner": "the planner"}
    out = {(c, sch): paired_outcome(g["gain_pct"], 100.0) for c, per in s.paired_table_i.items()
           for sch, g in per.items() if g["gain_pct"]}
    def who(cases):
        return "; ".join(f"{flier[c]} flying, {NAMES[sch]}" for c, sch in cases)
    level = ""
    for c in s.paired_table_i:
        inside = [sch for (f, sch), o in out.items() if f == c and o == WITHIN]
        if inside:
            g = {sch: s.paired_table_i[c][sch]["gain_pct"] for sch in inside}
            whom = "every baseline" if len(inside) == sum(f == c for f, _ in out) else " and ".join(NAMES[x] for x in inside)
            level += (f" With {flier[c]} flying, Algorithm 1 lies within ±{100 * EQUAL_MARGIN:g} % of {whom} (an effect "
                      "too small to count: the paired gain's 95 % interval " + ", ".join(
                          f"over {NAMES[x]} {signed(v['low'], '')} to {signed(v['high'])}" for x, v in g.items()) + ").")
    below = [k for k, o in out.items() if o == -1]
    unsure = [(c, sch) for (c, sch), o in out.items() if o == 0 and mean_side(s.paired_table_i[c][sch]["gain_pct"]["mean"]) < 0
              and s.paired_table_i[c][sch].get("difference", {}).get("mean", -1.0) < 0]
    doubt = (f" By the means a baseline lies ahead of Algorithm 1, beyond {pages.minus(f'-{100 * EQUAL_MARGIN:g}')} % "
             f"({who(unsure)}), but within an interval that contains zero: this build does not show it ahead."
             if unsure else "")
    if not below:  # no lead shown: nothing to explain
        return level + doubt
    return (f"{level} A baseline comes out ahead of Algorithm 1 ({who(below)}), its interval below zero.{doubt} It can "
            "only be ahead over the episode, not in a slot: Algorithm 1 uploads the most data each slot allows (problem "
            "(15) of Section III-A, for that slot alone), but it does not look ahead. A device it serves now may be "
            "covered again later, while one left waiting may not be, and the energy efficiency sums over the slots, so a "
            "scheduler that drains the fullest devices first can upload more over the episode than the slot-by-slot "
            "optimum.")


def contention_text(s: SchedulerStudy) -> Text:
    rb, own = s.rb, s.rb_llm_crdt
    return Text(f"A scheduler only has a choice when more covered devices still hold data than there are RBs. Along the "
                f"planner's flights at {s.system} (M = {rb['n_rbs']} RBs, {rb['slots']} slots of the evaluation "
                f"episodes), a slot covers {rb['mean_covered']:.1f} such devices on average (at most "
                f"{rb['max_covered']}); more than M compete in **{100 * rb['share_contended']:.1f} %** of the slots, and "
                f"none in {100 * rb['share_idle']:.1f} %. Along LLM-CRDT's own flights (each training seed's model on "
                f"the same episodes, {own['slots']} slots) a slot covers {own['mean_covered']:.1f} on average (at most "
                f"{own['max_covered']}); more than M compete in **{100 * own['share_contended']:.1f} %** of them, and "
                f"none in {100 * own['share_idle']:.1f} %. In the other slots every covered device gets an RB whichever "
                "scheduler runs, and the schedulers differ only in which RB it gets — which limits the gain that "
                "Algorithm 1 can show at this system.")


def contended_text(s: SchedulerStudy) -> Text:
    """Why page 06 has a second point, and what Algorithm 1 gains there (the claims row's words per baseline)."""
    from .claim_words import scheduler_words
    from .plotting import SCHEDULER_NAMES as NAMES
    own, rb = s.rb_llm_crdt, s.rb_contended
    m = s.contended_rbs
    words, _ = scheduler_words(s.paired_contended["llm_crdt"], s.contended, NAMES)
    there, here = (t["optimal"]["llm_crdt"]["mean"] for t in (s.contended, s.table_i))
    return Text(f"With LLM-CRDT flying at {s.system}, more covered devices than RBs compete in "
                f"{100 * own['share_contended']:.1f} % of the slots, so the scheduler has little to choose there. "
                f"{{numref}}`tbl-p06-contended` adds a point where it has more: the same system with M = {m} RB"
                f"{'s' * (m > 1)} a slot (`studies.contended_rbs`), flown by the same models. The observation holds "
                "the UAV's position and the devices' remaining data and coverage, not M, so the models fly it "
                f"unchanged, though in slots they were not trained on: under Algorithm 1 they score {there:.3f} MB/J "
                f"there, against {here:.3f} at M = {own['n_rbs']}. There more covered devices than RBs "
                f"compete in **{100 * rb['llm_crdt']['share_contended']:.1f} %** of LLM-CRDT's slots "
                f"({rb['llm_crdt']['slots']}) and {100 * rb['planner']['share_contended']:.1f} % of the planner's. "
                "Algorithm 1's paired gain there, LLM-CRDT flying: " + "; ".join(words) + ".")


def proxy_matchings_agree(n_rbs: int, instances: int = 200, seed: int = 0) -> dict[str, int]:
    """Do the remaining-data-aware and channel-gain-aware schedulers pick the same matching? Both
    maximise a score that is the same on every RB (a device's data, or its gain), so on a slot with
    at most M devices either one takes every device; this checks, on random slots of 1 to 2M
    devices, that they also give each device the same RB, whatever the scores.

    :returns: {"few": slots with at most M devices, "few_same": of them, the same matching;
        "many", "many_same": the same for more than M devices}.
    """
    from ..sim.allocator import random_weights, schedule
    rng = np.random.default_rng(seed)
    out = {"few": 0, "few_same": 0, "many": 0, "many_same": 0}
    for _ in range(instances):
        n = int(rng.integers(1, 2 * n_rbs + 1))
        w = random_weights(rng, n, n_rbs, zero_fraction=0.0)
        data, gain = rng.random(n), rng.random(n)
        a, b = (schedule(sch, w, data, gain, rng) for sch in ("data_aware", "gain_aware"))
        key = "few" if n <= n_rbs else "many"
        out[key] += 1
        out[f"{key}_same"] += int(all(np.array_equal(x, y) for x, y in zip(a, b)))
    return out


def twin_baselines(s: SchedulerStudy) -> dict[str, float]:
    """The largest gap between the remaining-data-aware and the channel-gain-aware efficiency at
    :func:`table_i_table`'s system, per model (LLM-CRDT) and per episode (the planner), in MB/J."""
    t = s.table_i
    return {ctrl: float(np.max(np.abs(np.subtract(t["data_aware"][ctrl]["values"], t["gain_aware"][ctrl]["values"]))))
            for ctrl in FLIERS}


def twin_baselines_text(s: SchedulerStudy) -> Text:
    """Why remaining-data-aware and channel-gain-aware may coincide for one flier and not another:
    what the code shows (they can differ only in slots with more than M covered devices) and what
    the page counts (such slots along the planner's flights; LLM-CRDT's flights are not counted)."""
    rb, gap, agree = s.rb, twin_baselines(s), proxy_matchings_agree(s.rb["n_rbs"])
    words = {c: "identical" if g == 0 else f"different (by up to {g:.2e} MB/J)" for c, g in gap.items()}
    why = (f"Both rank the covered devices by one score per device, the same on every RB, so with at most M = "
           f"{rb['n_rbs']} covered devices both serve every device, and on {agree['few_same']} of {agree['few']} "
           f"random slots with at most M devices they gave the same matching (the same RB for each device), against "
           f"{agree['many_same']} of {agree['many']} with more. They can part only in a slot with more than M.")
    planner = (f"The planner's flights have such slots ({100 * rb['share_contended']:.1f} % of them)"
               + (", where its two efficiencies part." if gap["planner"] > 0 else
                  ", yet its two efficiencies agree: there the two picked the same devices."))
    own = s.rb_llm_crdt["share_contended"]
    if gap["llm_crdt"] > 0:
        llm = (f"LLM-CRDT's flights have such slots too ({100 * own:.1f} %), and there the two pick different devices.")
    elif own == 0:
        llm = "LLM-CRDT's flights have no such slot, which is why its two efficiencies are identical."
    else:
        llm = (f"LLM-CRDT's flights have such slots ({100 * own:.1f} %), yet its two efficiencies are identical: in "
               "them the M devices with the most data also had the best channels.")
    return Text(f"At {s.system}, remaining-data-aware and channel-gain-aware are {words['llm_crdt']} with LLM-CRDT "
                f"flying and {words['planner']} with the planner flying. {why} {planner} {llm}")


def schedulers_figure(s: SchedulerStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import SWEEP_AXIS, plot_schedulers
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.8), sharey=True)
    plot_schedulers(axes, s.res, s.values, SWEEP_AXIS.get(s.param, s.param))
    return Figure(fig, "p06-schedulers",
                  "Comparison of device selection and resource allocation approaches (the paper's Fig. 7): energy "
                  f"efficiency against {s.symbol} under each scheduler, the UAV flown by LLM-CRDT (left) or by the "
                  "full-knowledge planner (right); the lines are nudged sideways so that schedulers that coincide stay "
                  f"visible. {pages.intervals(s.profile, study='schedulers', what='error bars', mark='point of the left panel')} "
                  "Each point of the right panel is the planner's mean over the evaluation episodes, its bars the 95 % "
                  "interval over them.")


def gains(s: SchedulerStudy) -> dict[Any, dict[str, float]]:
    """Algorithm 1's gain over each baseline scheduler, LLM-CRDT flying (%: (the ratio of the means − 1) × 100)."""
    from ..sim.allocator import SCHEDULERS
    res = s.res
    return {v: {sch: 100 * (res[v]["optimal"]["llm_crdt"]["mean"] / res[v][sch]["llm_crdt"]["mean"] - 1)
                if res[v][sch]["llm_crdt"]["mean"] > 0 else float("nan") for sch in SCHEDULERS if sch != "optimal"}
            for v in s.values}


def best_gain(s: SchedulerStudy) -> float:
    return float(np.nanmax([g for d in gains(s).values() for g in d.values()]))


def efficiency_table(s: SchedulerStudy) -> Table:
    from ..sim.allocator import SCHEDULERS
    from .plotting import SCHEDULER_NAMES as NAMES
    return Table({f"{s.symbol} = {v:g}": {NAMES[sch]: s.res[v][sch]["llm_crdt"]["mean"] for sch in SCHEDULERS}
                  for v in s.values}, index="setting",
                 caption="LLM-CRDT's energy efficiency (MB/J) under each scheduler: the means of "
                         "{numref}`fig-p06-schedulers`.", name="p06-efficiency")


def gain_table(s: SchedulerStudy) -> Table:
    from .plotting import SCHEDULER_NAMES as NAMES
    return Table({f"{s.symbol} = {v:g}": {f"over {NAMES[sch]}": g for sch, g in per.items()}
                  for v, per in gains(s).items()}, index="setting", fmt="{:+.1f}",
                 caption="The gain of Algorithm 1 over each baseline scheduler, LLM-CRDT flying (%): 100 × the ratio of "
                         "the means over training seeds, less 100, which is the mean of the paired gain (each seed's difference in % "
                         "of the baseline's mean) that {numref}`tbl-p06-table-i` gives with its interval at the main "
                         "comparison's system.", name="p06-gain")


def gain_ranges(s: SchedulerStudy) -> dict[str, tuple[float, float]]:
    """Algorithm 1's smallest and largest gain over each baseline across the sweep (%, :func:`gains`)."""
    g = gains(s)
    return {sch: (float(np.nanmin([g[v][sch] for v in s.values])), float(np.nanmax([g[v][sch] for v in s.values])))
            for sch in BASELINES}


def sign_split_words(s: SchedulerStudy) -> str:
    """Where the sweep's point with the main comparison's setting and the main comparison's paired gain
    ({numref}`tbl-p06-table-i`) read Algorithm 1's gain over a baseline on different sides of the ±5 %
    margin (:func:`~.study_pages.mean_side`: a −0.2 % beside a +0.3 % is level twice, nothing to
    reconcile), the sentence that says why both stand: the sweep's own models. (On the same models both
    are the ratio of the means, and so agree.)"""
    from .plotting import SCHEDULER_NAMES as NAMES
    main = getattr(s.profile.system, s.param, None)
    at, paired = gains(s).get(main), table_i_gain_pct(s).get("llm_crdt", {})
    split = [sch for sch in BASELINES if at and np.isfinite(at.get(sch, np.nan)) and np.isfinite(paired.get(sch, np.nan))
             and mean_side(at[sch]) != mean_side(paired[sch])]
    if not split:
        return ""
    side = {1: MEAN_SIDE[1], -1: MEAN_SIDE[-1], 0: f"{MEAN_SIDE[0]}: {CLOSE}"}   # by the means (review 15, B15-3)

    def pct(x: float) -> str:
        return pages.minus(f"{x:+.1f} %") + f" ({side[mean_side(x)]})"
    parts = ", ".join(f"over {NAMES[sch]} {pct(at[sch])} here against {pct(paired[sch])} there" for sch in split)
    return (f"At {s.symbol} = {main:g}, the main comparison's setting, the side differs from "
            f"{{numref}}`tbl-p06-table-i`'s ({parts}): this sweep's models are its own (their own budgets or seeds), "
            "not the main comparison's. ")


def mean_sides_words(s: SchedulerStudy, g: dict) -> str:
    """A baseline's side at each value of the sweep by the means (``g``: {value: gain %}), read by the
    ±5 % margin (:func:`~.study_pages.mean_side`; review 11, B11-2), never in the rules table's words (review 15,
    B15-3): "higher than it at every value", or "close to it (less than 5 % apart) at $N$ = 10 and higher than it
    at $N$ = 20"."""
    words = {1: f"{MEAN_SIDE[1]} than it", -1: f"{MEAN_SIDE[-1]} than it", 0: f"{MEAN_SIDE[0]} to it ({CLOSE})"}
    at = {o: [v for v in s.values if mean_side(g[v]) == o] for o in (1, 0, -1)}
    if any(len(vs) == len(s.values) for vs in at.values()):
        return next(f"{words[o]} at every value" for o, vs in at.items() if len(vs) == len(s.values))
    return " and ".join(f"{words[o]} at " + ", ".join(f"{s.symbol} = {v:g}" for v in vs) for o, vs in at.items() if vs)


def side_words(s: SchedulerStudy, sch: str) -> str:
    """Which side of baseline ``sch`` Algorithm 1 lies on across the sweep, LLM-CRDT flying: by the
    means, then on the paired gain at each value (each seed's model under both schedulers, on the same
    episodes): where its interval excludes zero, and where the seeds disagree in sign."""
    g = {v: gains(s)[v][sch] for v in s.values}
    means = mean_sides_words(s, g)
    best, base = ({v: s.res[v][k]["llm_crdt"] for v in s.values} for k in ("optimal", sch))
    paired = {v: seed_gain(best[v], base[v]) for v in s.values}
    if any(p is None for p in paired.values()):
        return f"by the means {means}; no per-seed values, so no side is settled"
    settled = [v for v, p in paired.items() if np.isfinite(p["ci95"]) and (p["low"] > 0 or p["high"] < 0)]
    MARGIN = f"{100 * EQUAL_MARGIN:g} %"
    sides = {v: seed_sides(best[v], base[v]) for v in s.values}   # the one per-seed rule, ±5 % level
    split = [v for v in s.values if {1, -1} <= set(sides[v])]
    level = [v for v in s.values if sides[v] and not any(sides[v])]
    name = lambda vs: ", ".join(f"{s.symbol} = {v:g}" for v in vs)  # noqa: E731
    return (f"by the means {means}; paired by seed, its interval excludes zero "
            + (f"at {name(settled)} only" if settled and len(settled) < len(s.values) else
               "at every value" if settled else "at no value")
            + (f", and the seeds disagree (beyond ±{MARGIN} both ways) at {name(split)}" if split else "")
            + (f", and every seed lies level with it (each seed's own gain inside ±{MARGIN}) at {name(level)}" if level else ""))


def best_gain_words(s: SchedulerStudy) -> str:
    """Where :func:`best_gain` lies and how its paired gain reads there, as the claims row writes one baseline's
    clause (:func:`~.claim_words.scheduler_words`): its 95 % interval, its outcome and each seed's own gain (review
    15, B15-7: bolded beside the paper's "up to 55 %" with none of them): ", at $N$ = 20 (paired by training seed,
    with its 95 % interval: +2.4 ± 10.3 % over random: undecided, per seed +5.95 %, +1.12 %: above on 1 of 2
    seeds (…))"; "" without per-seed values."""
    from .claim_words import scheduler_words
    from .plotting import SCHEDULER_NAMES as NAMES
    from .rules import paired_difference
    g = gains(s)
    v, sch = max(((v, sch) for v in s.values for sch in BASELINES if np.isfinite(g[v][sch])),
                 key=lambda k: g[k[0]][k[1]], default=(None, None))
    a, b = (s.res[v][k]["llm_crdt"] for k in ("optimal", sch)) if v is not None else ({}, {})
    gain, diff = seed_gain(a, b), paired_difference(a, b)
    if gain is None or diff is None:   # no finite gain, or no per-seed values: the bare number stands alone
        return ""
    words, _ = scheduler_words({sch: {"gain_pct": gain, "difference": diff}}, s.res[v], NAMES)
    return f", at {s.symbol} = {v:g} (paired by training seed, with its 95 % interval: {words[0]})"


def best_gain_text(s: SchedulerStudy) -> Text:
    from .plotting import SCHEDULER_NAMES as NAMES
    best, theirs = best_gain(s), paper.SCHEDULER_MAX_GAIN_PCT
    ranges = "; ".join(f"over {NAMES[sch]} {signed(lo, '')} to {signed(hi)} ({side_words(s, sch)})"
                       for sch, (lo, hi) in gain_ranges(s).items())
    n = len(studies.study_seeds(s.profile, "schedulers"))
    return Text(f"Across {s.symbol} ({', '.join(f'{v:g}' for v in s.values)}), with LLM-CRDT flying, Algorithm 1's gain "
                f"({{numref}}`tbl-p06-gain`: 100 × the ratio of the means over {n} training seed{'s' * (n > 1)}, less 100, the mean of "
                f"the paired gain, whose interval at each value decides a side) is {ranges}. {sign_split_words(s)}"
                f"The largest gain of Algorithm 1 over a baseline scheduler: **{signed(best)}**{best_gain_words(s)}"
                + (f"; the paper's: up to {theirs:g} % (difference {signed(best - theirs, ' points')})."
                   if pages.is_table_i(s.profile.system) else
                   f". {pages.other_system_words(f'The paper’s up to {theirs:g} % and paper Fig. 7')}."))


def results(s: SchedulerStudy) -> SchedulerComparisonResults:
    """What page 06 writes for the claims page and the tests."""
    g = gains(s)
    return SchedulerComparisonResults(
        parameter=s.param, values=s.values, results={str(v): s.res[v] for v in s.values},
        gain_pct={str(v): g[v] for v in s.values}, max_gain_pct=best_gain(s), table_i=s.table_i, rb_contention=s.rb,
        rb_contention_llm_crdt=s.rb_llm_crdt,
        contended={"n_rbs": s.contended_rbs, "table": s.contended, "paired": s.paired_contended,
                   "rb_contention": s.rb_contended},
        table_i_gain_pct=table_i_gain_pct(s), table_i_paired=s.paired_table_i,
        table_i_seeds=list(s.profile.evaluation.train_seeds), paper_max_gain_pct=paper.SCHEDULER_MAX_GAIN_PCT,
        seeds=studies.study_seeds(s.profile, "schedulers"))

"""Pages 04 (one system setting swept) and 05 (dataset quality and quantity): each page's figures,
tables and sentences from its one measurement (:func:`system_settings`, :func:`dataset_study`),
and the results it writes. What a measurement computes is computed on first use, in the order
the page shows it."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from functools import cached_property
from typing import Any

from . import pages, paper
from .dataset_words import (PAPER_ORDER, order_words, premise_words, shift_words, step_words,  # noqa: F401
                            untrained_flew_words)  # re-exported: page 05's sentences, moved for size
from .gain_over_dt import critic_seed_words, over_dt_words  # noqa: F401  (re-exported: page 04's closing, for size)
from .plotting import NUDGE, NUDGED
from .rules import POINT_UNITS, point_value, point_words, signed
from .results import DatasetQualityResults, SystemSettingsResults
from .verdicts import EQUAL_MARGIN
from .views import Figure, Table, Text
from ..pipeline import experiments as ex
from ..pipeline import studies

__all__ = ["SYMBOL", "checked_values", "mean_side", "CLOSE", "MEAN_SIDE", "mean_words", "SystemSettings", "system_settings", "sweep_figure", "means_table", "gains_text", "standing_words", "gains",
           "benchmark_gains", "GAIN_COLUMNS", "gains_table", "sweep_budget_table", "sweep_results", "DatasetStudy", "dataset_study", "full_share_words", "quality_figure",
           "quality_table", "over_dt_words", "critic_seed_words", "rise_words", "RISE_CLAIM", "premise_words", "untrained_flew_words", "shift_words", "premise_text", "collector_words", "PAPER_FRACTIONS", "CROSS_ROW", "quantity_figure", "quantity_table", "quality_words", "share_words", "order_words", "step_words", "paired_table", "dataset_budget_table",
           "dataset_results"]

SYMBOL = {"n_devices": "$N$", "d_max": "$D_{\\max}$", "omega_max": "$\\omega_{\\max}$", "height": "$H$"}
"""Each swept system parameter's symbol."""


def checked_values(name: str, values: Any) -> None:
    """A page's list parameter: None or a non-empty list."""
    if values is not None and (not isinstance(values, (list, tuple)) or not values):
        raise ValueError(f"parameter '{name}' must be None or a non-empty list, got {values!r}")


def mean_side(gain_pct: float) -> int:
    """A gain of the means in % by the one per-seed rule's margin (:func:`~.rules.seed_sides`): +1 beyond
    +:data:`~.verdicts.EQUAL_MARGIN`, −1 beyond −it, 0 inside it (review 11, B11-2); :func:`mean_words` words it."""
    from .rules import gain_side
    return gain_side(gain_pct)


CLOSE = f"less than {100 * EQUAL_MARGIN:g} % apart"
"""Two means whose gain lies inside the margin, in words the rules table does not define: there "level"
is a per-seed status and "within ±5 %" a paired interval wholly inside the margin (review 15, B15-3)."""
MEAN_SIDE = {1: "higher", -1: "lower", 0: "close"}
""":func:`mean_side` in words of the means alone, apart from the outcomes "above", "below" (review 15, B15-3)."""


def mean_words(gain_pct: float) -> str:
    """A comparison by the means alone (:func:`mean_side`), in words no verdict of the rules table uses (review 15,
    B15-3): "by the means 7.6 % lower", "by the means close, −0.1 % (less than 5 % apart)"."""
    side = mean_side(gain_pct)
    return (f"by the means {abs(gain_pct):.1f} % {MEAN_SIDE[side]}" if side else
            f"by the means {MEAN_SIDE[0]}, {signed(gain_pct)} ({CLOSE})")


# -- page 04 ----------------------------------------------------------------------------------------
@dataclass
class SystemSettings:
    """Page 04: every method at every value of one system parameter."""
    profile: Any
    sweep: str
    values: list

    @property
    def page(self) -> str:
        return f"04_system_settings_{self.sweep}"

    @property
    def symbol(self) -> str:
        return SYMBOL[self.sweep]

    def point(self, v: Any) -> str:
        """One value of the sweep, with its unit: "$H$ = 100 m" (:func:`~.rules.point_words`' form)."""
        return f"{self.symbol} = {point_value(self.sweep, v)}"

    @cached_property
    def results(self) -> dict[Any, dict[str, list[dict]]]:
        return studies.sweep(self.profile, self.sweep, self.values)

    @cached_property
    def summary(self) -> dict[Any, dict[str, dict]]:
        return {v: ex.summarise(r) for v, r in self.results.items()}

    @cached_property
    def refs(self) -> dict[Any, dict]:
        return {v: ex.reference(studies.sweep_profile(self.profile, self.sweep, v)) for v in self.values}

    def check_label(self, v: Any) -> str:
        """A point as the budget check names it, in the claims' notes too: "ω_max = 0.8 rad"
        (:func:`~.rules.point_words`), never the bare key "0.8"."""
        return point_words(self.sweep, v)

    @cached_property
    def main(self) -> Any:
        """The point whose jobs are the main comparison's (:func:`~.backbone_pages.main_point`: LLM-CRDT's job keys,
        seed by seed, as pages 05, 07 and 08 find theirs), or None: its rows repeat page 03's (review 16, B16-6)."""
        from .backbone_pages import main_point
        points, prof = studies.sweep_points(self.profile, self.sweep, self.values), self.profile
        v = main_point(prof, points, "sweeps")
        if v is None:
            return None
        # main_point reads LLM-CRDT's keys; these tables hold every method, so the others' keys must agree there too
        # (a study override of one method's budget alone would part them): at that one point, seed by seed
        methods, (p, fields) = studies.study_config(prof).sweep_methods, points[v]
        ours, main = ex.tasks(p, methods, studies.study_seeds(prof, "sweeps"), **fields), ex.tasks(prof, methods)
        return v if [ex.job_key(*t) for t in ours] == [ex.job_key(*t) for t in main] else None

    def main_words(self, rows: str, what: str, first: bool = True) -> str:
        """A caption's sentence where :attr:`main` is a point of this sweep: its ``rows`` repeat ``what`` of page 03,
        the same models under two labels (review 16, B16-6, as page 05 says of its 100 % share); "" where none is. Said
        whole under the page's first table, after it pointing there (review 24, B24-5: three times a page)."""
        if self.main is None:
            return ""
        if not first:
            return (f" At {self.point(self.main)} its {rows} repeat {what}, the same models, as "
                    f"{{numref}}`tbl-p04-{self.sweep}-a` says.")
        return (f" At {self.point(self.main)} this sweep's point is the main comparison's: its jobs are the main "
                f"comparison's own, shared by their keys seed by seed, so its {rows} repeat {what}: the same models "
                "under two labels.")

    @cached_property
    def check(self) -> dict | None:
        prof = self.profile
        return (studies.budget_checks(studies.sweep_points(prof, self.sweep, self.values), self.results,
                                      self.check_label) if studies.checked(prof, "sweeps") else None)


def system_settings(prof, sweep: str, values: list | None = None) -> SystemSettings:
    """Check page 04's parameters; the sweep is trained when the page first shows it."""
    sc = studies.study_config(prof)
    checked_values("values", values)
    values = list(getattr(sc, sweep) if values is None else values)
    for v in values:
        studies.sweep_profile(prof, sweep, v)  # a bad value fails here, naming the field
    return SystemSettings(prof, sweep, values)


def sweep_figure(s: SystemSettings) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import SWEEP_AXIS, plot_sweep
    prof, values = s.profile, s.values
    points = {m: {v: s.summary[v][m] for v in values} for m in studies.study_config(prof).sweep_methods}
    reference = {"planner (full knowledge)": {v: s.refs[v]["planner"] for v in values},
                 "efficiency ceiling": {v: s.refs[v]["upper_bound"] for v in values}}
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    plot_sweep(ax, points, SWEEP_AXIS[s.sweep], reference, dodge=NUDGE)
    item, words = pages.REPRODUCES[s.page]
    return Figure(fig, f"p04-{s.sweep}",
                  f"Energy efficiency of the eight methods against {s.symbol} (the paper's {item}: *{words}*), at "
                  f"{', '.join(point_value(s.sweep, v) for v in values)}. {pages.intervals(prof, study='sweeps', what='error bars')} "
                  "Dashed: the full-knowledge planner; dotted: the efficiency ceiling. " + NUDGED)


def means_table(s: SystemSettings, part: str) -> Table:
    """The means of the sweep's figure: part ``"a"`` the online and MLP offline methods, ``"b"`` the
    DT family and the references."""
    methods = studies.study_config(s.profile).sweep_methods
    rows = {s.point(v): {**{ex.LABELS[m]: s.summary[v][m]["mean"] for m in methods},
                                    "planner": s.refs[v]["planner"]["mean"], "efficiency ceiling": s.refs[v]["upper_bound"]["mean"]}
            for v in s.values}
    cols = list(next(iter(rows.values())))
    cols = cols[:5] if part == "a" else cols[5:]
    what = "the online and MLP offline methods" if part == "a" else "the DT family and the references"
    return Table({k: {c: r[c] for c in cols} for k, r in rows.items()}, index="setting",
                 caption=f"The means of {{numref}}`fig-p04-{s.sweep}` (MB/J): {what}."
                         + s.main_words("means", "the main comparison's ({numref}`tbl-p03-methods`)", part == "a"),
                 name=f"p04-{s.sweep}-{part}")


def gains_text(s: SystemSettings) -> Text:
    """The paper's claim on this sweep alone (Section V-A), what it is a gain over, and this page's table."""
    g = paper.PAPER_SWEEP_GAIN_PCT[s.sweep]
    claim = {"n_devices": f"a gain of LLM-CRDT over DT of {g:g} % across device counts (“a {g:g}% improvement”)",
             "d_max": f"up to {g:g} % higher efficiency “than the benchmarks” across $D_{{\\max}}$",
             "omega_max": f"up to {g:g} % higher efficiency “than the benchmarks” across $\\omega_{{\\max}}$",
             "height": f"that LLM-CRDT “surpasses DT by {g:g}%” across heights"}[s.sweep]
    over = {"d_max": "the claims page judges it against the strongest other method at each point, and the paper's "
                     "number at our point of largest gain",
            "omega_max": "the abstract gives the same number as a gain over DT: the claims page judges both readings, "
                         "over DT and against the strongest other method at each point, each with the paper's number "
                         "at our point of largest gain",
            }.get(s.sweep, "the claims page judges it on the paired gain over DT, and the paper's number, which is "
                           "not an “up to”, at our point of largest gain and against each seed's gain at every point")
    ours = "ours over DT" + (" and over the strongest other method there, which it names," if _benchmarked(s) else "")
    return Text(f"The paper reports {claim}, with the other settings of its Table I (Section V-A); {over}. "
                f"{{numref}}`tbl-p04-{s.sweep}-gain` gives {ours} at each value of this sweep, in % (100 × the ratio of the means, less 100)"
                + (", each beside the paper's number for the same reference." if pages.is_table_i(s.profile.system) else
                   f". {pages.other_system_words('The paper’s numbers')}."))


def standing_words(res: dict) -> str:
    """Where LLM-CRDT stands among all eight methods at each point of a sweep (its results file, as
    a dict): the strongest other method there and LLM-CRDT against it, which a summary of the gain over
    DT alone would leave unsaid. Its word is the outcome as the claims page reads it (:func:`~.rules.outcome`), the
    means only "by the means" (review 15, B15-3: a mean inside ±5 % read "level with" beside seeds that disagree)."""
    from .plotting import label
    from .rules import bounds, floor_words, outcome, seed_gain, seeds_words, strongest
    from .verdicts import WORD

    methods = res["methods"]
    best, crdt = strongest(methods, "llm_crdt"), methods["llm_crdt"]
    symbol = SYMBOL.get(res.get("sweep"), res.get("sweep"))
    parts, unpaired = [], False
    for v in sorted(crdt, key=float):
        if v not in best or best[v]["mean"] <= 0:
            continue
        gap = 100 * (crdt[v]["mean"] / best[v]["mean"] - 1)
        at = point_value(res["sweep"], v) if res.get("sweep") in POINT_UNITS else f"{float(v):g}"
        g = seed_gain(crdt[v], best[v])
        unpaired |= g is None
        b = None if g is None else bounds(g)
        interval, seeds = (f"95 % interval {b[0]:+.1f} to {b[1]:+.1f} %{floor_words(g)}; ".replace("-", "−") if b else "",
                           "" if g is None else seeds_words(g, crdt[v], best[v]))
        parts.append(f"at {symbol} = {at}, against {label(best[v]['method'])}: {WORD[outcome(crdt[v], best[v])]} "
                     f"({interval}{mean_words(gap)}: {crdt[v]['mean']:.3f} against {best[v]['mean']:.3f} MB/J{seeds})")
    if not parts:
        return ""
    # one level of brackets: the sentence sets these words in one (review 24, B24-3)
    how = ("100 × the ratio of the means over training seeds, less 100, no interval where a point has no per-seed "
           "values, whose outcome the two methods' own intervals decide" if unpaired else
           "the paired gain: each seed's difference in % of that method's mean, with its 95 % interval "
           "over the seeds, whose mean is 100 × the ratio of the means, less 100")
    return (f"Against the strongest other method at each point ({how}), LLM-CRDT's outcome as the claims page "
            "reads it: " + "; ".join(parts) + ".")


RISE_CLAIM = {"n_devices": "the paper's Fig. 5 (a) says it of all approaches (“energy efficiency of all approaches "
                           "increasing with device number”, Section V-A)",
              "d_max": "the paper's Fig. 5 (b) draws the same sweep but states no such trend"}
"""What the paper says of the efficiency's rise along a sweep that :func:`rise_words` reads."""


def rise_words(res: dict) -> str:
    """Whether every method's efficiency rises along a sweep of :data:`RISE_CLAIM`, each step read by the
    ±5 % margin by the means and seed by seed (:func:`~.rules.shape_reading`), naming each method for which
    it does not (review 7, item 12; review 9, item c); "" for the other sweeps."""
    from .plotting import label
    from .rules import and_list, shape_reading
    m, sweep = res.get("methods") or {}, res.get("sweep")
    readings = {k: shape_reading(per, sweep) for k, per in m.items() if len(per) > 1} if sweep in RISE_CLAIM else {}
    if not readings:
        return ""
    vals = sorted(next(iter(m.values())), key=float)
    others = [f"{label(k)} ({w})" for k, (kind, w) in readings.items() if kind not in ("rises", "rises throughout")]
    who = "for every method" if not others else f"for every method but {and_list(others)}"
    return (f"Each step read by the ±5 % margin, by the means and seed by seed, the efficiency rises with "
            f"{SYMBOL[sweep]}, from {point_words(sweep, vals[0])} to {point_words(sweep, vals[-1])}, {who}; "
            f"{RISE_CLAIM[sweep]}.")


def gains(s: SystemSettings) -> dict[Any, float]:
    """LLM-CRDT's gain over DT at each value (%: (the ratio of the means over seeds − 1) × 100)."""
    return {v: 100 * (s.summary[v]["llm_crdt"]["mean"] / s.summary[v]["dt"]["mean"] - 1)
            if s.summary[v]["dt"]["mean"] > 0 else float("nan") for v in s.values}


def _benchmarked(s: SystemSettings) -> bool:
    """Whether the paper gives this sweep's number “than the benchmarks” (:func:`~.paper.sweep_readings`)."""
    return "benchmarks" in paper.sweep_readings(s.sweep)


def benchmark_gains(s: SystemSettings) -> dict[Any, tuple[str, float]]:
    """At each value, the strongest method other than LLM-CRDT (:func:`~.rules.strongest`, as the claims
    page reads “than the benchmarks”) and LLM-CRDT's gain over it (%: the ratio of the means − 1)."""
    from .rules import strongest
    methods = {m: {v: s.summary[v][m] for v in s.values if m in s.summary[v]}
               for m in studies.study_config(s.profile).sweep_methods}
    best = strongest({m: per for m, per in methods.items() if per}, "llm_crdt")
    return {v: (ex.LABELS[best[v]["method"]], 100 * (s.summary[v]["llm_crdt"]["mean"] / best[v]["mean"] - 1)
                if best[v]["mean"] > 0 else float("nan")) for v in s.values if v in best}


GAIN_COLUMNS = {"dt": ("over DT (%)", "the paper, over DT (%)", "over DT − the paper (points)"),
                "benchmarks": ("over it (%)", "the paper, over the benchmarks (%)", "over it − the paper (points)")}
""":func:`gains_table`'s columns by what a gain is over: ours, the paper's number, their difference."""


def gains_table(s: SystemSettings) -> Table:
    """LLM-CRDT's gain over DT at each value and, where the paper's number is “than the benchmarks”, over
    the strongest other method there (named); at Table I's system the paper's number beside the column of
    the same reference only (review 9, B9-2: a gain over the benchmarks is no gain over DT)."""
    readings, table_i = paper.sweep_readings(s.sweep), pages.is_table_i(s.profile.system)
    bench = benchmark_gains(s) if "benchmarks" in readings else {}
    rows = {}
    for v, g in gains(s).items():
        ours = {"dt": g, **({"benchmarks": bench[v][1]} if v in bench else {})}
        row = {GAIN_COLUMNS["dt"][0]: g, **({"strongest other method": bench[v][0], GAIN_COLUMNS["benchmarks"][0]:
                                               bench[v][1]} if v in bench else {})}
        for over, pct in (readings.items() if table_i else ()):
            row |= {GAIN_COLUMNS[over][1]: pct, GAIN_COLUMNS[over][2]: ours.get(over, float("nan")) - pct}
        rows[s.point(v)] = row
    fmt = {c: f for cols in GAIN_COLUMNS.values() for c, f in zip(cols, ("{:.1f}", "{:.1f}", "{:+.1f}"))}
    judged = {("dt",): "the gain over DT", ("benchmarks",): "the gain over the strongest other method (“than the "
              "benchmarks”)"}.get(tuple(readings), "both the gain over DT (the abstract's reading) and the gain over "
                                                  "the strongest other method (Section V-A's “than the benchmarks”)")
    return Table(rows, index="setting", fmt=fmt,
                 caption=f"LLM-CRDT's gain in energy efficiency at each value of {s.symbol} over DT"
                         + (" and over the strongest other method there (named in its row)" if bench else "")
                         + ": 100 × the ratio of the means over training seeds, less 100, which is the mean of the paired "
                           "gain (each seed's difference in % of the reference's mean; the claims page gives its "
                           f"interval). The claims page judges the paper's number against {judged}"
                         + (", and the paper's number stands beside the column of the same reference." if table_i
                            else "."),
                 name=f"p04-{s.sweep}-gain")


def sweep_budget_table(s: SystemSettings):
    from dataclasses import replace
    # the rows name a point as this page's other tables do ("$H$ = 60 m"), the check by its label
    point = {s.check_label(v): s.point(v) for v in s.values}
    view = pages.budget_view(s.check, studies.study_overrides(s.profile, "sweeps"), f"p04-{s.sweep}-budgets",
                             point=lambda k: point.get(k, k), episodes=pages.check_episode_words(s.profile))
    same = s.main_words("rows", "the main comparison's budget check ({numref}`tbl-p03-budget`) row for row", False)
    return replace(view, caption=view.caption + same) if isinstance(view, Table) and same else view


def sweep_results(s: SystemSettings) -> SystemSettingsResults:
    """What page 04 writes (to ``s.page``: one file per sweep)."""
    sc, values, check = studies.study_config(s.profile), s.values, s.check
    return SystemSettingsResults(
        sweep=s.sweep, values=values, methods={m: {str(v): s.summary[v][m] for v in values} for m in sc.sweep_methods},
        reference={str(v): s.refs[v] for v in values}, gain_over_dt_pct={str(v): g for v, g in gains(s).items()},
        paper_sweep_gain_pct=paper.PAPER_SWEEP_GAIN_PCT[s.sweep],
        paper_sweep_gain_over=paper.PAPER_SWEEP_GAIN_OVER[s.sweep], seeds=studies.study_seeds(s.profile, "sweeps"),
        study_overrides=studies.study_overrides(s.profile, "sweeps"),
        budget_check=check and check["methods"], budget_check_points=check and check["points"])


# -- page 05 ----------------------------------------------------------------------------------------
def quality_words(d: str) -> str:
    return f"{d.upper()} data"


def share_words(f: float) -> str:
    return f"{100 * f:.0f} %"


@dataclass
class DatasetStudy:
    """Page 05: the DT family on the SAC and the TD3 dataset, and on shares of the SAC dataset."""
    profile: Any
    fractions: list[float]

    @cached_property
    def quality(self) -> dict[str, dict[str, list[dict]]]:
        return studies.dataset_quality(self.profile)

    @cached_property
    def q(self) -> dict[str, dict[str, dict]]:
        return {d: ex.summarise(r) for d, r in self.quality.items()}

    @cached_property
    def quantity(self) -> dict[float, dict[str, list[dict]]]:
        return studies.dataset_quantity(self.profile, fractions=self.fractions)

    @cached_property
    def n(self) -> dict[float, dict[str, dict]]:
        return {f: ex.summarise(r) for f, r in self.quantity.items()}

    @cached_property
    def paired(self) -> dict[str, dict[str, Any]]:
        return {"quality": studies.paired_differences(self.quality, studies.PAIRS),
                "quantity": studies.paired_differences(self.quantity, studies.PAIRS)}

    @cached_property
    def dataset_returns(self) -> dict[str, dict[int, float]]:
        """Each training seed's SAC and TD3 datasets: the mean return of their episodes (MB/J)."""
        seeds = studies.study_seeds(self.profile, "dataset")
        return {algo: {s: float(ex.full_dataset(self.profile, algo, ex.dataset_seed(ex.Job("dt", s, dataset=algo)))
                                .returns.mean()) for s in seeds} for algo in ("sac", "td3")}

    @cached_property
    def full_share(self) -> str:
        """Whether the 100 % share trains the SAC-data models (the same job keys, method by method and seed by seed):
        "main" where they are the main comparison's too, "sac" where only the SAC data row's, "" otherwise."""
        if 1.0 not in self.fractions:
            return ""
        prof, seeds = self.profile, studies.study_seeds(self.profile, "dataset")

        def keys(p, sd, **fields):
            return [ex.job_key(pp, j) for pp, j in ex.tasks(p, ex.DT_FAMILY, sd, **fields)]
        (pq, fq), (pn, fn) = studies.quality_points(prof)["sac"], studies.quantity_points(prof, [1.0])[1.0]
        sac = keys(pq, seeds, **fq)
        return "" if keys(pn, seeds, **fn) != sac else "main" if keys(prof, None) == sac else "sac"

    @cached_property
    def check(self) -> dict | None:
        prof = self.profile
        if not studies.checked(prof, "dataset"):
            return None
        return studies.merged_checks(
            studies.budget_checks(studies.quality_points(prof), self.quality, quality_words),
            studies.budget_checks(studies.quantity_points(prof, self.fractions), self.quantity, share_words))


def dataset_study(prof, fractions: list[float] | None = None) -> DatasetStudy:
    """Check page 05's parameters; the models are trained when the page first shows them."""
    from ..checks import check_fraction_list
    sc = studies.study_config(prof)
    return DatasetStudy(prof, check_fraction_list("fractions", list(sc.fractions) if fractions is None else fractions))


def full_share_words(d: DatasetStudy, repeats: str, first: bool = True) -> str:
    """The caption's sentence where the 100 % share's rows repeat ``repeats`` (:attr:`DatasetStudy.full_share`):
    the same models under two labels (review 14, B14-9); "" where they are not. Said whole under the quantity table,
    after it pointing there (review 24, B24-5)."""
    if not d.full_share:
        return ""
    if not first:
        return (f" The {share_words(1.0)} share's {'rows repeat' if 'rows' in repeats else 'row repeats'} {repeats}, "
                "the same models, as {numref}`tbl-p05-quantity` says.")
    main = ", the main comparison's ({numref}`tbl-p03-methods`)" if d.full_share == "main" else ""
    return (f" The {share_words(1.0)} share's models are the {quality_words('sac')} models{main}: the same models under "
            f"two labels, so its {'rows repeat' if 'rows' in repeats else 'row repeats'} {repeats}.")


def quality_figure(d: DatasetStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_dataset_quality
    fig, ax = plt.subplots(figsize=(6, 3.8))
    plot_dataset_quality(ax, d.q, list(ex.DT_FAMILY))
    return Figure(fig, "p05-quality",
                  "Effect of dataset quality (the paper's Fig. 6 (b)): DT, LLM-DT and LLM-CRDT, each in its colour, "
                  "trained on the SAC dataset (solid) and on the TD3 dataset (hatched). "
                  f"{pages.intervals(d.profile, study='dataset', what='error bars', mark='bar')}")


def quality_table(d: DatasetStudy) -> Table:
    from .rules import paired_difference
    q = d.q
    return Table({ex.LABELS[m]: {"SAC dataset (MB/J)": pages.fmt_ci(q["sac"][m]),
                                 "TD3 dataset (MB/J)": pages.fmt_ci(q["td3"][m]),
                                 "TD3 − SAC, paired (MB/J)": pages.fmt_ci(paired_difference(q["td3"][m], q["sac"][m]),
                                                                          sign=True)} for m in ex.DT_FAMILY},
                 index="method",
                 caption="The means and 95 % intervals of {numref}`fig-p05-quality`, and each seed's model on its TD3 "
                         "dataset against the same seed's model on its SAC dataset (the difference per seed, its mean "
                         "and 95 % interval).", name="p05-quality")


def premise_text(d: DatasetStudy) -> Text:
    """Whether the study's premise holds at this build (:func:`premise_words`), and what the models
    trained on either dataset show, paired (:func:`shift_words`)."""
    from .behaviour_page import collecting_checkpoints
    r, td3 = d.dataset_returns, (collecting_checkpoints(d.profile) or {}).get("td3")
    per = "; ".join(f"seed {s}: SAC {r['sac'][s]:.3f}, TD3 {r['td3'][s]:.3f}" for s in r["sac"])
    return Text(f"Each training seed's models train on that seed's datasets, whose episodes return on average (MB/J) "
                f"{per}. {collector_words(d.profile)}{premise_words(r, td3)} {shift_words(d.q, r)}")


def collector_words(prof) -> str:
    """Which checkpoint of the TD3 agent collected each seed's TD3 dataset, read from the cache as page 02
    reads it (:func:`~.behaviour_page.collecting_checkpoints`); "" where the cache holds no agent, and
    where the untrained actor collected some seed's, which :func:`premise_words` says next, with the steps
    (review 7, item 2; review 9, B9-9: once, not twice)."""
    from .behaviour_page import collecting_checkpoints, collecting_how, untrained_seeds
    col = collecting_checkpoints(prof)
    if not col or "td3" not in col or untrained_seeds(col["td3"]):
        return ""
    return f"The TD3 agent's checkpoints that collected its datasets: {collecting_how(col, 'td3')}. "


def quantity_figure(d: DatasetStudy) -> Figure:
    import matplotlib.pyplot as plt

    from .plotting import plot_sweep
    fig, ax = plt.subplots(figsize=(6, 3.8))
    plot_sweep(ax, {m: {100 * f: d.n[f][m] for f in d.fractions} for m in ex.DT_FAMILY},
               "share of the SAC dataset (%)", dodge=NUDGE)
    return Figure(fig, "p05-quantity",
                  "Effect of training data quantity (the paper's Fig. 6 (c)): the three DT variants trained on "
                  f"{', '.join(f'{100 * f:.0f} %' for f in d.fractions)} of the SAC dataset's episodes (the paper's "
                  f"grid: {', '.join(f'{100 * f:.0f}' for f in PAPER_FRACTIONS)} %). "
                  f"{pages.intervals(d.profile, study='dataset', what='error bars')} {NUDGED}")


def quantity_table(d: DatasetStudy) -> Table:
    return Table({f"{100 * f:.0f} %": {ex.LABELS[m]: d.n[f][m]["mean"] for m in ex.DT_FAMILY} for f in d.fractions},
                 index="share", caption="The means of {numref}`fig-p05-quantity` (MB/J)." + full_share_words(
                     d, f"the {quality_words('sac')} column of {{numref}}`tbl-p05-quality`"), name="p05-quantity")


PAPER_FRACTIONS = (0.1, 0.2, 0.4, 0.8, 1.0)
"""The paper's shares of the SAC dataset in Fig. 6 (c) (Section V-B: "10%, 20%, 40%, 80%, and 100%")."""

CROSS_ROW = "LLM-CRDT on TD3 data, the other on SAC data"
"""The row of :func:`paired_table` that holds the quality claim's differences across the datasets."""


def paired_table(d: DatasetStudy) -> Table:
    from .rules import paired_difference
    words = {"quality": quality_words, "quantity": lambda k: share_words(float(k))}
    rows = {words[part](point): {f"{ex.LABELS[a]} − {ex.LABELS[b]} (MB/J)": pages.fmt_ci(diff[f"{a}-{b}"])
                                 for a, b in studies.PAIRS}
            for part in d.paired for point, diff in d.paired[part].items()}
    # the quality claim compares across the datasets: LLM-CRDT on TD3 data against LLM-DT and DT on SAC data
    rows[CROSS_ROW] = {f"{ex.LABELS[a]} − {ex.LABELS[b]} (MB/J)": pages.fmt_ci(
        paired_difference(d.q["td3"][a], d.q["sac"][b]) if a == "llm_crdt" else None) for a, b in studies.PAIRS}
    return Table(rows, index="training data",
                 caption="The differences the paper's claims make, paired: each training seed's LLM-CRDT, LLM-DT and DT "
                         "share that seed's dataset (or share of it), so a difference per seed takes the seed-to-seed "
                         "variance they share out; mean and 95 % interval over the seeds. The last row pairs each "
                         "seed's LLM-CRDT on its TD3 dataset with the same seed's other model on its SAC dataset "
                         "(its difference from LLM-CRDT on SAC data is in {numref}`tbl-p05-quality`)."
                         + full_share_words(d, f"the {quality_words('sac')} row", False), name="p05-paired")


def dataset_budget_table(d: DatasetStudy):
    from dataclasses import replace
    view = pages.budget_view(d.check, studies.study_overrides(d.profile, "dataset"), "p05-budgets",
                             episodes=pages.check_episode_words(d.profile))
    same = full_share_words(d, f"the {quality_words('sac')} rows", False)
    return replace(view, caption=view.caption + same) if isinstance(view, Table) else view


def dataset_results(d: DatasetStudy) -> DatasetQualityResults:
    """What page 05 writes for the claims page and the tests."""
    check = d.check
    return DatasetQualityResults(
        quality={k: d.q[k] for k in d.q}, quantity={str(f): d.n[f] for f in d.fractions}, fractions=d.fractions,
        seeds=studies.study_seeds(d.profile, "dataset"), study_overrides=studies.study_overrides(d.profile, "dataset"),
        paired=d.paired, dataset_returns={a: {str(k): v for k, v in r.items()} for a, r in d.dataset_returns.items()},
        budget_check=check and check["methods"], budget_check_points=check and check["points"])

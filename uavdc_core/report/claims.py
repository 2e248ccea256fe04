"""The paper's claims (abstract, Section III's Remark 1 and Section V) checked against the results
files of the book.

Each claim becomes one row: the paper's figure, ours with its interval, and a verdict
(:data:`~uavdc_core.report.verdicts.VERDICTS`). How a verdict is decided -- which interval decides
(the paired one, by training seed), the t multiplier, what each verdict means, the margin within
which an effect does not count, where the paper's own magnitude lies against ours, and what "at
plateau" means -- is :mod:`uavdc_core.report.rules`, and the claims page shows it as one table.

A row that is not judged still shows what was measured, and names the profile that would judge
the claim and its cost (:func:`where_tested`, from the plan of ``uavdc jobs plan``). The measured
rows (the ceiling audit, where our methods stand) are :mod:`uavdc_core.report.audit`.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)


from typing import Callable, NamedTuple


from . import pages
from . import paper as _paper
from . import grids, rules
from .audit import ceiling_rows, context_rows
from .backbone_pages import layer_words
from .claim_words import (fmt as _fmt, fmt_pct as _fmt_pct, label as _label, labels as _labels,
                          collector_words, comparison_words, critic_words, dataset_equal, premise_failures, level_seeds_words,
                          shortfall_pages_words, smollm2_grid as _smollm2_grid, system_of as _system_of,
                          table_ii_words as _table_ii_words, tally as _tally, ORDER_CLAIM, quantity_order,
                          small_rank_words, scheduler_words, theorem1_words, paired_head, HEIGHT_RULE, NO_GAIN_WORDS)
from .contended_point import contended_point
from .row_leads import beats_lead, peak_lead, peak_outcomes, scheduler_lead
from .plotting import SCHEDULER_NAMES
from .results import (Missing, Results, StaleResults, BehaviourPoliciesResults, ContextBackboneResults, DatasetQualityResults, LoraRankResults, OfflineComparisonResults,
                      SchedulerComparisonResults, SystemModelResults, SystemSettingsResults)
from .study_pages import premise_words, quality_words, share_words
from .sweep_claims import SWEEP_NAME as _SWEEP_NAME, sweep_gain as _gain_over_dt
from .where_tested import CANDIDATES, budget_gap, not_run, plan_cost, where_tested
from .verdicts import (EQUAL_MARGIN, HELD, INCONCLUSIVE, MEASURED, NO_EFFECT, NO_GAPS, NOT_HELD, NOT_TESTED, VERDICTS,
                       WITHIN, WORD, ClaimRow, Gap, Judgement, claims_markdown, equal, paired_equal, paired_outcome, verdict,
                       verdict_badge)

__all__ = ["claims_table", "VERDICTS", "EQUAL_MARGIN", "verdict_badge", "claims_markdown", "CLAIMS", "Claim", "claim",
           "Results", "Missing", "StaleResults", "judge", "where_tested", "plan_cost", "CANDIDATES", "HELD", "NOT_HELD",
           "NO_EFFECT", "INCONCLUSIVE", "NOT_TESTED", "MEASURED", "ClaimRow", "Judgement", "Gap"]

_MARGIN_PCT = 100 * EQUAL_MARGIN
"""The margin in % of the reference: a gain beyond it is one the claims count."""


def _row(claim: str, paper: str, ours: str, v: str | None, note: str = "", page: str = "", **extra) -> ClaimRow:
    return ClaimRow(claim, paper, ours, v or NOT_TESTED, note, page, **extra)


# Each claim of the paper: its text, the paper's figure, the page that measures it, and a function
# of the results that returns a Judgement. A claim function reads its pages' results by attribute
# (:class:`~uavdc_core.report.results.PageResults`): a renamed field stops the claims page when the
# file is loaded, never a quiet "not tested". Where the build cannot judge a claim, its function
# still says what was measured (ours) and returns the verdict None with the reason, and its gaps
# (:class:`~uavdc_core.report.verdicts.Gap`) name what a profile that tests it must have.


class Claim(NamedTuple):
    text: str
    paper: str
    page: str
    fn: Callable[[Results], Judgement]
    study: bool
    """Judged on a study's models (the pages after the main comparison), not on the main comparison's."""
    grid: "Callable[[dict], str | None] | None"
    """Why a study grid ({"fractions": [...], "lora_ranks": [...], ...}, as a StudyConfig names
    them) cannot test the claim's shape, or None where it can."""


CLAIMS: list[Claim] = []


def claim(text: str, paper: str, page: str, study: bool = False, grid: Callable[[dict], str | None] | None = None):
    def register(fn: Callable[[Results], Judgement]) -> Callable[[Results], Judgement]:
        CLAIMS.append(Claim(text, paper, page, fn, study, grid))
        return fn
    return register




@claim("LLM-CRDT beats every benchmark", "yes (paper Figs. 4 and 5)", "03_offline_comparison")
def beats_all(r: Results) -> Judgement:
    r03 = r[OfflineComparisonResults]
    m = r03.methods
    others = {k: v for k, v in m.items() if k != "llm_crdt"}
    outcomes = {k: rules.outcome(m["llm_crdt"], v) for k, v in others.items()}
    critic_effect = (r03.paired or {}).get("llm_crdt-llm_dt")
    if critic_effect is not None and "llm_dt" in outcomes:  # the page's own paired difference, as critic_helps reads it
        outcomes["llm_dt"] = paired_outcome(critic_effect, m["llm_dt"]["mean"])
    best = max(others, key=lambda k: others[k]["mean"])
    g = rules.seed_gain(m["llm_crdt"], others[best])  # what decides: the per-seed gain
    ours = (f"LLM-CRDT {_fmt(m['llm_crdt'])} vs the strongest other method ({_label(best)}) {_fmt(others[best])} MB/J"
            + (f", the paired gain {_fmt_pct(g)}" + rules.seeds_words(g, m["llm_crdt"], others[best]) if g else "")
            + " (at the main comparison's point, paper Fig. 4's setting; across the system the sweeps' rows judge it, "
              "the data-amount and azimuth rows against the strongest other method, the others against DT, as the paper "
              "words them)")
    # the points where every seed goes against the claim, which a verdict at one point leaves unsaid
    short = shortfall_pages_words({s: r.get(SystemSettingsResults, f"04_system_settings_{s}") for s in _SWEEP_NAME})
    ours += f"; {short}" if short else ""
    if critic_effect is not None:
        ours += "; " + critic_words(m["llm_crdt"], m["llm_dt"], critic_effect)   # as critic_helps reads it
    budget = r03.budget_check
    lead = beats_lead(m, outcomes, critic_effect)
    gap, gaps = budget_gap(r03, m, "the main comparison", study=None)
    if gap:
        # Not judged; what the methods at their plateau show is still worth a line.
        at = {k: o for k, o in outcomes.items() if budget[k].get("at_plateau")} if budget else {}
        if at and budget["llm_crdt"].get("at_plateau"):
            gap += (f"; against the methods at their plateau it would read {verdict(list(at.values()))} "
                    f"(LLM-CRDT against {', '.join(f'{_label(k)}: {WORD[o]}' for k, o in at.items())})")
        return Judgement.untested(ours, gap, gaps, lead)
    above = [k for k, o in outcomes.items() if o < 0]
    level = [k for k, o in outcomes.items() if o == WITHIN]
    note = "; ".join(filter(None, [f"above LLM-CRDT: {_labels(above)}" if above else "",
                                   f"within ±{_MARGIN_PCT:g} % of LLM-CRDT: {_labels(level)}" if level else ""]))
    return Judgement(ours, verdict(list(outcomes.values())), note, NO_GAPS, lead)


@claim("Critic regularisation helps: LLM-CRDT above LLM-DT", "yes (paper Figs. 4-6, Table II)",
       "03_offline_comparison")
def critic_helps(r: Results) -> Judgement:
    """Judged on LLM-CRDT - LLM-DT of the same training seed (page 03): the same data, segments and
    backbone, so the difference is the critic's alone; both models and the critics at plateau."""
    r03 = r[OfflineComparisonResults]
    d = (r03.paired or {}).get("llm_crdt-llm_dt")
    if d is None:
        return Judgement.untested("–", "page 03 measured no paired difference", NO_GAPS)
    ours = critic_words(r03.methods["llm_crdt"], r03.methods["llm_dt"], d)  # with its seeds (review 14, B14-4)
    critic = (r03.budget_check or {}).get("llm_crdt", {}).get("critic")
    if critic is not None:
        ours += f"; critics {critic['status']}"
    # the paper cites Figs. 4-6; this row judges one point and says so (review 24, B24-2)
    ours += ("; judged at the main comparison's point only (paper Fig. 4's setting): the other points that train both, "
             "on the sweep and dataset pages, are read in the claims page's closing, not judged in this row")
    gap, gaps = budget_gap(r03, ["llm_crdt", "llm_dt"], "the main comparison", study=None)
    if gap:
        return Judgement.untested(ours, gap, gaps)
    o = paired_outcome(d, r03.methods["llm_dt"]["mean"])
    return Judgement(ours, verdict([o]), {
        1: "", 0: "the paired interval contains zero", -1: "the critic lowers the score",
        WITHIN: f"the paired interval lies within ±{_MARGIN_PCT:g} % of LLM-DT's mean "
                f"(±{EQUAL_MARGIN * abs(r03.methods['llm_dt']['mean']):.3f} MB/J)"}[o], NO_GAPS)


@claim(f"LLM-CRDT up to {_paper.MAX_GAIN_OVER_DT_PCT:g} % more efficient than DT (the abstract)",
       f"{_paper.MAX_GAIN_OVER_DT_PCT:g} % (the abstract, over DT; Section V-A puts it on the azimuth sweep, paper "
       "Fig. 5 (c), as a gain “than the benchmarks”)", "04_system_settings_omega_max", study=True)
def gain_over_dt_azimuth(r: Results) -> Judgement:
    """Judged on the azimuth sweep, where Section V-A puts the abstract's number (the other sweeps
    have rows of their own)."""
    return _gain_over_dt(r, "omega_max", _paper.MAX_GAIN_OVER_DT_PCT)


@claim("LLM-CRDT over the benchmarks across azimuth angles",
       f"up to {_paper.GAIN_OVER_DT_PCT['omega_max']:g} % (paper Fig. 5 (c), “than the benchmarks”)",
       "04_system_settings_omega_max", study=True)
def gain_over_benchmarks_azimuth(r: Results) -> Judgement:
    """Section V-A's reading of the same number: "than the benchmarks", judged against the strongest
    other method at each point, as the data-amount row is."""
    return _gain_over_dt(r, "omega_max", _paper.GAIN_OVER_DT_PCT["omega_max"], over="benchmarks")


@claim("LLM-CRDT over DT across device counts", f"{_paper.GAIN_OVER_DT_PCT['n_devices']:g} % (paper Fig. 5 (a))",
       "04_system_settings_n_devices", study=True)
def gain_over_dt_devices(r: Results) -> Judgement:
    return _gain_over_dt(r, "n_devices", _paper.GAIN_OVER_DT_PCT["n_devices"], up_to=False)  # "a 29.5% improvement"


@claim("LLM-CRDT over the benchmarks across maximum data amounts",
       f"up to {_paper.GAIN_OVER_DT_PCT['d_max']:g} % (paper Fig. 5 (b), “than the benchmarks”)",
       "04_system_settings_d_max", study=True)
def gain_over_benchmarks_data(r: Results) -> Judgement:
    """Section V-A gives this gain "than the benchmarks", not over DT: it is judged against the
    strongest other method at each point."""
    return _gain_over_dt(r, "d_max", _paper.GAIN_OVER_DT_PCT["d_max"], over="benchmarks")


@claim("LLM-CRDT over DT across heights", f"{_paper.GAIN_OVER_DT_PCT['height']:g} % (paper Fig. 5 (d))",
       "04_system_settings_height", study=True)
def gain_over_dt_height(r: Results) -> Judgement:
    return _gain_over_dt(r, "height", _paper.GAIN_OVER_DT_PCT["height"], up_to=False)  # "surpasses DT by 25%"


@claim("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC", "03_offline_comparison")
def theorem1(r: Results) -> Judgement:
    """Judged on DT against the checkpoint that collected its seed's data, paired by seed on the
    evaluation episodes: the policy Theorem 1 bounds DT by, and the paper's comparison ("SAC, which
    is used to collect the training dataset"). Where page 02 recorded no collecting checkpoints, on DT
    against its own dataset's return (paired where page 03 paired it), and the row says so."""
    r03, r02 = r[OfflineComparisonResults], r.get(BehaviourPoliciesResults)
    m, b = r03.methods, r03.behaviour_dataset
    flown, why = theorem1_words(r02)   # the dataset's own episodes: their collection seeds and mode
    ours = (f"DT {_fmt(m['dt'])} MB/J on the evaluation episodes vs the SAC dataset's own episodes {_fmt(b)} MB/J "
            f"({flown}); the SAC agent's last checkpoint on the evaluation episodes, deterministic: {_fmt(m['sac'])} MB/J")
    collecting = (r02.collecting or {}) if r02 is not None else {}
    sac = collecting.get("sac")
    if sac:  # the policy that collected the data is another checkpoint (review 6, item 1)
        from .behaviour_page import collecting_clause, collector_gains
        ours += f"; {collecting_clause(collecting, 'sac')} MB/J, flown deterministically (its mean action)"
        # a collector no update lifted beyond ±5 % of step 0 is no trained behaviour policy (review 10, B10-1)
        weak = [(s, g, side) for s, st, g, side in collector_gains(sac, (r02.curves or {}).get("sac")) if st > 0 and side <= 0]
        if weak:
            ours += ("; the behaviour policy DT is judged against is, by the ±5 % rule, " + rules.and_list(
                [f"on seed {s} {'level with' if side == 0 else 'below'} the untrained SAC agent ({rules.signed(g)} over its "
                 "step 0)" for s, g, side in weak]))
    paired = (r03.above_own_dataset or {}).get("dt")
    paired = paired if paired and paired.get("n", 0) > 1 else None
    if paired:  # an outcome word like the two comparisons after it (review 8, B-12)
        ours += "; " + comparison_words(m["dt"], b, "DT − its seed's own dataset", paired)
    collected = rules.paired_difference(m["dt"], sac) if sac else None
    name = ("DT − the collecting checkpoint (Theorem 1's behaviour policy, the SAC “which is used to collect the training "
            "dataset”: it decides)")   # not "the paper's comparison" beside the paper's Fig. 4 SAC (review 18, B18-5)
    if collected:  # the paper's comparison (review 7, item 3)
        ours += "; " + comparison_words(m["dt"], sac, name) + f"; it decides as {why}"
    lead = paired_head(m["dt"], sac, name) if collected else paired_head(m["dt"], b, "DT − its own dataset", paired)
    if rules.paired_difference(m["dt"], m["sac"]):
        ours += "; " + comparison_words(m["dt"], m["sac"], "DT − the SAC row of paper Fig. 4 (its last checkpoint, not the collector)")
    gap, gaps = budget_gap(r03, ["dt"], "the main comparison", study=None)
    if gap:
        return Judgement.untested(ours, gap, gaps, lead)
    if collected:
        v, note = paired_equal(collected, sac["mean"], "the collecting checkpoint's mean")
        return Judgement(ours, v, f"judged on DT against the collecting checkpoint (deterministic): {note}", NO_GAPS, lead)
    v, note = dataset_equal(m["dt"], b, paired)
    return Judgement(ours, v, f"page 02 recorded no collecting checkpoint, so judged on DT against its own dataset: {note}",
                     NO_GAPS, lead)


@claim("LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC", "yes (paper Fig. 6 (b))",
       "05_dataset_quality", study=True)
def td3_dataset(r: Results) -> Judgement:
    """Judged across the datasets, paired by seed: each seed's LLM-CRDT on its TD3 data against the
    same seed's LLM-CRDT (equal within the margin), LLM-DT and DT on its SAC data; whether the
    paper's premise (the TD3 data the weaker) holds is said beside it."""
    r05 = r[DatasetQualityResults]
    q, crdt = r05.quality, r05.quality["td3"]["llm_crdt"]
    # each comparison with its outcome and per-seed reading, as the context rows (review 10, B10-3); the
    # equality says on how many seeds it is level
    words = [comparison_words(crdt, q["sac"][m], f"LLM-CRDT(TD3) − {_label(m)}(SAC)")
             + (level_seeds_words(crdt, q["sac"][m]) if m == "llm_crdt" else "") for m in ("llm_crdt", "llm_dt", "dt")]
    itself = rules.paired_difference(crdt, q["sac"]["llm_crdt"])
    lead = "; ".join(paired_head(crdt, q["sac"][m], f"LLM-CRDT(TD3) − {_label(m)}(SAC)") for m in ("llm_crdt", "llm_dt", "dt"))
    r02 = r.get(BehaviourPoliciesResults)
    td3 = ((r02.collecting or {}) if r02 is not None else {}).get("td3")  # which checkpoint flew the TD3 data
    premise = premise_words(r05.dataset_returns, td3).rstrip(".") if r05.dataset_returns else ""
    from .behaviour_page import untrained_seeds   # late: page 02's module loads the pipeline
    # the premise's words name an untrained collector already (review 9, B9-9): the collector clause once
    collector = "" if premise and untrained_seeds(td3) else collector_words(td3)
    ours = "; ".join([*words, *(w for w in (premise[:1].lower() + premise[1:], collector) if w)])
    # the claim is about learning from a trained agent's weaker data: on other data a "held" would test
    # another claim, whatever the budget (review 7, item 6)
    failed = premise_failures(r05.dataset_returns, td3)
    lead = f"the paper's premise fails here ({rules.and_list(failed)}); {lead}" if failed else lead   # B18-4
    fails = (f"the paper's premise fails at this profile: {rules.and_list(failed)}, so these models do not test "
             "the claim") if failed else ""
    gap, gaps = budget_gap(r05, ["llm_crdt", "llm_dt", "dt"], "the dataset study", "dataset",
                           points=[quality_words(d) for d in ("sac", "td3")])
    if gap or fails:
        return Judgement.untested(ours, "; ".join(filter(None, [gap, fails])),
                                  gaps | ({Gap.PREMISE} if fails else set()), lead)
    if itself is None:  # one seed: the equivalence test on the two intervals (overlap never shows equality)
        v, note = equal(crdt, q["sac"]["llm_crdt"]), "no per-seed values: the two intervals decide"
    else:
        v, note = paired_equal(itself, q["sac"]["llm_crdt"]["mean"], "LLM-CRDT(SAC)'s mean")
    beats = [rules.outcome(crdt, q["sac"][m]) for m in ("llm_dt", "dt")]
    return Judgement(ours, NOT_HELD if v == NOT_HELD else verdict(beats + ([] if v == HELD else [0])),
                     f"against itself on SAC: {note}; against LLM-DT and DT on SAC: "
                     + ", ".join(f"{_label(m)} {WORD[o]}" for m, o in zip(("llm_dt", "dt"), beats)), NO_GAPS, lead)


@claim("Below 40 % of the data DT stalls while the LLM variants do not", "yes (paper Fig. 6 (c))", "05_dataset_quality",
       study=True, grid=grids.low_data)
def low_data(r: Results) -> Judgement:
    r05 = r[DatasetQualityResults]
    qn = r05.quantity
    ours = "; ".join(f"{100 * float(f):.0f} %: DT {_fmt(qn[f]['dt'])}, LLM-DT {_fmt(qn[f]['llm_dt'])}, "
                     f"LLM-CRDT {_fmt(qn[f]['llm_crdt'])} MB/J" for f in qn)
    no_grid = grids.low_data({"fractions": list(qn)})
    low = sorted((f for f in qn if float(f) < 0.4), key=float)
    paired = (r05.paired or {}).get("quantity") or {}
    # each comparison the claim makes, paired with its per-seed reading (review 13, B13-1)
    ours += "".join(f"; {comparison_words(qn[f][m], qn[f]['dt'], f'{_label(m)} − DT at {share_words(float(f))}', (paired.get(f) or {}).get(f'{m}-dt'))}"
                    for f in low for m in ("llm_dt", "llm_crdt"))
    if not low:
        return Judgement.untested(ours, no_grid, frozenset({Gap.GRID}))
    gap, gaps = budget_gap(r05, ["llm_crdt", "llm_dt", "dt"], "the dataset study", "dataset",
                           points=[share_words(float(f)) for f in low])
    if gap:
        return Judgement.untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({Gap.GRID} if no_grid else set()))
    # the LLM variants against DT of the same seed on the same share, where page 05 paired them
    outcomes = [paired_outcome(paired[f][f"{m}-dt"], qn[f]["dt"]["mean"]) if f"{m}-dt" in paired.get(f, {})
                else rules.outcome(qn[f][m], qn[f]["dt"]) for f in low for m in ("llm_dt", "llm_crdt")]
    rise = rules.outcome(qn[low[-1]]["dt"], qn[low[0]]["dt"])
    if len(low) > 1:  # DT rising across the low shares goes against its stall
        outcomes.append(-1 if rise == 1 else 0)
    note = (f"the LLM variants against DT at {grids.pct(low)}: {_tally(outcomes[:2 * len(low)], 'comparisons')}"
            + (f"; judged without DT's stall: {no_grid}" if no_grid else
               f"; DT from {grids.pct(low[:1])} to {grids.pct(low[-1:])}: {WORD[rise]}"))
    return Judgement(ours, verdict(outcomes), note, frozenset({Gap.GRID}) if no_grid else NO_GAPS)


@claim(ORDER_CLAIM, "yes (paper Fig. 6 (c): “consistently outperforms both LLM-DT and DT across all settings”)",
       "05_dataset_quality", study=True)
def quantity_order_claim(r: Results) -> Judgement:
    return quantity_order(r[DatasetQualityResults])


@claim("The LP relaxation of the slot's matching attains the matching's optimum (Remark 1)",
       "equal optima: the LP's constraint matrix is totally unimodular (paper Remark 1)", "01_system_model")
def remark1(r: Results) -> Judgement:
    """Judged on page 01's check: the LP route of Algorithm 1 (HiGHS, its vertex rounded to a matching)
    against the Hungarian algorithm on random instances; equal optima to within
    :data:`~uavdc_core.report.rules.REMARK1_TOLERANCE_MB` hold."""
    r01 = r[SystemModelResults]
    gap = r01.lp_hungarian_max_gap
    if gap is None or not r01.allocator_check:
        return Judgement.untested("–", "page 01 wrote no LP-against-Hungarian check", NO_GAPS)
    sizes = ", ".join(k.replace("x", " × ") for k in r01.allocator_check)
    ours = (("the LP's and the Hungarian algorithm's optimal values agree to the last bit" if gap == 0 else
             f"largest gap between the LP's and the Hungarian algorithm's optimal values: {gap:.1e} MB")
            + f", over the system model page's random instances of N × M = {sizes}")
    held = gap <= rules.REMARK1_TOLERANCE_MB
    return Judgement(ours, HELD if held else NOT_HELD,
                     "equal on every instance solved: a numerical check of the Remark on random instances, not a proof"
                     if held else f"the LP's optimum differs from the matching's by more than "
                                  f"{rules.REMARK1_TOLERANCE_MB:.1e} MB", NO_GAPS)


@claim(f"The optimal scheduler beats the baselines (by up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} %)",
       f"up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} % (paper Fig. 7)", "06_scheduler_comparison")
def scheduler(r: Results) -> Judgement:
    # Judged at the main comparison's system and at page 06's contended point (fewer RBs: issue 31), the flight
    # policy the main comparison's LLM-CRDT with its budget check, on Algorithm 1 - each baseline of the same model
    # on the same episodes (paired per training seed); the sweep's gains are shown beside it.
    r06 = r[SchedulerComparisonResults]
    paired = r06.table_i_paired["llm_crdt"]
    sweep = [g for d in r06.gain_pct.values() for g in d.values() if g is not None]
    best = max(paired, key=lambda s: paired[s]["gain_pct"]["mean"])
    # each baseline's outcome (its paired difference against its own mean, Table I's results, as the margin
    # reads it) and seeds, as page 06 reads them (review 10, B10-3)
    # with each baseline's range over page 06's sweep beside the point judged: the paper's "up to" is a sweep's
    # maximum (review 15, B15-8)
    words, outcomes = scheduler_words(paired, r06.table_i, SCHEDULER_NAMES, r06.gain_pct, r06.parameter or "n_devices")
    # the lead stands without the fold (review 20, B20-1)
    paper = rules.magnitude_words(_paper.SCHEDULER_MAX_GAIN_PCT, paired[best]["gain_pct"],
                                  f"over {SCHEDULER_NAMES[best]}, the baseline it beats by most at this point",
                                  other_system=pages.measured_elsewhere(r06), ends_only=True)
    # the paper's number said once, in the lead (its ends given there: B21-1), not again in the fold (B21-2)
    ours = f"{_system_of(r06)}, LLM-CRDT flying, Algorithm 1's paired gain: " + "; ".join(words)
    lead = scheduler_lead(paired, outcomes, SCHEDULER_NAMES, paper)
    at_m = contended_point(r06, pages.measured_elsewhere(r06))
    if at_m:
        ours, lead, outcomes = ours + at_m.ours, lead + at_m.lead, outcomes + at_m.outcomes
    gap, gaps = budget_gap(r[OfflineComparisonResults], ["llm_crdt"], "the main comparison", study=None)
    if gap:
        return Judgement.untested(ours, gap, gaps, lead)
    contention, own = r06.rb_contention, r06.rb_contention_llm_crdt
    return Judgement(ours, verdict(outcomes),
            f"against the baselines: {_tally(outcomes, at_m.tally if at_m else 'baselines')}; "
            + (f"the device-count sweep (not judged): {rules.signed(min(sweep))} to {rules.signed(max(sweep))}"
               if sweep else "the device-count sweep has no gain")
            + (f"; more covered devices than RBs in {100 * contention['share_contended']:.1f} % of the planner's "
               "slots" if contention else "")
            + (f" and {100 * own['share_contended']:.1f} % of LLM-CRDT's" if contention and own else "")
            + (at_m.note if at_m else ""), NO_GAPS, lead)


_T2 = _paper.TABLE_II


@claim("A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16",
       f"r = 0: {_T2[0].efficiency:.2f}, r = 16: {_T2[16].efficiency:.2f}, full fine-tuning: "
       f"{_T2['full'].efficiency:.2f} MB/J "
       "(paper Table II, GPT-2)",
       "07_lora_rank", study=True, grid=grids.lora)
def lora(r: Results) -> Judgement:
    r07 = r[LoraRankResults]
    e = r07.efficiency
    small = [k for k in e if k not in ("0", "full")]
    below = rules.below_on_every_seed(e, [k for k in e if k != "0"], "0") if "0" in e else ""  # full fine-tuning too
    top, lead = (small_rank_words(e, max(small, key=lambda k: e[k]["mean"]), head) if small else "" for head in (0, 1))
    ours = ", ".join(f"r = {k}: {_fmt(e[k])}" if k != "full" else f"full fine-tuning: {_fmt(e[k])}" for k in e) \
        + " MB/J" + "".join(f"; {w}" for w in (below, top) if w) \
        + _table_ii_words(e, other_system=pages.measured_elsewhere(r07))
    no_grid = grids.lora({"lora_ranks": list(e)})
    if "0" not in e or "full" not in e or not small:
        return Judgement.untested(ours, no_grid, frozenset({Gap.GRID}), lead)
    gap, gaps = budget_gap(r07, ["llm_crdt"], "the LoRA-rank study", "lora")
    if gap:
        return Judgement.untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({Gap.GRID} if no_grid else set()),
                                  lead)
    best = max(small, key=lambda k: e[k]["mean"])
    outcomes = [rules.outcome(e[best], e["0"]), rules.outcome(e[best], e["full"])]
    # "little gain beyond r = 16": each larger rank's paired gain over r = 16 (rules.no_gain_outcome)
    beyond = {k: rules.no_gain_outcome(e[k], e["16"]) for k in small if "16" in e and int(k) > 16}
    return Judgement(ours, verdict(outcomes + list(beyond.values())),
            f"best small rank: r = {best}, against r = 0 and full fine-tuning: {_tally(outcomes, 'comparisons')}; "
            + (f"judged on its first half only: {no_grid}" if not beyond else "beyond r = 16, each rank's paired gain "
               "over r = 16: " + ", ".join(f"r = {k} {NO_GAIN_WORDS[o]}" for k, o in beyond.items())),
            frozenset({Gap.GRID}) if no_grid else NO_GAPS, lead)


@claim("Longer contexts help, saturating near K = 20", "yes (paper Fig. 8)", "08_context_and_backbone",
       study=True, grid=grids.context)
def context_length(r: Results) -> Judgement:
    r08 = r[ContextBackboneResults]
    eff, layers, ks, k_ref = _smollm2_grid(r08)
    no_grid = grids.context({"context_lens": ks})
    if len(ks) < 2:
        return Judgement.untested("–", no_grid, frozenset({Gap.GRID}))
    # each depth's means along K (each with its interval, in MB/J: review 14, B14-5), then its paired comparison with
    # its outcome and per-seed reading, as the backbone row gives its own: a mean over depths leaves the seeds'
    # disagreement to the reader (review 9, B9-6)
    ours = "at each depth, the means by K" + (f" and K = {k_ref} − K = {ks[0]}" if k_ref != ks[0] else "") + ": " + "; ".join(
        f"{layer_words(n)}: " + " → ".join(f"K = {k} {_fmt(eff[(n, k)])}" for k in ks) + " MB/J" + (
            ", " + comparison_words(eff[(n, k_ref)], eff[(n, ks[0])], f"K = {k_ref} − K = {ks[0]}") if k_ref != ks[0]
            else "") for n in layers)
    gap, gaps = budget_gap(r08, ["llm_crdt"], "the context and backbone study", "context")
    if gap:
        return Judgement.untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({Gap.GRID} if no_grid else set()))
    rising = [rules.outcome(eff[(n, k_ref)], eff[(n, ks[0])]) for n in layers]
    # "saturating near K = 20": each longer K's paired gain over K = 20, depth by depth (rules.no_gain_outcome)
    flat = {(n, k): rules.no_gain_outcome(eff[(n, k)], eff[(n, k_ref)]) for n in layers for k in ks if k > k_ref}
    return Judgement(ours, verdict(rising + list(flat.values())),
                     f"K = {k_ref} against K = {ks[0]}, per depth: {', '.join(WORD[o] for o in rising)}; "
                     + (f"judged without its saturation: {no_grid}" if not flat else f"beyond K = {k_ref}, the paired "
                        f"gain over K = {k_ref}: " + ", ".join(f"{layer_words(n)}, K = {k} {NO_GAIN_WORDS[o]}"
                                                              for (n, k), o in flat.items())),
                     frozenset({Gap.GRID}) if no_grid else NO_GAPS)


@claim("Larger backbones help", "yes (paper Fig. 8, Table III)", "08_context_and_backbone", study=True,
       grid=grids.depth)
def backbone_depth(r: Results) -> Judgement:
    r08 = r[ContextBackboneResults]
    eff, layers, ks, k_ref = _smollm2_grid(r08)
    no_grid = grids.depth({"backbone_layers": layers})
    if no_grid:
        return Judgement.untested("–", no_grid, frozenset({Gap.GRID}))
    # Fig. 8 claims the order at every K ("consistently"): each K is one comparison (review 7, item 8)
    deep, shallow = layers[-1], layers[0]
    at = [k for k in ks if (deep, k) in eff and (shallow, k) in eff]
    ours = f"{layer_words(shallow)} → {layer_words(deep)}, at each K: " + "; ".join(
        f"K = {k}: {_fmt(eff[(shallow, k)])} → {_fmt(eff[(deep, k)])} MB/J, " + comparison_words(
            eff[(deep, k)], eff[(shallow, k)], f"{layer_words(deep)} − {layer_words(shallow)}") for k in at)
    # the rest of the grid rule is the rules table's "held" (a claim across a grid), not said again (review 22, B22-1)
    rule = "across the Ks, as the rules table reads a grid: held only if the deepest backbone lies above the shallowest at every K"
    gap, gaps = budget_gap(r08, ["llm_crdt"], "the context and backbone study", "context")
    if gap:
        return Judgement.untested(ours, f"{gap}; {rule}", gaps)
    bigger = [rules.outcome(eff[(deep, k)], eff[(shallow, k)]) for k in at]
    return Judgement(ours, verdict(bigger), "the deepest backbone against the shallowest, per K: "
                     + ", ".join(f"K = {k} {WORD[o]}" for k, o in zip(at, bigger)) + f"; {rule}")


@claim("Efficiency rises then falls with height", "yes (paper Fig. 5 (d))", "04_system_settings_height",
       study=True, grid=grids.height)
def height(r: Results) -> Judgement:
    res = r[SystemSettingsResults, "04_system_settings_height"]
    h = res.methods["llm_crdt"]
    vals = sorted(h, key=float)  # a curve's shape reads its points in order of height
    ours = (", ".join(f"{rules.point_words('height', v)}: {_fmt(h[v])}" for v in vals) + " MB/J; judged on LLM-CRDT's "
            f"curve alone, where the paper says all methods; every method's, each step read by the ±5 % margin by "
            f"the means and seed by seed: {rules.shapes_words(res.methods, _label)}")
    no_grid = grids.height({"height": vals})
    if no_grid:
        return Judgement.untested(ours, no_grid, frozenset({Gap.GRID}))
    outcomes = peak_outcomes(h, vals)
    gap, gaps = budget_gap(res, ["llm_crdt"], "the height sweep", "sweeps")
    if gap:   # what the rule would read, not the shape by the means the fold and the page give (review 19, B19-2)
        return Judgement.untested(ours, f"by its rule (“rises then falls” in the claims page's rules table) it would read "
                                        f"{verdict(outcomes)}; but {gap}", gaps,   # the rule said there once (B21-4)
                                  peak_lead(h, vals))
    return Judgement(ours, verdict(outcomes), HEIGHT_RULE, NO_GAPS, peak_lead(h, vals))


def judge(c: Claim, results: Results, cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> ClaimRow:
    """One claim's row; "not tested" only for a page that has not run, a point the profile does not
    measure, or a model not at its plateau, and then the row names the profile that tests it."""
    try:
        j = c.fn(results)
    except Missing as e:
        j = Judgement.untested("–", not_run(f"page {e} has not run", results.profile, cost), NO_GAPS)
    else:
        if j.gaps:
            j = Judgement(j.ours, j.verdict, f"{j.note}; {where_tested(c, j.gaps, results.profile, results.sections(), cost)}",
                          lead=j.lead)
    return _row(c.text, c.paper, j.ours, j.verdict, j.note, c.page, lead=j.lead)


def claims_table(profile: str, cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> list[ClaimRow]:
    """One row per claim of the paper (:data:`CLAIMS`), the ceiling audit and our own context rows,
    from ``results/<profile>/*``.

    :param cost: jobs and core-hours of a profile's whole book (default: :func:`plan_cost`, the
        plan of this cache), named by every claim this build cannot judge.
    """
    results = Results(profile)
    rows = [judge(c, results, cost) for c in CLAIMS]
    rows += ceiling_rows(results.get(SystemModelResults), results.get(OfflineComparisonResults),
                         results.get(LoraRankResults))
    rows += context_rows(results.get(OfflineComparisonResults), results.get(BehaviourPoliciesResults))
    # A row that could not be measured says which build would measure it, and its cost.
    return [r if r.verdict != NOT_TESTED or "profile" in r.note else
            r.with_note(not_run(r.note.removesuffix(" at this profile"), profile, cost)) for r in rows]

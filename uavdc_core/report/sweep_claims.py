"""The rows of the claims page (:mod:`uavdc_core.report.claims`) on LLM-CRDT's gain across one sweep of
the paper's Fig. 5: the per-seed gain at every point, the paper's number against ours, and the verdict
read at every point of the sweep."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from . import pages, rules
from .claim_words import (critic_share_words, label, paper_pairs_words, paper_seeds_words, shortfall_words, sweep_words,
                          tally)
from .results import Results, SystemSettingsResults
from .row_leads import point_gains_lead
from .verdicts import NO_GAPS, Gap, Judgement, verdict
from .where_tested import budget_gap

__all__ = ["SWEEP_NAME", "sweep_gain"]

SWEEP_NAME = {"n_devices": "device-count sweep (paper Fig. 5 (a))", "d_max": "data-amount sweep (paper Fig. 5 (b))",
              "omega_max": "azimuth sweep (paper Fig. 5 (c))", "height": "height sweep (paper Fig. 5 (d))"}
"""Each sweep of Fig. 5 as a row names it (the page that measures it is ``04_system_settings_<sweep>``)."""


def sweep_gain(r: Results, sweep: str, paper_pct: float, over: str = "dt", up_to: bool = True) -> Judgement:
    """A gain of LLM-CRDT over DT on one sweep of Fig. 5 (``over="benchmarks"``: over the strongest
    other method at each point, where the paper says "than the benchmarks"): ours is the range of the
    per-seed gain over every point and the paper's number against our interval at our point of largest
    gain; the verdict reads every point of the sweep. For an "up to" the seeds are set against the
    paper's number at that point; for a number the paper states of the whole sweep (``up_to=False``,
    "surpasses DT by 25%"), every (point, seed) pair of the sweep is (review 9, B9-7): our point of
    largest gain is the reading most favourable to ours, and a seed below it elsewhere must show."""
    res = r[SystemSettingsResults, f"04_system_settings_{sweep}"]
    ref, gains = rules.sweep_gains(res.methods, res.gain_over_dt_pct, over)
    if not gains:
        return Judgement.untested("–", f"no sweep value has both LLM-CRDT and {'DT' if over == 'dt' else 'another method'}",
                                  frozenset({Gap.GRID}))
    best, crdt = rules.largest(gains), res.methods["llm_crdt"]
    against = "DT" if over == "dt" else "the strongest other method at each point (" + ", ".join(
        f"{label(ref[v]['method'])} at {rules.point_words(sweep, v)}" for v in sorted(gains, key=float)) + ")"
    paper_seeds = (paper_seeds_words(crdt[best], ref[best], paper_pct, gains[best][0], res.seeds) if up_to else
                   paper_pairs_words({v: crdt[v] for v in gains}, ref, paper_pct, sweep, res.seeds))
    at, who = f"at {rules.point_words(sweep, best)}", "DT" if over == "dt" else "the strongest other method"
    ours = (f"the {SWEEP_NAME[sweep]}, LLM-CRDT over {against}, paired by seed: {sweep_words(res, sweep, gains)}"
            + rules.seeds_words(gains[best][0], crdt[best], ref[best], at) + paper_seeds)
    # what the verdict reads, every point's paired gain, and the paper's number against ours, first (review 17, B17-3);
    # the lead stands without the fold: it says where ours was measured, as the fold's first clause does (B20-1);
    # the fold holds what else the row measured, not the lead's paper clause again (review 21, B21-2)
    lead = point_gains_lead(gains, sweep, who, rules.magnitude_words(paper_pct, gains[best][0], at, ends_only=True,
                                                                     other_system=pages.measured_elsewhere(res)))
    # every point's seeds, not only the best point's, by the one per-seed rule (review 7, item 4)
    pairs = rules.pairs_words(crdt, ref, "LLM-CRDT", who)
    short = shortfall_words({sweep: res}) if over == "benchmarks" else critic_share_words(res.methods, sweep)
    ours += "".join(f"; {w}" for w in (pairs, short) if w)
    checked = ["llm_crdt", "dt"] if over == "dt" else ["llm_crdt", *sorted({ref[v]["method"] for v in gains})]
    gap, gaps = budget_gap(res, checked, f"the {SWEEP_NAME[sweep]}", "sweeps")
    if gap:
        return Judgement.untested(ours, gap, gaps, lead)
    outcomes = [o for _, o in gains.values()]
    return Judgement(ours, verdict(outcomes, "some"), f"per point: {tally(outcomes)}", NO_GAPS, lead)

"""Review 10's findings on the sweep pages, page 03's critic-greedy closing, the forest caption and page 01's
unit paragraph: the critic's share read seed by seed where its interval is undecided (B10-2), the paper's
sweep gain stored under a name that says what it is over (B10-8 a), the greedy closing that agrees with
the seeds (B10-8 b), the forest caption's "up to" (B10-8 c) and no unmeasured claim under 8·10⁶ bits (B10-7)."""
import json
from pathlib import Path
from types import SimpleNamespace

from uavdc_core.report import offline_comparison, study_pages
from uavdc_core.report.results import SystemSettingsResults
from uavdc_core.sim.evaluation import mean_ci

import test_review9_p03 as p03

ROOT = Path(__file__).resolve().parents[1]


def _s(values: list[float]) -> dict:
    return {**mean_ci(values), "values": values}


def _sweep(crdt_08: list[float], llm_08: list[float]) -> dict:
    """An azimuth sweep's results: DT far below; LLM-CRDT and LLM-DT level at 1.0 rad, and at 0.8 rad as given."""
    return {"sweep": "omega_max", "methods": {
        "dt": {"0.8": _s([0.05, 0.05]), "1.0": _s([0.05, 0.05])},
        "llm_dt": {"0.8": _s(llm_08), "1.0": _s([0.200, 0.201])},
        "llm_crdt": {"0.8": _s(crdt_08), "1.0": _s([0.200, 0.201])}}}


def test_an_undecided_critic_share_is_read_seed_by_seed():
    # page 04's recorded ω_max = 0.8 rad, rounded: −4.2 % and −0.0 %, an interval wide against the margin
    text = study_pages.over_dt_words(_sweep([0.1172, 0.06909], [0.1224, 0.0691]))
    assert "at ω_max = 1.0 rad only" in text and "so by the intervals the critic's share" in text
    assert "at ω_max = 0.8 rad −4.2 %, −0.0 %: level on every seed (each seed's own gain inside ±5 %)" in text
    assert ", though paired by seed undecided (" in text and "changing nothing" not in text
    assert "over all 2 points, LLM-CRDT against LLM-DT, per (point, seed) pair: above 0, level 4, below 0 (of 4)" in text
    # one seed lifted beyond the margin: counted above, and no "changing nothing"
    lifted = study_pages.over_dt_words(_sweep([0.1300, 0.06909], [0.1224, 0.0691]))
    assert "at ω_max = 0.8 rad +6.2 %, −0.0 %: above on 1 of 2 seeds" in lifted
    assert "changing nothing" not in lifted and "above 1, level 3, below 0 (of 4)" in lifted
    # every interval within the margin: the gain is LLM-DT's, no per-seed clause needed
    level = study_pages.over_dt_words(_sweep([0.2000, 0.2010], [0.2000, 0.2010]))
    assert "at every point" in level and "Seed by seed (each seed's own gain" not in level


def test_the_paper_sweep_gain_is_stored_with_what_it_is_over():
    from uavdc_core.pipeline import studies
    from uavdc_core.profiles import load_profile
    prof = load_profile("smoke")
    methods = studies.study_config(prof).sweep_methods
    one = {"mean": 0.1, "values": [0.1, 0.1]}
    s = SimpleNamespace(profile=prof, sweep="d_max", values=[20, 30], summary={v: dict.fromkeys(methods, one)
                        for v in (20, 30)}, refs={20: {}, 30: {}}, check=None)
    data = study_pages.sweep_results(s).data()
    assert data["paper_sweep_gain_pct"] == 25.0 and data["paper_sweep_gain_over"] == "benchmarks"
    assert "paper_gain_over_dt_pct" not in data
    # a file written before the rename still loads, under the new name
    old = {k: v for k, v in data.items() if not k.startswith("paper_sweep")} | {"paper_gain_over_dt_pct": 36.7}
    r = SystemSettingsResults.from_dict(old)
    assert r.paper_sweep_gain_pct == 36.7 and r.paper_sweep_gain_over is None
    assert "paper_gain_over_dt_pct" not in r.origin_keys


def test_the_greedy_closing_agrees_with_the_seeds_near_the_data():
    text = offline_comparison.greedy_text(SimpleNamespace(records=p03.RECORDS, greedy=p03._greedy(
        {0: p03.SEED_0, 1: p03.SEED_1}))).markdown
    closing = text[text.index(" So "):]
    assert closing.startswith(" So the intervals show no failure of the ranking near the data, but the seeds show it "
                              "failing there on 1 of 2 seeds at every spread and improving on the data on no seed at "
                              "any spread: that such a failure limits what eq. (25) can do is not ruled out")
    assert "So no interval shows" not in text and "critic term's share of its MSE term's force, given with the critic's effect above" in closing
    # no seed below near the data: neither reading shows the ranking failing there
    up = {b: {sp: per["0.0"] * (1.0 if sp in ("0.0", "uniform") else 1.02) for sp in per} for b, per in p03.SEED_1.items()}
    up0 = {b: {sp: per["0.0"] * (1.0 if sp in ("0.0", "uniform") else 1.02) for sp in per} for b, per in p03.SEED_0.items()}
    for b in (up, up0):
        b["behaviour"]["uniform"] = 0.3 * b["behaviour"]["0.0"]
    held = offline_comparison.greedy_text(SimpleNamespace(records=p03.RECORDS, greedy=p03._greedy({0: up0, 1: up}))).markdown
    assert "So neither the intervals nor the seeds show a failure of the ranking near the data" in held


def test_the_forest_caption_says_which_numbers_are_up_tos():
    from uavdc_core.report import forest
    caption = forest._caption([], [], [], "smoke")
    assert "as the claims table's “up to” reads it" not in caption
    assert ("as the claims table reads the paper's number there (for an “up to”, and for a number the paper states "
            "of a whole sweep") in caption


def test_page_01_claims_nothing_unmeasured_under_8_10_6_bits():
    nb = json.loads((ROOT / "notebooks" / "01_system_model.ipynb").read_text())
    md = " ".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    assert "no policy comes near" not in md and "2.30 MB/J" not in md
    assert "The claims page's ceiling audit computes the\nhover-aware ceiling of Table I's system under both readings" in md

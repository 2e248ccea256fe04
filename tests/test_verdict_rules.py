"""The claims page's verdict rules (issues 31 and 32), each on synthetic records built to break it:
the "no effect beyond 5 %" verdict, the paper's magnitude against our interval, the range of an "up
to" row, the azimuth row judged on its own sweep, Remark 1's row, the rules table and the cost
said once."""
from __future__ import annotations

import pytest

from uavdc_core.pipeline.experiments import PLATEAU_MARGIN
from uavdc_core.report import rules
from uavdc_core.report.verdicts import (EQUAL_MARGIN, HELD, INCONCLUSIVE, NO_EFFECT, NOT_HELD, NOT_TESTED, VERDICTS,
                                        WITHIN, compare, paired_outcome, verdict)
from uavdc_core.sim.evaluation import mean_ci

ABSTRACT = "LLM-CRDT up to 36.7 % more efficient than DT (the abstract)"
DEVICES = "LLM-CRDT over DT across device counts"
CRITIC = "Critic regularisation helps: LLM-CRDT above LLM-DT"
REMARK1 = "The LP relaxation of the slot's matching attains the matching's optimum (Remark 1)"
SCHEDULER = "The optimal scheduler beats the baselines (by up to 55 %)"


def seeds(*values):
    return mean_ci(list(values))


def _costs(profile):
    return {"syn": (12, 0.5), "cpu": (121, 1.5), "full": (695, 65.0), "paper": (695, 50928.6)}.get(profile)


def _main_page(llm_dt=(2.0, 2.1, 1.9), paired=(0.004, 0.05, -0.042), plateau=True, system=None):
    """Page 03's results: LLM-DT and LLM-CRDT - LLM-DT per seed."""
    methods = {m: seeds(1.0, 1.1, 0.9) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt")}
    methods["llm_dt"] = seeds(*llm_dt)
    methods["llm_crdt"] = seeds(*(a + d for a, d in zip(llm_dt, paired)))
    return {"methods": methods, "behaviour_dataset": seeds(1.0, 1.1, 0.9), "upper_bound": 2.5,
            "budget_check": {m: {"at_plateau": plateau} for m in methods},
            "paired": {"llm_crdt-llm_dt": seeds(*paired)},
            "reference": {"planner": seeds(2.0, 2.1, 2.2), "random": seeds(0.2, 0.3, 0.1)},
            "profile_sections": {"system": {} if system is None else system, "studies": {"overrides": {}}}}


def _sweep(points: dict[str, tuple[list[float], list[float]]], plateau=True, system=None):
    """A sweep page: at each point, LLM-CRDT's and DT's per-seed scores."""
    crdt = {v: seeds(*a) for v, (a, _) in points.items()}
    dt = {v: seeds(*b) for v, (_, b) in points.items()}
    return {"methods": {"llm_crdt": crdt, "dt": dt},
            "gain_over_dt_pct": {v: 100 * (crdt[v]["mean"] / dt[v]["mean"] - 1) for v in points},
            "budget_check": {m: {"at_plateau": plateau, "not_at_plateau": [] if plateau else list(points)}
                             for m in ("llm_crdt", "dt")},
            "profile_sections": {"system": {} if system is None else system, "studies": {"overrides": {}}}}


def _rows(tmp_path, monkeypatch, pages: dict) -> dict:
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    for page, data in pages.items():
        save_results(page, "syn", data)
    return {r.claim: r for r in claims_table("syn", cost=_costs)}


# -- the margin: "did not hold: no effect beyond 5 %" ------------------------------------------------
def test_the_margin_is_the_budget_checks_and_names_the_verdict():
    assert EQUAL_MARGIN == PLATEAU_MARGIN
    assert NO_EFFECT == f"did not hold: no effect beyond {100 * PLATEAU_MARGIN:g} %" and NO_EFFECT in VERDICTS


def test_a_paired_interval_inside_the_margin_is_no_effect():
    ref = 2.0                                                            # the margin is 0.1 MB/J
    assert paired_outcome({"mean": 0.004, "ci95": 0.079}, ref) == WITHIN
    assert paired_outcome({"mean": 0.004, "ci95": 0.095}, ref) == WITHIN
    assert paired_outcome({"mean": 0.004, "ci95": 0.097}, ref) == 0      # reaches beyond the margin
    assert paired_outcome({"mean": 0.05, "ci95": 0.01}, ref) == WITHIN   # above zero, but less than 5 %
    assert paired_outcome({"mean": 0.3, "ci95": 0.1}, ref) == 1
    assert paired_outcome({"mean": -0.3, "ci95": 0.1}, ref) == -1
    assert paired_outcome({"mean": 0.0, "ci95": float("nan")}, ref) == 0  # one seed: unknown


def test_verdicts_with_the_margin():
    assert verdict([WITHIN]) == NO_EFFECT
    assert verdict([1, WITHIN]) == NO_EFFECT             # "beats every one": one it does not beat by 5 %
    assert verdict([WITHIN, -1]) == NOT_HELD             # against it wins
    assert verdict([1, 1]) == HELD and verdict([1, 0]) == INCONCLUSIVE
    assert verdict([WITHIN, WITHIN], "some") == NO_EFFECT    # "up to": every point within the margin
    assert verdict([WITHIN, 1], "some") == HELD
    assert verdict([WITHIN, 0], "some") == INCONCLUSIVE


def test_the_critic_row_says_no_effect_when_its_paired_interval_fits_the_margin(tmp_path, monkeypatch):
    """Issue 31: +0.004 +- 0.079 MB/J, paired over 3 seeds, is no effect beyond 5 % of LLM-DT's 2.0."""
    paired = (0.004, 0.03, -0.022)
    d = seeds(*paired)
    assert abs(d["mean"]) + d["ci95"] < 0.1 and d["low"] < 0 < d["high"]     # spans zero, inside the margin
    row = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page(paired=paired)})[CRITIC]
    assert row.verdict == NO_EFFECT and "within ±5 % of LLM-DT's mean (±0.100 MB/J)" in row.note
    # the same difference beside an LLM-DT four times smaller: the margin is 0.025, the interval wider
    row = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page(llm_dt=(0.5, 0.52, 0.48),
                                                                          paired=paired)})[CRITIC]
    assert row.verdict == INCONCLUSIVE


# -- paired intervals decide ------------------------------------------------------------------------
def test_the_paired_interval_decides_where_seeds_are_shared():
    a, b = seeds(1.5, 1.0, 2.0), seeds(1.25, 1.0 / 1.2, 2.0 / 1.2)   # 20 % above on every seed, wide intervals
    assert compare(a, b) == 0 and rules.outcome(a, b) == 1
    # each seed's difference in % of the reference's mean (1.25): the mean is the ratio of the means
    assert rules.seed_gain(a, b)["values"] == pytest.approx([20.0, 40 / 3, 80 / 3])
    assert rules.seed_gain(a, b)["mean"] == pytest.approx(100 * (a["mean"] / b["mean"] - 1))
    assert rules.outcome({"mean": 1.5, "ci95": 0.1}, {"mean": 1.0, "ci95": 0.1}) == 1   # no values: disjoint
    assert rules.outcome({"mean": 1.5, "ci95": 0.3}, {"mean": 1.0, "ci95": 0.3}) == 0


# -- the paper's magnitude against ours -------------------------------------------------------------
def test_paper_position_against_our_interval():
    s = {"mean": 10.0, "ci95": 5.0}
    assert rules.paper_position(12.0, s) == "inside"
    assert rules.paper_position(29.5, s) == "above"
    assert rules.paper_position(2.0, s) == "below"
    assert rules.paper_position(10.0, {"mean": 10.0, "ci95": float("nan")}) is None
    words = rules.magnitude_words(29.5, s, "at N = 50")
    assert words == "the paper's 29.5 % lies above our 95 % interval at N = 50 (+5.0 to +15.0 %)"


def test_an_up_to_row_shows_the_range_of_every_point_and_places_the_paper_number(tmp_path, monkeypatch):
    """Issue 32 item 2: the smallest and the largest gain, the negative point included; the paper's
    29.5 % against our interval at the point of largest gain."""
    sweep = _sweep({"10": ([0.91, 0.90, 0.92], [1.0, 1.0, 1.0]),      # about -9 %: a negative point
                    "50": ([1.50, 1.52, 1.48], [1.0, 1.01, 0.99])})   # about +50 %, narrow
    row = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page(),
                                        "04_system_settings_n_devices": sweep})[DEVICES]
    lo, hi = (rules.seed_gain(sweep["methods"]["llm_crdt"][v], sweep["methods"]["dt"][v]) for v in ("10", "50"))
    assert f"from {lo['mean']:+.1f} % (N = 10) to {hi['mean']:+.1f} % (N = 50), 2 points".replace("-", "−") in row.ours
    assert "the paper's 29.5 % lies below our 95 % interval at N = 50" in row.lead
    assert row.verdict == NOT_HELD and "above 1" in row.note and "below 1" in row.note   # a point against it
    # a paper figure inside our interval says so
    sweep = _sweep({"50": ([1.2, 1.4, 1.3], [1.0, 1.0, 1.0])})
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": sweep})[DEVICES]
    assert "the paper's 29.5 % lies inside our 95 % interval at N = 50" in row.lead


def test_an_up_to_row_at_another_system_says_so(tmp_path, monkeypatch):
    points = {"20": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99])}
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": _sweep(points, system={"n_devices": 20})})[DEVICES]
    assert row.ours.count("at this build's system, not Table I's") == 1
    assert "not the paper's Table I" not in row.ours  # said once, by the range (review 2: it was said twice)
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": _sweep(points)})[DEVICES]
    assert "at Table I's system" in row.ours and "not the paper's Table I" not in row.ours


def test_an_up_to_claim_with_every_point_within_the_margin_is_no_effect(tmp_path, monkeypatch):
    sweep = _sweep({"10": ([1.01, 1.0, 0.99], [1.0, 1.0, 1.0]), "50": ([1.02, 1.01, 1.0], [1.0, 1.0, 1.0])})
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": sweep})[DEVICES]
    assert row.verdict == NO_EFFECT and "within ±5 % 2" in row.note


# -- the 36.7 % row: judged on the sweep its note names ---------------------------------------------
def test_the_abstract_row_is_judged_on_the_azimuth_sweep_alone(tmp_path, monkeypatch):
    """Issue 32 item 9: the row sits on the azimuth page; its verdict and note judge that sweep, and
    the other sweeps, which have rows of their own, are not in it (review 4, item 8)."""
    from uavdc_core.report.claims import CLAIMS
    assert next(c for c in CLAIMS if c.text == ABSTRACT).page == "04_system_settings_omega_max"
    good = {"0.8": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99])}
    pages = {"04_system_settings_omega_max": _sweep(good),
             "04_system_settings_n_devices": _sweep({"10": ([0.5, 0.5, 0.5], [1.0, 1.0, 1.0])}, plateau=False)}
    row = _rows(tmp_path, monkeypatch, pages)[ABSTRACT]
    assert row.verdict == HELD, row                        # the device-count sweep's plateau does not decide it
    assert row.ours.startswith("the azimuth sweep")
    assert "device-count" not in row.ours
    assert "the paper's 36.7 % lies" in row.lead and "at ω_max = 0.8" in row.ours
    pages["04_system_settings_omega_max"] = _sweep(good, plateau=False)
    row = _rows(tmp_path, monkeypatch, pages)[ABSTRACT]
    assert row.verdict == NOT_TESTED and "not at plateau in the azimuth sweep" in row.note
    assert "device-count" not in row.note


# -- Remark 1 ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("gap,expected", [(0.0, HELD), (1e-12, HELD), (0.3, NOT_HELD)])
def test_remark_1_is_judged_on_page_01s_lp_against_hungarian_check(tmp_path, monkeypatch, gap, expected):
    page01 = {"table1_ceiling": {"mean": 2.384, "min": 2.35, "max": 2.44}, "lp_hungarian_max_gap": gap,
              "allocator_check": {"100x10": {"max_gap": gap}, "5x10": {"max_gap": 0.0}}}
    row = _rows(tmp_path, monkeypatch, {"01_system_model": page01})[REMARK1]
    assert row.verdict == expected and row.page == "01_system_model"
    said = "agree to the last bit" if gap == 0 else f"{gap:.1e} MB"   # not "a gap of 0.0e+00 MB"
    assert said in row.ours and "100 × 10, 5 × 10" in row.ours and "0.0e+00" not in row.ours


def test_remark_1_is_not_tested_without_page_01(tmp_path, monkeypatch):
    row = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page()})[REMARK1]
    assert row.verdict == NOT_TESTED and "01_system_model" in row.note


# -- the scheduler's 55 % and Table II's numbers ----------------------------------------------------
def test_the_scheduler_row_places_the_papers_55_percent(tmp_path, monkeypatch):
    from uavdc_core.pipeline.studies import scheduler_gains
    t1 = {"optimal": {"llm_crdt": seeds(1.5, 1.52, 1.48)}, "random": {"llm_crdt": seeds(1.0, 1.0, 1.0)},
          "gain_aware": {"llm_crdt": seeds(1.4, 1.42, 1.38)}}
    page = {"table_i": t1, "table_i_paired": {"llm_crdt": scheduler_gains(t1, "llm_crdt")}, "gain_pct": {"50": {}},
            "profile_sections": _main_page()["profile_sections"]}
    row = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page(), "06_scheduler_comparison": page})[SCHEDULER]
    assert "the paper's 55 % lies above our 95 % interval over random, the baseline it beats by most at this point" in row.lead
    assert "the paper's" not in row.ours                     # the lead says it; the fold holds the rest (B21-2)
    assert row.verdict == HELD


def test_the_lora_row_sets_table_ii_gains_beside_ours(tmp_path, monkeypatch):
    from uavdc_core.report.paper import TABLE_II
    claim = "A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16"
    page = {"efficiency": {"0": seeds(1.0, 1.1, 0.9), "16": seeds(1.9, 2.2, 1.8), "full": seeds(1.5, 1.6, 1.4)},
            "profile_sections": {"system": {}}}
    row = _rows(tmp_path, monkeypatch, {"07_lora_rank": page})[claim]
    paper16 = round(100 * (TABLE_II[16].efficiency / TABLE_II[0].efficiency - 1), 1)
    ours16 = rules.seed_gain(page["efficiency"]["16"], page["efficiency"]["0"])
    assert f"r = 16: {ours16['mean']:+.1f} %, the paper's {paper16:g} % lies " \
           f"{rules.paper_position(paper16, ours16)} our 95 % interval" in row.ours
    assert "full fine-tuning: " in row.ours


# -- the rules table and the cost said once ---------------------------------------------------------
def test_the_rules_table_explains_every_verdict_the_t_multiplier_and_the_plateau():
    from scipy import stats
    from uavdc_core.pipeline.experiments import PLATEAU_STATUSES
    from uavdc_core.report.verdicts import verdict_badge
    t = rules.rules_table()
    assert t.name == "p09-rules"
    for v in VERDICTS:
        assert verdict_badge(v) in t.rows, v
    text = " ".join(r["meaning"] for r in t.rows.values()) + " ".join(t.rows)
    for n in (2, 3, 5):
        assert f"{stats.t.ppf(0.975, n - 1):.2f} at n = {n}" in text
    assert "12.71 at n = 2" in text                                         # the issue's ×12.7 at 2 seeds
    assert f"±{100 * PLATEAU_MARGIN:g} %" in text and "n − 1 degrees of freedom" in text
    assert all(s in text for s in PLATEAU_STATUSES) and "critics undetermined" in text
    assert "the core-hours those not yet in this cache still need" in text and "uavdc jobs plan" in text


def test_the_cost_sentence_is_said_once_not_on_every_row(tmp_path, monkeypatch):
    """Issue 32 item 11: each untested row names its profile and cost briefly; what the cost counts is
    said once, in the rules table."""
    sweep = _sweep({"10": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99])}, plateau=False)
    rows = _rows(tmp_path, monkeypatch, {"03_offline_comparison": _main_page(plateau=False),
                                         "04_system_settings_n_devices": sweep})
    untested = [r for r in rows.values() if r.verdict == NOT_TESTED]
    assert len(untested) >= 5
    for r in untested:
        assert "core-hours" in r.note and "profile" in r.note.lower(), r
        assert "run in this cache" not in r.note and "uavdc jobs plan" not in r.note, r
        assert "at this profile's budget" not in r.note, r
    assert "tested at profile full (695 jobs, 65.0 core-hours)" in rows[DEVICES].note


def test_the_forest_and_the_claims_page_pick_the_same_up_to_point(tmp_path, monkeypatch):
    from uavdc_core.report.forest import forest_rows
    sweep = _sweep({"0.8": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99]), "1.0": ([2.0, 2.8, 1.2], [1.0, 1.4, 0.6])})
    rows = _rows(tmp_path, monkeypatch, {"04_system_settings_omega_max": sweep})
    gains = {v: rules.seed_gain(sweep["methods"]["llm_crdt"][v], sweep["methods"]["dt"][v]) for v in ("0.8", "1.0")}
    best = max(gains, key=lambda v: gains[v]["mean"])
    assert f"at ω_max = {best}" in rows[ABSTRACT].ours
    forest = next(f for f in forest_rows("syn") if f.claim == ABSTRACT)
    assert forest.where == f"ω_max = {best} rad" and forest.ours["mean"] == pytest.approx(gains[best]["mean"])


# -- "than the benchmarks": the D_max row -----------------------------------------------------------
def test_a_gain_than_the_benchmarks_is_measured_against_the_strongest_at_each_point(tmp_path, monkeypatch):
    """Section V-A gives the D_max sweep's 25 % "than the benchmarks": the row judges LLM-CRDT
    against the strongest other method at each point, not against DT (which it beats by far more)."""
    claim = "LLM-CRDT over the benchmarks across maximum data amounts"
    sweep = _sweep({"10": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99]), "30": ([1.6, 1.62, 1.58], [1.0, 1.0, 1.0])})
    sweep["methods"]["sac"] = {"10": seeds(1.45, 1.47, 1.43), "30": seeds(1.0, 1.0, 1.0)}   # strong at D_max = 10 only
    sweep["budget_check"]["sac"] = {"at_plateau": True}
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_d_max": sweep})[claim]
    assert "LLM-CRDT over the strongest other method at each point (SAC at D_max = 10 MB, DT at D_max = 30 MB)" in row.ours
    small = rules.seed_gain(sweep["methods"]["llm_crdt"]["10"], sweep["methods"]["sac"]["10"])
    assert f"{small['mean']:+.1f} % (D_max = 10 MB)".replace("-", "−") in row.ours      # about +3.4 %, not +50 %
    from uavdc_core.report.forest import forest_rows
    forest = next(f for f in forest_rows("syn") if f.claim == claim)     # the landing page's figure agrees
    big = rules.seed_gain(sweep["methods"]["llm_crdt"]["30"], sweep["methods"]["dt"]["30"])
    assert forest.where == "D_max = 30 MB" and forest.ours["mean"] == pytest.approx(big["mean"])
    sweep["budget_check"]["sac"] = {"at_plateau": False}    # the strongest benchmark must be at plateau too
    row = _rows(tmp_path, monkeypatch, {"04_system_settings_d_max": sweep})[claim]
    assert row.verdict == NOT_TESTED and "SAC" in row.note


def test_the_azimuth_number_is_judged_in_both_of_the_papers_readings(tmp_path, monkeypatch):
    """Review 4, item 1: the abstract gives 36.7 % over DT, Section V-A "than the benchmarks". Both rows
    sit on the azimuth page; where SAC beats LLM-CRDT on every seed the benchmarks row does not hold,
    while the row over DT does."""
    from uavdc_core.report.claims import CLAIMS
    bench = "LLM-CRDT over the benchmarks across azimuth angles"
    assert next(c for c in CLAIMS if c.text == bench).page == "04_system_settings_omega_max"
    sweep = _sweep({"0.8": ([1.5, 1.52, 1.48], [1.0, 1.01, 0.99]), "1.0": ([1.6, 1.62, 1.58], [1.0, 1.0, 1.0])})
    sweep["methods"]["sac"] = {"0.8": seeds(2.0, 2.1, 1.9), "1.0": seeds(2.2, 2.3, 2.1)}
    sweep["budget_check"]["sac"] = {"at_plateau": True}
    rows = _rows(tmp_path, monkeypatch, {"04_system_settings_omega_max": sweep})
    assert rows[ABSTRACT].verdict == HELD
    assert rows[bench].verdict == NOT_HELD, rows[bench]
    assert "(SAC at ω_max = 0.8 rad, SAC at ω_max = 1.0 rad)" in rows[bench].ours


def test_the_lora_row_names_small_ranks_below_r0_on_every_seed(tmp_path, monkeypatch):
    """A verdict read on the best small rank alone left unsaid that r = 4 lies below r = 0 on both
    seeds (reader review); a rank below on only some seeds is not named. The row's ours says it, so
    page 07's closing section does too."""
    claim = "A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16"
    page = {"efficiency": {"0": seeds(1.0, 1.1, 0.9), "4": seeds(0.8, 1.0, 0.7), "8": seeds(0.9, 1.2, 1.0),
                           "16": seeds(1.9, 2.2, 1.8), "full": seeds(1.5, 1.6, 1.4)},
            "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": {"system": {}}}
    row = _rows(tmp_path, monkeypatch, {"07_lora_rank": page})[claim]
    assert "r = 4 lies below r = 0 on every seed (3 of 3)" in row.ours and "r = 8 lie" not in row.ours
    page["budget_check"]["llm_crdt"]["at_plateau"] = False    # said whether the row is judged or not
    row = _rows(tmp_path, monkeypatch, {"07_lora_rank": page})[claim]
    assert row.verdict == NOT_TESTED and "r = 4 lies below r = 0 on every seed" in row.ours


def test_the_rules_table_says_what_a_demonstration_and_than_the_benchmarks_mean():
    rows = rules.rules_rows()
    assert "studies.demonstrations" in rows["“the study is a demonstration”"]["meaning"]
    assert "strongest other method" in rows["“than the benchmarks”"]["meaning"]


def test_a_gain_takes_the_sign_of_the_paired_difference_and_says_when_seeds_disagree():
    """The D_max row read +3.1 % over SAC where the means put LLM-CRDT 7.6 % below it: the mean of the
    per-seed ratios (-55.9 %, +62.2 %) (reader reviews 3 and 4). The gain is now each seed's difference
    in % of the reference's mean: its mean is the ratio of the means, its sign the paired difference's."""
    a, b = seeds(0.30, 0.05), seeds(0.10, 0.40)
    g = rules.seed_gain(a, b)
    assert g["mean"] == pytest.approx(-30.0) and a["mean"] < b["mean"]
    words = rules.seeds_words(g, a, b)
    # review 5, item 3: each seed's own gain (0.30 / 0.10, 0.05 / 0.40), never below −100 %, named so
    assert "per seed, each seed's own gain over the same seed's model: +200.0 %, −87.5 %: the seeds disagree" in words
    assert "−140.0" not in words and all(v >= rules.GAIN_FLOOR for v in rules.own_gains(a, b))
    assert rules.own_gains(seeds(0.0766, 0.3), seeds(0.2724, 0.08))[0] == pytest.approx(-71.88, abs=0.01)
    agree = seeds(0.30, 0.40)
    assert "disagree" not in rules.seeds_words(rules.seed_gain(agree, b), agree, b)


def test_a_gains_interval_is_cut_at_minus_100_percent_and_says_so():
    """Issue 32 (review 3): a per-seed gain's symmetric t interval can run below -100 %, which no gain of
    one efficiency over another can; it is cut there, and every formatter of it says so."""
    from uavdc_core.report import forest, pages

    wide = rules.seed_gain({"values": [0.1, 0.5]}, {"values": [0.4, 0.3]})   # per seed -85.7 %, +57.1 % of 0.35
    assert wide["low"] == rules.GAIN_FLOOR and wide["floor"] == rules.GAIN_FLOOR and wide["high"] > 800
    for words in (pages.fmt_ci(wide, 1, sign=True, unit=" %"), forest.gain_words(wide), rules.magnitude_words(29.5, wide)):
        assert "−100.0 to +893.3" in words and "cut at −100 %" in words
    narrow = rules.seed_gain({"values": [0.5, 0.55]}, {"values": [0.4, 0.45]})
    assert "floor" not in narrow and "cut at" not in pages.fmt_ci(narrow, 1, sign=True, unit=" %")
    assert rules.outcome({"values": [0.1, 0.5]}, {"values": [0.4, 0.3]}) == 0   # the cut changes no verdict


def test_a_claims_plateau_note_names_only_the_points_it_compares():
    """Review 4, item 18: the quality claim's note blamed LLM-CRDT's models at 20 % and 100 % of the data,
    which it does not compare; a study's check counts against a claim only at the claim's points."""
    from types import SimpleNamespace

    from uavdc_core.report.verdicts import NO_GAPS
    from uavdc_core.report.where_tested import budget_gap
    res = SimpleNamespace(budget_check={"llm_crdt": {"at_plateau": False, "not_at_plateau": ["20 %", "100 %"]},
                                        "dt": {"at_plateau": True}, "llm_dt": {"at_plateau": False}},
                          profile_sections=None)
    assert budget_gap(res, ["llm_crdt", "dt"], "the dataset study", "dataset", points=["SAC data", "TD3 data"]) == \
        (None, NO_GAPS)
    gap, _ = budget_gap(res, ["llm_crdt", "dt"], "the dataset study", "dataset", points=["20 %"])
    assert gap == "not at plateau in the dataset study: LLM-CRDT (at 20 %)"
    gap, _ = budget_gap(res, ["llm_crdt"], "the dataset study", "dataset")
    assert gap == "not at plateau in the dataset study: LLM-CRDT (at 20 %, 100 %)"
    gap, _ = budget_gap(res, ["llm_dt"], "the dataset study", "dataset", points=["SAC data"])   # not said where
    assert gap == "not at plateau in the dataset study: LLM-DT"


def test_a_claim_off_its_plateau_is_sent_to_a_profile_that_trains_longer_or_on_more_seeds():
    """A build with larger budgets than cpu's (5 seeds, the DT family at 6400 steps) whose baselines are off their
    plateau was told its claim "would be tested at profile cpu", which trains less on fewer seeds; a profile is named
    for a plateau only where it has a larger budget or more training seeds (full: cpu's budgets on 5 seeds)."""
    from uavdc_core import load_profile
    from uavdc_core.report.claims import CLAIMS
    from uavdc_core.report.verdicts import Gap
    from uavdc_core.report.where_tested import trains_more, where_tested

    def sections(name, overrides=None):
        return load_profile(name, overrides).to_dict()["sections"]

    cpu, full = sections("cpu"), sections("full")
    longer = sections("cpu", {"evaluation.train_seeds": [0, 1, 2, 3, 4], "dt.steps": 6400, "dt.llm_crdt.steps": 6400})
    assert trains_more(full, cpu) and trains_more(cpu, sections("smoke")) and trains_more(sections("paper"), longer)
    assert not trains_more(cpu, cpu) and not trains_more(cpu, longer) and not trains_more(full, longer)
    assert trains_more(sections("cpu", {"dt.llm_crdt.steps": 6400}), cpu)          # one method's budget is enough
    shared = {k: v for k, v in cpu["dt"].items() if k not in ("llm_dt", "llm_crdt")}
    assert not trains_more(cpu, {**cpu, "dt": {**shared, "steps": 6400}})   # its shared budget covers every method
    main = next(c for c in CLAIMS if c.text == "LLM-CRDT beats every benchmark")
    words = where_tested(main, frozenset({Gap.PLATEAU}), "mine-0123abcd", longer, cost=lambda p: (1, 1.0))
    assert words.startswith("would be tested at profile paper"), words
    assert where_tested(main, frozenset({Gap.PLATEAU}), "cpu", cpu, cost=lambda p: (1, 1.0)).startswith(
        "would be tested at profile full"), "full trains cpu's models on more seeds"

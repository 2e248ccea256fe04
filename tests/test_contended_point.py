"""Fig. 7's contended point (issue 31): the main comparison's models flown with fewer RBs, judged beside Table I."""
import pytest

from claim_records import seeds
from test_claims import scheduler_table

CLAIM = "The optimal scheduler beats the baselines (by up to 55 %)"


def test_the_contended_profile_is_the_main_one_with_fewer_rbs():
    from uavdc_core import load_profile
    from uavdc_core.pipeline.studies import contended_profile
    p = load_profile("smoke")
    q = contended_profile(p)
    assert q.system.n_rbs == 1 and p.system.n_rbs > 1
    assert {k: v for k, v in q.system.to_dict().items() if k != "n_rbs"} == \
        {k: v for k, v in p.system.to_dict().items() if k != "n_rbs"}
    assert contended_profile(load_profile("smoke", {"studies.contended_rbs": 3})).system.n_rbs == 3
    with pytest.raises(ValueError, match="contended_rbs"):
        load_profile("smoke", {"studies.contended_rbs": 0})


def _rows(tmp_path, monkeypatch, table_i_shift, contended_shift):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: seeds(1.0, 1.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt", "llm_crdt")}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": seeds(0.5, 0.51), "upper_bound": 2.0,
        "budget_check": {m: {"at_plateau": True} for m in methods},
        "reference": {"planner": seeds(1.8, 1.81), "random": seeds(1.0, 1.1)}})
    optimal = [1.5, 1.0, 2.0]
    page = scheduler_table(optimal, [o - d for o, d in zip(optimal, table_i_shift)])
    extra = {"results": {"50": {s: {"llm_crdt": seeds(0.1, 0.11)} for s in page["table_i"]}},
             "gain_pct": {"50": {"random": 1.0}}}
    if contended_shift is not None:
        at_m = scheduler_table(optimal, [o - d for o, d in zip(optimal, contended_shift)])
        extra["contended"] = {"n_rbs": 1, "table": at_m["table_i"], "paired": at_m["table_i_paired"],
                              "rb_contention": {"llm_crdt": {"share_contended": 0.25}, "planner": {"share_contended": 0.5}}}
    save_results("06_scheduler_comparison", "syn", page | extra)
    return {r.claim: r for r in claims_table("syn")}[CLAIM]


def test_the_claim_must_hold_at_the_contended_point_too(tmp_path, monkeypatch):
    from uavdc_core.report.verdicts import HELD, NOT_HELD
    above = [0.3, 0.32, 0.28]
    assert _rows(tmp_path, monkeypatch, above, None).verdict == HELD      # a results file from before the point
    assert _rows(tmp_path, monkeypatch, above, above).verdict == HELD
    row = _rows(tmp_path, monkeypatch, above, [-0.3, -0.32, -0.28])       # Algorithm 1 below every baseline there
    assert row.verdict != HELD
    assert "at M = 1 RB (page 06's contended point)" in row.ours and "25.0 % of LLM-CRDT's" in row.note
    assert "of 6 baseline comparisons, at both points" in row.note
    assert _rows(tmp_path, monkeypatch, [-0.3, -0.32, -0.28], [-0.3, -0.32, -0.28]).verdict == NOT_HELD

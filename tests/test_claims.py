"""The verdict rules of the claims page: a claim holds only where 95 % intervals are disjoint."""
from __future__ import annotations

import numpy as np

from uavdc_core.claims import HELD, INCONCLUSIVE, NOT_HELD, NOT_TESTED, VERDICTS, _compare, _overlap, _verdict


def ci(mean, half):
    return {"mean": mean, "ci95": half}


def test_compare_uses_disjoint_intervals():
    assert _compare(ci(1.0, 0.1), ci(0.5, 0.1)) == 1
    assert _compare(ci(0.5, 0.1), ci(1.0, 0.1)) == -1
    assert _compare(ci(1.0, 0.3), ci(0.5, 0.3)) == 0          # a 2x gap, but the intervals overlap
    assert _overlap(ci(1.0, float("nan")), ci(0.0, 0.0))      # one seed: its interval is unknown
    assert _compare(ci(1.0, float("nan")), ci(0.0, 0.0)) == 0


def test_verdict_rules():
    assert _verdict([1, 1]) == HELD
    assert _verdict([1, 0]) == INCONCLUSIVE                   # "beats every method" needs all
    assert _verdict([1, 0], need="some") == HELD              # "up to x %" needs one
    assert _verdict([1, -1], need="some") == NOT_HELD         # ... and none against
    assert _verdict([0, 0], need="some") == INCONCLUSIVE
    assert _verdict([]) == NOT_TESTED
    assert set(VERDICTS) >= {HELD, NOT_HELD, INCONCLUSIVE, NOT_TESTED}


def test_claims_table_on_synthetic_results(tmp_path, monkeypatch):
    from uavdc_core.claims import claims_table
    from uavdc_core.results import save_results

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: ci(0.5, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt")}
    methods["llm_crdt"] = ci(1.5, 0.05)
    budget = {m: {"at_plateau": True} for m in methods}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r["claim"]: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"]["verdict"] == HELD
    assert rows["DT performs like its behaviour policy (Theorem 1)"]["verdict"] == HELD
    assert "above: llm_crdt" in rows["Learned methods against the random policy"]["ours"]
    # Pages whose results are missing are reported as such, never guessed.
    assert rows["Efficiency rises then falls with height"]["verdict"] == NOT_TESTED
    methods["sac"] = ci(1.4, 0.2)  # now within LLM-CRDT's interval
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r["claim"]: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"]["verdict"] == INCONCLUSIVE
    assert np.isfinite(float(rows["LLM-CRDT beats every benchmark"]["ours"].split()[1]))
    # A model that more training might still change is not judged.
    budget["dt"] = {"at_plateau": False}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r["claim"]: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"]["verdict"] == NOT_TESTED
    assert "not at plateau" in rows["LLM-CRDT beats every benchmark"]["note"]
    assert "DT" in rows["DT performs like its behaviour policy (Theorem 1)"]["note"]

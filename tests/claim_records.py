"""Small synthetic results for the claims rows' tests (reviews 6 and 7): pages saved under a profile
"syn" and the rows the claims table makes of them, each record built to break one rule."""
from __future__ import annotations

from uavdc_core.sim.evaluation import mean_ci

BEATS = "LLM-CRDT beats every benchmark"
THEOREM1 = "DT performs like its behaviour policy (Theorem 1)"
LORA = "A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16"
QUALITY = "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC"
SECTIONS = {"system": {}, "studies": {"overrides": {}}}


def seeds(*values):
    return mean_ci(list(values))


def claim_rows(tmp_path, monkeypatch, pages: dict) -> dict:
    """{claim: row} of the claims table over ``pages`` ({page: results}), saved under profile "syn"."""
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    for page, data in pages.items():
        save_results(page, "syn", data)
    return {r.claim: r for r in claims_table("syn", cost=lambda p: (1, 1.0))}


def main_page(**methods):
    """Page 03 at plateau: every method at 1.0, 1.1 (two seeds) but those given."""
    m = {k: seeds(1.0, 1.1) for k in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt", "llm_crdt")} | methods
    return {"methods": m, "behaviour_dataset": seeds(1.0, 1.1), "upper_bound": 2.5,
            "budget_check": {k: {"at_plateau": True} for k in m}, "profile_sections": SECTIONS,
            "reference": {"planner": seeds(2.0, 2.1), "random": seeds(0.2, 0.3)}}

"""Review 20's findings: a lead says where ours was measured when it sets the paper's number against it (B20-1); the
rules table holds the height rule (B20-3); a sweep lead gives each interval once and a cut at −100 % once (B20-5);
the offline budgets are computed from the profile where a caption or page 03's prose gave them (B20-7, B20-8)."""
import json
from pathlib import Path

from claim_records import SECTIONS, claim_rows, main_page
from test_review18_rows import HEIGHT_GAIN, _height_page

from uavdc_core.profiles import load_profile
from uavdc_core.report import pages, rules

ROOT = Path(__file__).resolve().parents[1]
OTHER = "(measured at this build's system, not the paper's Table I)"


def _rows(tmp_path, monkeypatch, system: dict) -> dict:
    sections = {**SECTIONS, "system": system}   # one system for every page of the build
    page = _height_page() | {"profile_sections": sections}
    return claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page() | {"profile_sections": sections},
                                              "04_system_settings_height": page})


# -- B20-1 and B20-5: the lead stands without its fold ------------------------------------------------------------------
def test_a_sweep_lead_says_where_ours_was_measured_and_each_interval_once(tmp_path, monkeypatch):
    lead = _rows(tmp_path, monkeypatch, {"n_devices": 20})[HEIGHT_GAIN].lead   # not Table I's system
    assert f"the paper's 25 % lies inside our 95 % interval at H = 100 m {OTHER}" in lead, lead
    assert lead.count("cut at") == 1 and lead.endswith("; intervals cut at −100 %")
    assert lead.count(" to +") == 3   # each point's interval once, the paper's clause without it again
    at_table_i = _rows(tmp_path, monkeypatch, {})[HEIGHT_GAIN].lead
    assert OTHER not in at_table_i and "the paper's 25 % lies inside our 95 % interval at H = 100 m" in at_table_i


def test_the_magnitude_clause_can_leave_out_ends_a_lead_has_given():
    g = {"mean": 170.6, "ci95": 1683.7, "values": [33.2, 354.8]}
    full = rules.magnitude_words(25, g, "at H = 100 m")
    assert full.startswith("the paper's 25 % lies inside our 95 % interval at H = 100 m (") and "+1854.3 %" in full
    assert rules.magnitude_words(25, g, "at H = 100 m", ends_only=True) == \
        "the paper's 25 % lies inside our 95 % interval at H = 100 m"


# -- B20-3: one table holds every rule --------------------------------------------------------------------------------
def test_the_rules_table_holds_the_height_rule():
    from uavdc_core.report.claim_words import HEIGHT_RULE
    assert rules.rules_rows()["“rises then falls” (height)"]["meaning"] == HEIGHT_RULE
    assert "a peak inside the sweep holds only if it lies above both ends" in HEIGHT_RULE


# -- B20-7 and B20-8: the budgets computed, not typed or sent elsewhere -------------------------------------------------
def test_the_offline_budgets_are_said_from_the_profile():
    assert pages.steps_words(load_profile("cpu"), ["bc", "td3_bc", "sac_n", "dt"]) == \
        "BC 2,000, TD3+BC 20,000, SAC-N 4,000, DT 3,200 gradient steps"
    assert pages.steps_words(load_profile("smoke"), ["bc", "dt"]) == "BC 200, DT 20 gradient steps"
    cells = {n: "\n".join("".join(c["source"]) for c in json.loads((ROOT / "notebooks" / n).read_text())["cells"])
             for n in ("02_behaviour_policies.ipynb", "03_offline_comparison.ipynb")}
    assert "pages.steps_words(prof, ex.BASELINES)" in cells["02_behaviour_policies.ipynb"]
    assert "reproducibility page's profile" not in cells["02_behaviour_policies.ipynb"]
    assert "order of magnitude" not in cells["03_offline_comparison.ipynb"]

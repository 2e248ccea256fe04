"""Review 15's findings on the budget tables' kinds (B15-4, B15-14), the claims page's context rows (B15-9), page
08's main-comparison model (B15-11), the benchmark row's sweep points (B15-12), page 01's ground for reading MB as
10⁶ bits (B15-13) and page 07's system sentence (B15-14), each on a small record built to break the rule it checks."""
from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import pytest

from uavdc_core import load_profile
from uavdc_core.report import audit, backbone_pages, pages, rules

from claim_records import BEATS, SECTIONS, claim_rows, main_page, seeds

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def smoke():
    return load_profile("smoke")


def _check(change: float, ci: float, margin: float, per: list[float]) -> dict:
    return {"half": 0.2, "full": 0.2 + change, "change": change, "change_ci95": ci, "margin": margin,
            "per_seed_change": per, "status": "undetermined"}


# -- B15-4: the budget table's near-zero kind is not the per-seed rule's "the seeds disagree" ---------------------
def test_a_wide_interval_near_zero_is_not_called_a_disagreement_of_the_seeds():
    # page 04 (devices), N = 10 · DT: seed 1's +0.00128 lies inside the ±0.00166 margin, so by the one per-seed
    # rule that seed is level, not on the other side of seed 0
    b = _check(-0.000645, 0.0245, 0.00166, [-0.00257, 0.00128])
    words = pages.decide_words(b)
    assert words.startswith("a wide interval near zero (changes −0.00257, +0.00128; interval ±0.0245, margin ±0.00166")
    assert "disagree" not in words
    note = pages.decide_note([b])
    assert "A wide interval near zero" in note and "disagree" not in note
    assert not any("disagree" in text for text in pages.DECIDE_KINDS.values())
    # the rules table, which says every "the seeds disagree" follows the per-seed rule, gives the new words no
    # other meaning: its "undetermined" names the same causes (an interval too wide, a mean near the margin)
    meanings = " ".join(r["meaning"] for r in rules.rules_rows().values())
    assert "wide interval near zero" not in meanings and "too wide" in meanings


# -- B15-14 (budget part): every row's form has its kind explained under the table -----------------------------------
def test_every_form_of_the_last_column_is_explained_under_the_table():
    few = _check(0.0, 0.0218, 0.00522, [0.004, -0.004])          # page 04 (devices), N = 10 · SAC: about 4 seeds
    assert pages.decide_words(few).startswith("about ") and "training seeds would narrow the interval" in pages.decide_words(few)
    assert "“About N training seeds would narrow the interval”" in pages.decide_note([few])
    assert "more training seeds decide it, at the same budget" in pages.decide_note([few])
    one = {**_check(0.01, float("nan"), 0.005, [0.01]), "per_seed_change": [0.01]}
    forms = [few, one, _check(0.075, 0.1, 0.013, [0.07, 0.08]), _check(-0.127, 0.564, 0.004, [-0.1, -0.154]),
             _check(0.00922, 0.202, 0.0113, [0.025, -0.0066]), _check(0.0013, 0.124, 0.0031, [0.0111, -0.0085])]
    for b in forms:   # each form alone: the note under its table explains it
        assert pages.decide_note([b]), pages.decide_words(b)


# -- B15-9: the claims page's context rows give their unit -----------------------------------------------------------
def test_the_context_rows_give_the_efficiencies_unit():
    r03 = SimpleNamespace(upper_bound=0.48, critic_trust=None,
                          methods={"td3": seeds(0.15, 0.04), "dt": seeds(0.11, 0.08), "sac": seeds(0.32, 0.22),
                                   "llm_crdt": seeds(0.141, 0.358)},
                          reference={"planner": seeds(0.41, 0.40), "random": seeds(0.18, 0.15)})
    curves = {"curves": {m: [{"steps": [0, 600], "returns": [a, a]} for a in starts]
                         for m, starts in (("sac", (0.2933, 0.3203)), ("td3", (0.198, 0.186)))}}
    rows = {r.claim: r for r in audit.context_rows(r03, curves)}
    planner = rows["LLM-CRDT against the full-knowledge planner"].ours
    assert re.match(r"LLM-CRDT [0-9.]+ ± [0-9.]+ vs planner [0-9.]+ ± [0-9.]+ MB/J: ", planner), planner
    assert rows["Learned methods against the random policy"].ours.endswith(f"(random {pages.fmt_ci(r03.reference['random'])} MB/J)")
    untrained = rows[audit.UNTRAINED]
    assert re.search(r"untrained, at step 0 of each learning curve: SAC [0-9.]+ ± [0-9.]+, TD3 [0-9.]+ ± [0-9.]+ MB/J; "
                     r"each method", untrained.ours), untrained.ours
    assert re.search(r"times the random policy \([0-9.]+ against [0-9.]+ MB/J on the same evaluation episodes",
                     untrained.note), untrained.note


# -- B15-11: page 08 says which of its models are the main comparison's LLM-CRDT, by page 07's rule -----------------
def test_page_08_names_its_main_comparison_model_by_the_job_keys(smoke):
    series = {"SmolLM2, 1 layer": {3: {"mean": 0.167}, 5: {"mean": 0.250}},
              "SmolLM2, 2 layers": {3: {"mean": 0.231}, 5: {"mean": 0.2}}}
    c = SimpleNamespace(profile=smoke, context_lens=[3, 5], layers=[1, 2], series=series)
    same = ("Its SmolLM2, 1 layer entry at K = 5 is the main comparison's LLM-CRDT ({numref}`tbl-p03-methods`): the "
            "same models, this profile's own backbone and context length.")
    assert same in backbone_pages.context_table(c).caption
    # smoke's LLM-CRDT flies K = 5 on 1 layer: without that point no entry is it
    assert backbone_pages.main_context_words(SimpleNamespace(profile=smoke, context_lens=[3], layers=[1, 2])) == ""
    assert backbone_pages.main_context_words(SimpleNamespace(profile=smoke, context_lens=[3, 5], layers=[2])) == ""
    # one rule for both pages: page 07's row is found by the same job keys
    from uavdc_core.pipeline import studies
    assert backbone_pages.main_point(smoke, studies.lora_points(smoke, [0, 4, 16, "full"]), "lora") == 16


# -- B15-12: the benchmark row names the sweep pages that hold its sweep points --------------------------------------
def test_the_benchmark_row_links_the_sweep_pages_of_its_points(tmp_path, monkeypatch):
    height = {"methods": {"llm_crdt": {"60.0": seeds(0.05, 0.10), "100.0": seeds(0.14, 0.36)},
                          "bc": {"60.0": seeds(0.20, 0.11), "100.0": seeds(0.27, 0.19)},
                          "dt": {"60.0": seeds(0.04, 0.05), "100.0": seeds(0.1, 0.08)}},
              "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
              "budget_check": {m: {"at_plateau": True, "not_at_plateau": []} for m in ("llm_crdt", "bc", "dt")}}
    devices = {**height, "methods": {"llm_crdt": {"10": seeds(0.3, 0.32)}, "bc": {"10": seeds(0.2, 0.21)},
                                     "dt": {"10": seeds(0.1, 0.1)}}}   # LLM-CRDT above: no point of its own
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "04_system_settings_height": height, "04_system_settings_n_devices": devices})
    ours = rows[BEATS].ours
    assert ("across the sweeps, LLM-CRDT lies below the strongest other method on every seed at H = 60 m (BC), on the "
            "{doc}`height sweep </generated/04_system_settings_height>` pages") in ours
    assert "04_system_settings_n_devices" not in ours


# -- B15-13: page 01's Units paragraph gives the ground the banners promise -------------------------------------------
def test_page_01_says_why_it_reads_a_mb_as_a_million_bits(smoke):
    cells = json.loads((ROOT / "notebooks" / "01_system_model.ipynb").read_text())["cells"]
    prose = " ".join(" ".join("".join(c["source"]).split()) for c in cells if c["cell_type"] == "markdown")
    units = prose[prose.index("**Units.**"):prose.index("**Interference.**")]
    assert "does not say how many bits that is" in units                       # the paper gives no factor
    assert "on two grounds of our own, not the paper's word" in units
    assert "adds no factor of 8 (bits per byte) that the paper never writes" in units
    assert "the hover-aware ceiling is the higher" in units
    assert "the Units paragraph below says why" in pages.data_unit_reading(smoke.system, "01_system_model")


# -- B15-14: page 07 says where its efficiencies come from once -------------------------------------------------------
def test_page_07_says_where_its_efficiencies_come_from_once(smoke):
    info = {"name": "smollm2", "pretrained": True, "family": "llama", "n_layers": 1, "n_layers_full": 30, "hidden": 576,
            "source": "SmolLM2-135M-Instruct.Q4_1.gguf (dequantised)"}
    ranks = [0, 16]
    count = {"used": 3618053, "trainable": 77381, "token_embeddings": 28311552}
    s = SimpleNamespace(profile=smoke, ranks=ranks, results={r: [{"info": {"backbone": info}}] for r in ranks},
                        summary={r: seeds(0.2, 0.3) for r in ranks}, counts={r: count for r in ranks})
    text = backbone_pages.ranks_table(s).parts[0].markdown
    assert text.count("this build") == 1, text   # once, not "ours from this build's …; ours come from this build's system"
    assert "ours from this build's system, not Table I's (" in text and "ours come from" not in text

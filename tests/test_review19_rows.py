"""Review 19's findings: a chapter's closing gives a row's lead, the reading that decides, and the fold under the
lead is named for what it holds (B19-1); the height note says what its rule would read (B19-2); the main lead says
a cut at −100 % once (B19-3); a level seed's gain at the list's precision (B19-4); a budget caption says "at every
point" (B19-5); the critic-greedy summary names the seed the critics lower too (B19-6); which ranks are small
(B19-7); the hover-aware ceiling said once on the landing page (B19-8)."""
import json
from pathlib import Path

from claim_records import main_page, seeds
from test_review18_audit import _audit_rows
from test_review18_rows import HEIGHT, _height_page

from uavdc_core.report import rules
from uavdc_core.report.verdicts import FULL_READING

GOLDEN = Path(__file__).resolve().parent / "golden" / "smoke" / "avx512-avx512-bf16"


# -- B19-1: the closing prints the lead; the fold is what else the row measured ---------------------------------------
def test_a_chapters_closing_gives_a_rows_lead_not_its_whole_chain(tmp_path, monkeypatch):
    from uavdc_core.report.found_pages import page_found
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    row = {"claim": "LLM-CRDT beats every benchmark", "paper": "yes", "ours": "the whole chain; of it", "note": "",
           "verdict": "not tested", "page": "03_offline_comparison", "lead": "the reading that decides"}
    text = page_found("03_offline_comparison", "smoke", {"rows": [row]}, forest=[])
    assert "ours: the reading that decides; the paper: yes" in text and "the whole chain" not in text
    del row["lead"]
    assert "ours: the whole chain; of it; the paper: yes" in page_found("03_offline_comparison", "smoke",
                                                                        {"rows": [row]}, forest=[])
    assert FULL_READING == "what else this row measured"


# -- B19-2: the height note says what the rule would read, not the shape the fold gives ------------------------------
def test_the_height_note_says_what_its_rule_would_read(tmp_path, monkeypatch):
    from claim_records import claim_rows
    page = _height_page()
    page["budget_check"]["llm_crdt"] = {"at_plateau": False, "not_at_plateau": ["150.0"]}
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                             "04_system_settings_height": page})[HEIGHT]
    # the rule itself is the rules table's, named there once (review 21, B21-4)
    assert row.note.startswith("by its rule (“rises then falls” in the claims page's rules table) it would read "
                               "inconclusive; but not at plateau"), row.note
    assert "by the means" not in row.note and row.verdict == "not tested at this profile"


# -- B19-3: a cut at −100 % said once ----------------------------------------------------------------------------------
def test_the_main_lead_says_a_cut_interval_once():
    from uavdc_core.report.row_leads import beats_lead
    m = {"llm_crdt": seeds(0.1, 0.4), "td3": seeds(0.05, 0.3), "sac": seeds(0.3, 0.2), "llm_dt": seeds(0.1, 0.4)}
    outcomes = {"td3": 0, "sac": 0, "llm_dt": 2}
    lead = beats_lead(m, outcomes, {"mean": 0.0, "ci95": 0.001, "values": [0.0, 0.0]})
    assert lead.count("cut at") == 1 and lead.endswith("; intervals cut at −100 %")
    assert "undecided against TD3 " in lead and " and SAC " in lead
    assert "within ±5 % of LLM-DT +0.000 ± 0.001 MB/J, the paired difference" in lead


# -- B19-4: one precision in one clause --------------------------------------------------------------------------------
def test_a_level_seeds_gain_is_given_at_the_lists_precision():
    a, b = seeds(1.0595, 1.0112), seeds(1.0, 1.0)
    assert rules.sides_words(a, b).endswith("its own gain inside ±5 %: +1.1 %)")
    assert rules.sides_words(a, b, 2).endswith("its own gain inside ±5 %: +1.12 %)")


# -- B19-5: a budget caption says "at every point" -------------------------------------------------------------------
def test_a_budget_caption_says_at_every_point_and_no_model_at_once():
    from uavdc_core.report.pages import budget_view
    b = {"half": 1.0, "full": 1.1, "change": 0.1, "change_ci95": 0.5, "margin": 0.05, "status": "undetermined",
         "at_plateau": False, "per_seed_change": [0.0, 0.2]}
    check = {"points": {"10": {"dt": b, "llm_dt": b}, "20": {"dt": b, "llm_dt": b}},
             "methods": {"dt": {"at_plateau": False, "not_at_plateau": ["10", "20"]},
                         "llm_dt": {"at_plateau": False, "not_at_plateau": ["10", "20"]}}}
    caption = budget_view(check, {}, "x", "N = ").caption
    assert "No model is shown at its plateau at any point" in caption and "DT at N = 10" not in caption
    check["methods"]["llm_dt"] = {"at_plateau": False, "not_at_plateau": ["20"]}
    caption = budget_view(check, {}, "x", "N = ").caption
    assert "Not shown at their plateau: DT at every point; LLM-DT at N = 20" in caption


# -- B19-6: the critics' ranking lowers a seed too ------------------------------------------------------------------
def test_the_greedy_summary_names_the_seed_the_critics_lower():
    from uavdc_core.report.greedy_seeds import near_data_words
    g = json.loads((GOLDEN / "03_offline_comparison.json").read_text())["critic_greedy"]
    words = near_data_words(g)
    assert "they lift seed 0 (its base at 0.137 MB/J) by +52.0 % to +133.7 %" in words
    assert ("and lower seed 1 (its base at 0.350 MB/J; −1.6 % to −23.7 % over σ = 0.05–0.3), below by more than "
            "±5 % at σ = 0.3") in words   # no "lower … by −" (review 22, B22-3)


# -- B19-7: which ranks are small ----------------------------------------------------------------------------------------
def test_the_small_rank_rule_says_which_ranks_are_small():
    assert "small: every rank the build trains between r = 0 and full fine-tuning" in \
        rules.rules_rows()["“a small LoRA rank”"]["meaning"]


# -- B19-8: the hover-aware ceiling said once on the landing page; the audit column names both ceilings ----------------
def test_the_landing_finding_gives_the_hover_aware_ceiling_once():
    from uavdc_core.report.audit import ceiling_context, expected_ceiling
    from uavdc_core.report.book import ceiling_finding
    from uavdc_core.report.claims_page import AUDIT_HEADERS, rows_table
    r01, rows = _audit_rows()
    context, h = ceiling_context(r01), f"{expected_ceiling()['hover_aware']:.3f}"
    assert h not in context and "hover" not in context
    text = "".join(ceiling_finding([r.to_dict() for r in rows], context))
    assert text.count(f"{h} MB/J") == 1 and context in text
    assert rows_table(rows, "audit").markdown.splitlines()[0].count(f"{h} MB/J") == 1   # the caption gives it once
    assert AUDIT_HEADERS[2] == "share of the expected and the hover-aware ceiling"

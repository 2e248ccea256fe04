"""Review 17's open finding B17-3 and the rule it found written twice: a claims row's "ours" cell opens with the
reading its verdict rests on and folds the whole chain beneath it; "the gain over DT is LLM-DT's only where it is
shown" is one function for the sweep pages' closings and the claims rows."""
from claim_records import BEATS, SECTIONS, THEOREM1, claim_rows, main_page, seeds

from uavdc_core.report import claim_words, study_pages
from uavdc_core.report.gain_over_dt import whose_gain_words
from uavdc_core.report.verdicts import FULL_READING, ClaimRow, claims_markdown

DEVICES = "LLM-CRDT over DT across device counts"


def _devices_page(dt20=(0.10566, 0.07879)) -> dict:
    """The device-count sweep at smoke (rounded): LLM-CRDT level with LLM-DT at both points, its gain over DT
    undecided at both (``dt20``: DT at N = 20)."""
    m = {"llm_crdt": {"10": seeds(0.11879, 0.14139), "20": seeds(0.14078, 0.35832)},
         "llm_dt": {"10": seeds(0.11879, 0.14087), "20": seeds(0.14065, 0.35833)},
         "dt": {"10": seeds(0.04061, 0.04187), "20": seeds(*dt20)}}
    return {"sweep": "n_devices", "methods": m, "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
            "budget_check": {k: {"at_plateau": True, "not_at_plateau": []} for k in m}}


# -- B17-3: the deciding reading first, the rest folded --------------------------------------------------------------
def test_a_row_with_a_lead_shows_it_first_and_folds_the_whole_reading_beneath():
    row = ClaimRow("a claim", "yes", "first; second | third", "held", lead="the reading that decides")
    cell = claims_markdown([row]).splitlines()[2].split(" | ")[2]
    assert cell.startswith("the reading that decides <details>")
    assert f"<summary>{FULL_READING}</summary>first; second \\| third</details>" in cell
    plain = claims_markdown([ClaimRow("a claim", "yes", "short", "held")]).splitlines()[2]
    assert "| short |" in plain and "<details>" not in plain


def test_a_lead_travels_through_the_results_file_and_an_empty_one_is_left_out():
    row = ClaimRow("a claim", "yes", "ours", "held", lead="decides")
    assert ClaimRow.from_dict(row.to_dict()) == row
    assert "lead" not in ClaimRow("a claim", "yes", "ours", "held").to_dict()


def test_a_sweep_row_leads_with_each_points_paired_gain_and_the_papers_number(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "04_system_settings_n_devices": _devices_page()})
    row = rows[DEVICES]
    assert row.lead.startswith("LLM-CRDT over DT, paired by seed, at each point (gain in %, 95 % interval): N = 10 +")
    assert "): undecided; N = 20 +" in row.lead and "; the paper's 29.5 % lies " in row.lead
    assert len(row.lead) < len(row.ours) / 2           # the chain itself is folded, whole
    assert "the paper's 29.5 % lies" not in row.ours and "LLM-CRDT − LLM-DT at N = 10 paired" in row.ours   # once (B21-2)


def test_the_main_row_leads_with_every_outcome_its_verdict_reads(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(llm_crdt=seeds(1.5, 1.6))})
    lead = rows[BEATS].lead
    # each outcome with the number it reads (review 18, B18-3): the per-seed gain in %
    # grouped by outcome, each with its gain and interval (review 19, B19-3)
    assert lead.startswith("LLM-CRDT against each other method, paired by seed (gain in %, 95 % interval): above "
                           "against TD3 +47.6 % (+47.6 to +47.6 %), SAC +47.6 % (+47.6 to +47.6 %)")
    assert lead.endswith("and LLM-DT +47.6 % (+47.6 to +47.6 %)") and rows[BEATS].verdict == "held"
    assert "cut at" not in lead


def test_theorem_1_leads_with_the_comparison_that_decides(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(dt=seeds(0.5, 0.6))})
    lead = rows[THEOREM1].lead   # no collecting checkpoint recorded: DT against its own dataset decides
    assert lead.startswith("DT − its own dataset paired −0.500 ± 0.000 MB/J: below"), lead


# -- one rule, one function: whose the gain over DT is -----------------------------------------------------------
def test_the_sweep_closing_and_the_claims_row_say_whose_the_gain_is_in_one_sentence():
    for dt20 in ((0.10566, 0.07879), (0.09078, 0.30832)):   # undecided at both points; shown above at N = 20
        m = _devices_page(dt20)["methods"]
        sentence = whose_gain_words(m, ["10", "20"], "n_devices")
        assert sentence in claim_words.critic_share_words(m, "n_devices")
        closing = study_pages.over_dt_words({"sweep": "n_devices", "methods": m})
        assert sentence.split(" (2 of 2)")[1] in closing   # the closing gives the intervals where the row counts
    assert "so a gain of LLM-CRDT over DT would be LLM-DT's" in sentence and "it is shown at N = 20 only" in sentence

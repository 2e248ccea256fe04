"""Review 18's findings on the claims rows and the pages that show them: the height row leads with the paired
readings its rule decides on (B18-1); the dataset-quality lead says its premise fails (B18-4); the rules table says
which small rank stands for "a small rank" (B18-6); a page names itself "this page" (B18-8); the twin baselines are
said once, with why (B18-9); the sweep rows' per-seed gains name their point (B18-10); a long ceiling-audit note leads
with its verdict and folds the rest (B18-11)."""
from claim_records import SECTIONS, claim_rows, main_page, seeds

from uavdc_core.report import claim_words, pages, rules
from uavdc_core.report.verdicts import FULL_READING, ClaimRow, claims_markdown

HEIGHT = "Efficiency rises then falls with height"
HEIGHT_GAIN = "LLM-CRDT over DT across heights"


def _height_page() -> dict:
    """The height sweep at smoke (rounded): LLM-CRDT highest at 150 m, the end of the sweep; 150 − 60 m above on both
    seeds, 150 − 100 m undecided (seed 0 up, seed 1 down)."""
    m = {"llm_crdt": {"60.0": seeds(0.0766, 0.0693), "100.0": seeds(0.1408, 0.3583), "150.0": seeds(0.3383, 0.3354)},
         "dt": {"60.0": seeds(0.0547, 0.0578), "100.0": seeds(0.1057, 0.0788), "150.0": seeds(0.1346, 0.1364)}}
    return {"sweep": "height", "methods": m, "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
            "budget_check": {k: {"at_plateau": True, "not_at_plateau": []} for k in m}}


# -- B18-1: the height row leads with what its rule reads --------------------------------------------------------------
def test_the_height_row_leads_with_the_paired_readings_its_rule_decides_on(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "04_system_settings_height": _height_page()})
    row = rows[HEIGHT]
    assert row.lead.startswith("the highest mean at H = 150 m, at an end of the sweep: H = 150 m − H = 60 m paired "
                               "+0.264 ± 0.028 MB/J: above; H = 150 m − H = 100 m paired +0.087 ± 1.4"), row.lead
    assert row.lead.endswith("MB/J: undecided")
    assert not row.note.startswith(row.lead)   # the note's shape by the means is not the lead said twice
    assert row.verdict == "inconclusive"       # an end peak above one point only: the undecided one decides


# -- B18-10: the per-seed gains name their point --------------------------------------------------------------------
def test_a_sweep_rows_per_seed_gains_name_their_point(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "04_system_settings_height": _height_page()})
    assert f"; {rules.PER_SEED} at H = 100 m: " in rows[HEIGHT_GAIN].ours   # the point of largest gain
    assert f"; {rules.PER_SEED}: " not in rows[HEIGHT_GAIN].ours


# -- B18-4: a failed premise leads -----------------------------------------------------------------------------------
def test_the_quality_lead_says_first_that_the_premise_fails(tmp_path, monkeypatch):
    from test_review7_claims import _collecting, _page02
    quality = {m: seeds(0.2, 0.3) for m in ("llm_crdt", "llm_dt", "dt")}
    page05 = {"quality": {"sac": quality, "td3": {m: seeds(0.3, 0.4) for m in quality}},
              "quantity": {}, "dataset_returns": {"sac": {"0": 0.18, "1": 0.19}, "td3": {"0": 0.19, "1": 0.2}},
              "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": SECTIONS}
    page02 = _page02(_collecting({"td3": ([0, 0], [0.2, 0.19])}))
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(), "05_dataset_quality": page05,
                                             "02_behaviour_policies": page02})[
        "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC"]
    assert row.lead.startswith("the paper's premise fails here (its TD3 datasets are not the weaker on the seeds' "
                               "average and they come from the untrained TD3 agent on seeds 0 and 1"), row.lead
    assert "LLM-CRDT(TD3) − DT(SAC) paired +0.100 ± 0.000 MB/J: above" in row.lead


# -- B18-6: which small rank stands for the claim ----------------------------------------------------------------------
def test_the_rules_table_says_which_small_rank_is_judged():
    meaning = rules.rules_rows()["“a small LoRA rank”"]["meaning"]
    assert "the small rank with the highest mean at this build" in meaning and "the row names it" in meaning


# -- B18-8: a page is "this page" on itself ---------------------------------------------------------------------------
def test_a_page_names_itself_this_page_not_a_link_to_itself():
    text = (f"across paper Fig. 7's sweep of N (on the {pages.doc_link('06_scheduler_comparison')} page, not judged); "
            f"see {pages.doc_link('03_offline_comparison')}")
    here = pages.on_its_own_page(text, "06_scheduler_comparison")
    assert "(on this page, not judged)" in here and "06_scheduler_comparison" not in here
    assert pages.doc_link("03_offline_comparison") in here
    assert pages.on_its_own_page(text, "03_offline_comparison") == text   # elsewhere the link stays


# -- B18-9: the twin baselines said once, with why -------------------------------------------------------------------
def test_the_twin_baselines_are_said_once_with_pages_reason():
    from test_claims import scheduler_table
    page = scheduler_table([1.0595, 1.0112], [1.0, 1.0])
    words, outcomes = claim_words.scheduler_words(page["table_i_paired"]["llm_crdt"], page["table_i"],
                                                  {"random": "random", "data_aware": "remaining-data-aware",
                                                   "gain_aware": "channel-gain-aware"})
    assert len(words) == 1 and len(outcomes) == 3   # one clause, every baseline still counted by the verdict
    assert "over each of random, remaining-data-aware and channel-gain-aware" in words[0]
    twins = scheduler_table([1.0595, 1.0112], [1.0, 1.0], ("data_aware", "gain_aware"))
    (said,), _ = claim_words.scheduler_words(twins["table_i_paired"]["llm_crdt"], twins["table_i"],
                                             {"data_aware": "remaining-data-aware", "gain_aware": "channel-gain-aware"})
    assert "over each of remaining-data-aware and channel-gain-aware (the two identical here: they rank the covered " \
           "devices alike and can part only in a slot with more covered devices than RBs)" in said


# -- B18-11: a long ceiling-audit note leads with its verdict --------------------------------------------------------
def test_a_long_audit_note_leads_with_what_the_ceiling_rules_out_and_folds_the_rest():
    note = "below the expected ceiling: it rules nothing out; " + "; ".join(["a clause of context"] * 30)
    audit = ClaimRow("Ceiling audit: x", "2.2975 MB/J", "96.5 %", "measured", note, above_ceiling="")
    cell = claims_markdown([audit]).splitlines()[2].split(" | ")[4]
    assert cell.startswith(f"below the expected ceiling: it rules nothing out <details><summary>{FULL_READING}")
    short = ClaimRow("Ceiling audit: x", "2.2975 MB/J", "96.5 %", "measured", "below: nothing; more", above_ceiling="")
    assert "<details>" not in claims_markdown([short])
    claim = ClaimRow("a claim", "yes", "ours", "held", note)   # a claims row's note is not folded
    assert "<details>" not in claims_markdown([claim])

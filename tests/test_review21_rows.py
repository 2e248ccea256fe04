"""Review 21's findings: the scheduler lead in the one form of every lead, its paper clause without the ends it has
given (B21-1); a chapter's closing says where the paper's number lies against our interval (B21-5)."""
from claim_records import main_page
from test_claims import scheduler_table

from uavdc_core.report.forest import ForestRow, claim_sentence
from uavdc_core.report.row_leads import CUT, gain_ends

SCHEDULER = "The optimal scheduler beats the baselines (by up to 55 %)"


def test_the_scheduler_lead_gives_each_gain_with_its_ends_and_the_paper_without_them_again(tmp_path, monkeypatch):
    from claim_records import claim_rows
    page = scheduler_table([1.0595, 1.0112], [1.0, 1.0], ("random",)) | {"gain_pct": {}}
    lead = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "06_scheduler_comparison": page})[SCHEDULER].lead
    words, cut = gain_ends(page["table_i_paired"]["llm_crdt"]["random"]["gain_pct"])
    assert f"over random {words}: undecided" in lead and " ± " not in lead, lead
    assert "the paper's 55 % lies above our 95 % interval over random, the baseline it beats by most at this point" in lead
    assert lead.count(" to +") == 1 and lead.endswith(CUT) == cut


def test_gain_ends_gives_a_zero_width_interval_and_none_for_one_seed():
    assert gain_ends({"mean": 47.6, "ci95": 0.0}) == ("+47.6 % (+47.6 to +47.6 %)", False)
    assert gain_ends({"mean": -7.6, "ci95": 743.2}) == ("−7.6 % (−100.0 to +735.6 %)", True)
    assert gain_ends({"mean": 5.0, "ci95": float("nan")}) == ("+5.0 %", False)


def test_a_closing_says_where_the_papers_number_lies_against_our_interval():
    row = ForestRow("c", "Algorithm 1 over a baseline scheduler", "06_scheduler_comparison", "over random",
                    {"mean": 2.4, "ci95": 10.3, "low": -7.9, "high": 12.7, "n": 2}, 55.0, "not tested")
    assert ", against the paper's 55 %, which lies above our 95 % interval" in claim_sentence([row])
    inside = ForestRow("c", "x", "p", "at N = 10", {"mean": 30.0, "ci95": 10.0, "low": 20.0, "high": 40.0, "n": 2},
                       29.5, "not tested")
    assert "against the paper's 29.5 % (at its Table I), which lies inside our 95 % interval" in \
        claim_sentence([inside], " (at its Table I)")

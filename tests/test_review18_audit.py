"""Review 18: the ceiling audit's shared context said once, in its caption (B18-11), and page 07's overview true of
both of its parameter tables (B18-7)."""
import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _audit_rows():
    from uavdc_core.report.audit import ceiling_rows
    from uavdc_core.report.results import LoraRankResults, OfflineComparisonResults, SystemModelResults
    ci = {"mean": 0.3, "ci95": 0.1, "values": [0.2, 0.4]}
    r01 = SystemModelResults.from_dict({"table1_ceiling": {"mean": 2.354, "min": 2.348, "max": 2.361,
                                                           "per_episode": [2.348, 2.361]}})
    r03 = OfflineComparisonResults.from_dict({"methods": {"llm_crdt": ci}, "behaviour_dataset": ci, "upper_bound": 0.5,
                                              "paper": {"llm_crdt": 2.2975}, "reference": {"planner": ci, "random": ci}})
    r07 = LoraRankResults.from_dict({"efficiency": {"0": ci}, "paper": {
        "0": [1.1704, 0, 0], "16": [2.2975, 0, 0], "24": [2.3945, 0, 0], "32": [2.4632, 0, 0]}})
    return r01, ceiling_rows(r01, r03, r07)


# -- B18-11: each audit row gives its own shares; the ceilings, the SD, the unit and the range are the caption's --
def test_each_audit_row_reads_its_own_shares_only():
    from uavdc_core.report.audit import expected_ceiling
    e = expected_ceiling()
    _, rows = _audit_rows()
    assert len(rows) == 4
    for row in rows:
        v = float(row.paper.split()[0])
        assert row.ours == (f"{100 * v / e['mean']:.1f} % of the expected ceiling, "
                            f"{100 * v / e['hover_aware']:.1f} % of the hover-aware one"), row.ours
        assert "MB/J" not in row.ours and "evaluation episodes" not in row.ours


def test_the_audit_caption_says_the_shared_context_once_from_the_results():
    from uavdc_core.report.audit import bits_words, expected_ceiling
    from uavdc_core.report.claims_page import rows_table
    e = expected_ceiling()
    r01, rows = _audit_rows()
    md = rows_table(rows, "audit").markdown
    caption, body = md.splitlines()[0], "\n".join(md.splitlines()[1:])
    said = (f"The expected ceiling is {e['mean']:.3f} MB/J (per-episode SD {e['sd']:.3f} MB/J); "
            "Table I's ceiling on this build's evaluation episodes is 2.348–2.361 MB/J. The hover-aware ceiling is "
            f"{e['hover_aware']:.3f} MB/J with 1 MB read as {bits_words(e['data_unit_bits'])} (this book's reading)")
    assert said in caption and caption.count(f"{e['mean']:.3f} MB/J") == 1
    assert f"{e['mean']:.3f} MB/J (per-episode SD" not in body and "2.348–2.361" not in body   # not repeated per row
    # computed from page 01's results, not typed: another build's episodes give another range
    r01.table1_ceiling.update(min=2.301, max=2.402)
    from uavdc_core.report.audit import ceiling_context
    assert ceiling_context(r01).endswith("is 2.301–2.402 MB/J.") and ceiling_context(None) == ""


def test_an_audit_row_reads_back_from_the_results_file_as_a_claim_row():
    from uavdc_core.report.claims_page import rows_table
    from uavdc_core.report.verdicts import ClaimRow
    _, rows = _audit_rows()
    d = rows[0].to_dict()
    assert "context" not in d and ClaimRow.from_dict(d).ours == rows[0].ours    # the results file holds a ClaimRow
    assert rows[0].with_note("x").context == rows[0].context                   # a note rewritten keeps the context
    caption = rows_table([ClaimRow.from_dict(r.to_dict()) for r in rows], "audit").markdown.splitlines()[0]
    assert caption.endswith("whose data are drawn anew.")                      # no context: the caption's rule alone
    assert np.isfinite(float(rows[0].ours.split()[0]))


# -- B18-7: page 07's overview holds for the GPT-2 table (counting the embedding table) and this build's (not) -----
def test_page_07s_overview_says_where_full_fine_tuning_is_below_100_percent():
    nb = json.loads((ROOT / "notebooks" / "07_lora_rank.ipynb").read_text())
    overview = " ".join("".join(nb["cells"][0]["source"]).split())
    assert "stays below 100 %" not in overview
    assert "Full fine-tuning thus trains 100 % of the weights the model uses, which is what the table of this build's " \
           "backbone counts" in overview
    assert "below 100 % only where the embedding table is counted too, as the paper's GPT-2 table does" in overview

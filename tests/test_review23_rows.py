"""Review 23's findings: a closing's "our 95 % interval at N = 10" (B23-1); Table 9.1's gains in their one form
(B23-2); no brackets three deep in a plateau note (B23-3); the budget column says it holds the seeds' mean (B23-4);
the main row says which sweep row judges each shortfall, and that none judges the height's (B23-5); the greedy
probe reads "undecided" as the rules table does (B23-6); the reproducibility page without a recorded commit (B23-7)."""
from __future__ import annotations

from types import SimpleNamespace

from uavdc_core.report.budget_words import budget_row
from uavdc_core.report.forest import ForestRow, claim_sentence

from test_review15_pages import study  # noqa: F401  (the smoke book's page 06, a fixture)


def test_a_closing_sets_the_papers_number_at_the_point_of_its_interval():
    row = ForestRow("c", "LLM-CRDT over DT, devices", "04_system_settings_n_devices", "N = 10",
                    {"mean": 215.5, "ci95": 328.6, "low": -113.1, "high": 544.1, "n": 2}, 29.5, "not tested")
    words = claim_sentence([row])
    assert "which lies inside our 95 % interval at N = 10" in words, words
    assert "our paired gain at N = 10 is" in words


def test_table_9_1_gives_each_gain_with_its_intervals_ends(study):
    from uavdc_core.report import scheduler_page as p06
    rows = p06.table_i_table(study).rows
    cells = [r["Algorithm 1's gain, LLM-CRDT"] for r in rows.values()]
    assert "+2.4 % (−7.9 to +12.7 %)" in cells and not any("±" in c for c in cells), cells


def test_a_plateau_note_keeps_one_level_of_brackets():
    from uavdc_core.report.where_tested import budget_gap
    res = SimpleNamespace(budget_check={"methods": {"llm_crdt": {"at_plateau": False, "not_at_plateau": ["0.8"]}}})
    gap, _ = budget_gap(res, ["llm_crdt"], "the azimuth sweep (paper Fig. 5 (c))", "sweeps")
    assert gap is not None and gap.startswith("not at plateau in the azimuth sweep (paper Fig. 5 (c)): LLM-CRDT"), gap
    assert "(c)))" not in gap and "plateau (" not in gap


def test_the_budget_column_says_it_holds_the_mean_over_seeds():
    b = {"half": 1.0, "full": 1.1, "change": 0.1, "change_ci95": 0.2, "margin": 0.05, "status": "undetermined",
         "per_seed_change": [0.05, 0.15]}
    row = budget_row(b)
    assert "change, mean over seeds (MB/J)" in row and not any("per seed" in k for k in row)


def _point(crdt: list[float], other: list[float], method: str) -> dict:
    return {"llm_crdt": {"60.0": {"mean": sum(crdt) / 2, "values": crdt}},
            method: {"60.0": {"mean": sum(other) / 2, "values": other}}}


def test_the_main_row_says_no_row_judges_a_height_shortfall_against_another_method():
    from uavdc_core.report.claim_words import shortfall_pages_words
    height = SimpleNamespace(methods=_point([0.2, 0.4], [0.7, 0.5], "bc"))
    words = shortfall_pages_words({"height": height})
    assert "H = 60 m (BC)" in words, words
    assert "no row judges the height sweep's, its row comparing LLM-CRDT with DT" in words, words
    assert "their own rows judge them" not in words
    azimuth = SimpleNamespace(methods={"llm_crdt": {"0.8": {"mean": 0.3, "values": [0.2, 0.4]}},
                                       "sac": {"0.8": {"mean": 0.6, "values": [0.7, 0.5]}}})
    both = shortfall_pages_words({"omega_max": azimuth, "height": height})
    assert "the azimuth sweep's row judges it against the strongest other method, and no row judges the height" in both
    assert shortfall_pages_words({"height": SimpleNamespace(methods=_point([0.7, 0.5], [0.2, 0.4], "bc"))}) == ""


def _greedy(changes: list[float], base: list[float]) -> dict:
    from uavdc_core.sim.evaluation import mean_ci
    per = {s: {"behaviour": {"0": b, "0.1": b + c}} for s, (c, b) in enumerate(zip(changes, base))}
    return {"per_seed": per, "spreads": ["0", "0.1"], "minus_base": {"behaviour": {"0.1": mean_ci(changes)}}}


def test_the_greedy_probe_reads_a_tight_interval_round_zero_as_within_the_margin():
    from uavdc_core.report.greedy_seeds import greedy_side
    assert greedy_side(_greedy([0.001, -0.001, 0.0005], [1.0, 1.0, 1.0]), "behaviour", "0.1") == "within ±5 % of it"
    assert greedy_side(_greedy([0.3, -0.2, 0.25], [1.0, 1.0, 1.0]), "behaviour", "0.1") == "undecided"
    assert greedy_side(_greedy([-0.3, -0.31, -0.29], [1.0, 1.0, 1.0]), "behaviour", "0.1") == "below the base"


def test_the_reproducibility_page_does_not_send_the_reader_to_a_commit_it_lacks():
    from uavdc_core.report.reproducibility import _rebuild
    assert "clone the repository at the commit above" in " ".join(_rebuild("smoke", "26d5455abc"))
    lacking = " ".join(_rebuild("smoke", "unknown"))   # what a build outside a checkout records
    assert "at the commit above" not in lacking and "this build recorded none" in lacking

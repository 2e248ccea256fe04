"""Review 22's findings: the backbone row names its grid rule as the rules table reads it, not its whole text again
(B22-1); a budget row's seed count beyond what a study trains says so (B22-2); a closing's "our 95 % interval" names
the gain it belongs to (B21-5's remainder)."""
from uavdc_core.report.budget_words import FEW_SEEDS, decide_words
from uavdc_core.report.forest import ForestRow, claim_sentence


def test_a_seed_count_beyond_any_study_says_so():
    b = {"status": "undetermined", "change": 0.045, "change_ci95": 0.5, "margin": 0.05, "per_seed_change": [0.0, 0.09]}
    words = decide_words(b)
    assert "seeds, more than any study can train" in words, words
    count = int(words.split("about ")[1].split(" seeds")[0].replace(",", ""))
    assert count > FEW_SEEDS


def test_a_closing_names_the_gain_whose_interval_holds_the_papers_number():
    row = ForestRow("c", "Algorithm 1 over a baseline scheduler", "06_scheduler_comparison", "over random",
                    {"mean": 2.4, "ci95": 10.3, "low": -7.9, "high": 12.7, "n": 2}, 55.0, "not tested",
                    spread="from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points")
    assert "which lies above our 95 % interval over random" in claim_sentence([row])


def test_the_backbone_note_reads_its_grid_as_the_rules_table_does(tmp_path, monkeypatch):
    from test_review7_claims import _backbone
    grid = [(1, 3, [0.147, 0.188]), (2, 3, [0.233, 0.230]), (1, 5, [0.141, 0.358]), (2, 5, [0.212, 0.334])]
    note = _backbone(tmp_path, monkeypatch, grid).note
    assert note.endswith("across the Ks, as the rules table reads a grid: held only if the deepest backbone lies above "
                         "the shallowest at every K"), note
    assert "no effect if within" not in note and "else inconclusive" not in note   # the rules table's, said there

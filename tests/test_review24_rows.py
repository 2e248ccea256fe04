"""Review 24's findings: the critic row says it judges one point (B24-2); a profile named for an untested claim
"would" test it, on its models' plateau (B24-4); §3.4 reads Table 3.4 with the methods' names intact (B24-6); the
reproducibility page cites no commit it lacks (B23-7's remainder)."""
from __future__ import annotations

import numpy as np

from claim_records import claim_rows, main_page, seeds

CRITIC = "Critic regularisation helps: LLM-CRDT above LLM-DT"


def test_the_critic_row_says_it_judges_the_main_comparisons_point_only(tmp_path, monkeypatch):
    page = main_page(llm_crdt=seeds(1.2, 1.3), llm_dt=seeds(1.0, 1.1))
    page["paired"] = {"llm_crdt-llm_dt": {"mean": 0.2, "ci95": 0.01, "low": 0.19, "high": 0.21, "n": 2}}
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": page})[CRITIC]
    assert "judged at the main comparison's point only (paper Fig. 4's setting)" in row.ours, row.ours
    assert "not judged in this row" in row.ours


def test_a_named_profile_would_test_a_claim_if_its_models_reach_their_plateau(tmp_path, monkeypatch):
    page = main_page()
    page["budget_check"]["dt"] = {"at_plateau": False}
    note = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": page})["LLM-CRDT beats every benchmark"].note
    assert "would be tested at profile " in note and note.endswith("if its models reach their plateau there"), note
    assert "; tested at profile" not in note


def test_the_actions_reading_keeps_sac_ns_hyphen_and_gives_each_policys_farthest_component():
    from uavdc_core.report.policy_actions import actions_words
    data = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    words = actions_words({"SAC dataset": data, "SAC-N, last checkpoint": data + [0.0, -0.5, 0.1],
                           "TD3+BC, last checkpoint": data + [0.0, 0.0, 0.6]})
    assert "SAC-N, last checkpoint: mean speed a1 −0.500 against +0.000" in words, words
    assert "TD3+BC, last checkpoint: mean flight time a2 +0.600 against +0.000" in words
    assert actions_words({"TD3+BC": data}) == ""   # no dataset to read against


def test_the_citation_names_no_commit_the_build_lacks():
    from uavdc_core.report.reproducibility import _citation
    assert "the repository at commit `26d5455abc`" in " ".join(_citation("26d5455abc", "cpu"))
    lacking = " ".join(_citation("unknown", "smoke"))
    assert "not recorded" not in lacking and "the commit you build (this build recorded none)" in lacking

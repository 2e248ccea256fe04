"""Review 14 of the built book, the report pages' words: the sweep pages' closing sentence gives
LLM-CRDT − LLM-DT's paired interval at each point, not a bare range of means (B14-4); page 05 says
that its 100 % share and its SAC-data rows are the same models (B14-9); a budget table states each
kind of remedy once, its rows only their kind and numbers (B14-11)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from uavdc_core import load_profile
from uavdc_core.report import offline_comparison, pages, study_pages


@pytest.fixture(scope="module")
def smoke():
    return load_profile("smoke")


def _s(values: list[float]) -> dict:
    from uavdc_core.sim.evaluation import mean_ci
    return {**mean_ci(values, 0.95), "values": values}


# -- B14-4: the closing sentence's LLM-CRDT − LLM-DT at each point, with its interval ----------------------
def test_the_sweep_closing_sentence_gives_each_points_paired_interval():
    dt, llm = {"10": _s([0.10, 0.12]), "20": _s([0.20, 0.22])}, {"10": _s([0.30, 0.32]), "20": _s([0.40, 0.42])}
    crdt = {"10": _s([0.3004, 0.3202]), "20": _s([0.4002, 0.4200])}   # within ±5 % of LLM-DT at both points
    res = {"sweep": "n_devices", "methods": {"dt": dt, "llm_dt": llm, "llm_crdt": crdt}}
    words = study_pages.over_dt_words(res)
    assert "lies within ±5 % of LLM-DT's mean at every point (at N = 10 +0.0003 ± 0.0013, at N = 20 +0.0001 " \
           "± 0.0013 MB/J)" in words, words
    assert "its mean from" not in words


# -- B14-9: the 100 % share is the SAC-data model, the main comparison's ----------------------------------
def _dataset(prof, fractions):
    d = study_pages.DatasetStudy(prof, fractions)
    m = {k: _s([0.1, 0.2]) for k in ("dt", "llm_dt", "llm_crdt")}
    diff = {f"{a}-{b}": _s([0.01, 0.02]) for a, b in study_pages.studies.PAIRS}
    b = {"half": 0.1, "full": 0.11, "change": 0.01, "change_ci95": 0.1, "margin": 0.005, "per_seed_change": [0.0, 0.02],
         "status": "undetermined"}
    d.__dict__.update(q={"sac": m, "td3": m}, n={f: m for f in fractions},
                      paired={"quality": {"sac": diff, "td3": diff}, "quantity": {str(f): diff for f in fractions}},
                      check={"points": {"SAC data": {"dt": b}, "100 %": {"dt": b}},
                             "methods": {"dt": {"at_plateau": False, "not_at_plateau": ["SAC data", "100 %"]}}})
    return d


def test_page_05_says_its_100_percent_rows_are_the_sac_data_models(smoke):
    d = _dataset(smoke, [0.2, 1.0])
    assert d.full_share == "main"   # the same job keys as the SAC data point's and the main comparison's
    same = "The 100 % share's models are the SAC data models, the main comparison's ({numref}`tbl-p03-methods`): the same models"
    assert same in study_pages.quantity_table(d).caption
    # said whole once, under the quantity table; the later tables point there (review 24, B24-5)
    assert same + " under two labels, so its row repeats" in study_pages.quantity_table(d).caption
    assert ("The 100 % share's row repeats the SAC data row, the same models, as {numref}`tbl-p05-quantity` says."
            in study_pages.paired_table(d).caption)
    assert ("The 100 % share's rows repeat the SAC data rows, the same models, as {numref}`tbl-p05-quantity` says."
            in study_pages.dataset_budget_table(d).caption)
    assert "100 % share" not in study_pages.paired_table(_dataset(smoke, [0.2, 0.5])).caption   # no 100 % row


# -- B14-11: each kind of remedy once, each row its kind and numbers -------------------------------------------
def _check(change: float, ci: float, margin: float, per: list[float]) -> dict:
    return {"half": 0.2, "full": 0.2 + change, "change": change, "change_ci95": ci, "margin": margin,
            "per_seed_change": per, "status": "undetermined"}


def test_a_budget_table_states_each_remedy_once_and_each_row_its_numbers():
    falls = {f"p{i}": {"dt": _check(-0.127, 0.564, 0.004, [-0.1, -0.154]), "td3": _check(0.075, 0.1, 0.013, [0.07, 0.08])}
             for i in range(3)}
    check = {"points": falls, "methods": {m: {"at_plateau": False, "not_at_plateau": list(falls)} for m in ("dt", "td3")}}
    table = pages.budget_view(check, {}, "x")
    cells = [r["what would decide it"] for r in table.rows.values()]
    assert cells[0] == "fall beyond the margin (−0.127 against ±0.004; interval ±0.564)"
    assert cells[1] == "rise beyond the margin (+0.075 against ±0.013; interval ±0.1)"
    assert not any("more seeds could confirm" in c or "levels off" in c for c in cells)
    # a study's table names its kinds and refers to the one legend, under page 03's table (review 19, B19-5)
    assert table.caption.endswith(" What would decide its undetermined rows (“rise beyond the margin” and “fall beyond "
                                  "the margin”) is said under {numref}`tbl-p03-budget`, the offline comparison's budget table.")
    assert "more seeds could confirm" not in table.caption
    assert "wide interval near zero" not in table.caption   # only the kinds the table holds
    legend = pages.decide_legend()   # which says every kind's remedy, once
    assert all(legend.count(words) == 1 for words in pages.DECIDE_KINDS.values())


def test_the_main_comparisons_budget_table_states_its_remedies_under_it(smoke):
    spread = {**_check(0.0013, 0.124, 0.0031, [0.0111, -0.0085]), "status": "critic undetermined",
              "efficiency_status": "at plateau", "critic": _check(0.0013, 0.124, 0.0031, [0.0111, -0.0085])}
    c = SimpleNamespace(profile=smoke, plateau={"llm_crdt": spread})
    table = offline_comparison.budget_table(c)
    cell = table.rows["LLM-CRDT"]["what would decide it"]
    assert cell.startswith("critics (their mean Q): a wide interval near zero (changes +0.0111, −0.0085; interval ±0.124, "
                           "margin ±0.0031: about ") and "practical way" not in cell
    assert table.caption.count("a budget or setting at which the seeds' changes lie closer together is the practical way") == 1

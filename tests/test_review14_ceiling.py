"""Review 14's findings on the ceiling audit and page 01: one wording for the one-sided 5 % test wherever it
decides, and the landing and claims pages stating that rule (B14-1); the LP check's sizes as solved (B14-3); the
untrained row on the page of its comparisons (B14-10); the planner's system named as this build's or not (B14-12).
Each on a small record built to break the rule it checks."""
from __future__ import annotations

import inspect
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from uavdc_core.report.results import LoraRankResults, OfflineComparisonResults, SystemModelResults
from uavdc_core.sim.evaluation import mean_ci

ROOT = Path(__file__).resolve().parents[1]
SMOKE_SYSTEM = {"n_devices": 20, "x_max": 400.0, "y_max": 400.0, "horizon": 40}   # not Table I's
PLANNER = {"mean": 2.006, "per_episode": [2.006, 2.005]}


def seeds(*values):
    return mean_ci(list(values))


def _audit(system=None):
    """The audit rows of the paper's default point and its LoRA ranks 0, 24 and 32, with page 01's results at a
    build whose ``system`` section is given (None: results that do not say)."""
    from uavdc_core.report.audit import ceiling_rows
    r01 = {"table1_ceiling": {"mean": 2.354, "min": 2.348, "max": 2.361, "planner": PLANNER}}
    if system is not None:
        r01["profile_sections"] = {"system": system}
    r03 = OfflineComparisonResults.from_dict({
        "methods": {"llm_crdt": seeds(0.2, 0.3)}, "behaviour_dataset": seeds(0.2, 0.3), "upper_bound": 0.5,
        "paper": {"llm_crdt": 2.2975}, "reference": {"planner": seeds(0.4, 0.41), "random": seeds(0.1, 0.2)}})
    r07 = LoraRankResults.from_dict({"efficiency": {"0": seeds(1.0, 1.1)}, "paper": {
        "0": [1.1704, 0, 0], "16": [2.2975, 0, 0], "24": [2.3945, 0, 0], "32": [2.4632, 0, 0]}})
    return {r.claim: r for r in ceiling_rows(SystemModelResults.from_dict(r01), r03, r07)}


def _row(audit, k):
    return next(r for c, r in audit.items() if f"r = {k}" in c)


# -- B14-1: one test, one wording -----------------------------------------------------------------------------
def test_the_same_one_sided_test_gives_the_same_words_for_every_bound():
    """A tail share below 5 % reads the same for the no-hover and the hover-aware ceiling, and so does one of
    5 % or more: the words come from the share, never from which bound it is."""
    from uavdc_core.report.audit import _against_expected, _hover_verdict, tail_words
    draws = np.linspace(-3.0, 3.0, 10_001)          # a bound spread evenly: the share reaching v is (3 - v) / 6
    e = {"mean": 0.0, "sd": 1.0, "values": draws, "draws": draws.size}
    for v in (2.8, 1.0):                            # 3.3 % of the draws reach 2.8, 33 % reach 1.0
        reach = float(np.mean(draws >= v))
        words = tail_words(reach, v)
        assert words in _against_expected(v, e)[0] and words in _hover_verdict(v, e)
    audit = _audit()
    r32, r24 = _row(audit, 32), _row(audit, 24)
    assert "unlikely" not in r32.note and "which rules out a single draw" not in r32.note
    assert r32.note.count("ruled out at the one-sided 5 % level even for a single draw") == 3   # no-hover, both readings
    assert r24.note.count("not ruled out for a single draw, only as a mean over") == 3
    assert "even for a single draw" not in r24.note     # the out-of-reach words stay a single-draw row's


def test_the_landing_and_claims_pages_state_the_rule_that_decides():
    """The pages name the share of single draws that reach each number, the rule's own criterion, and never
    "by more than / within its per-episode spread", which reads as one SD (the rule is a 5 % tail)."""
    from uavdc_core.report import claims_page
    from uavdc_core.report.audit import expected_ceiling
    from uavdc_core.report.book import ceiling_finding
    from uavdc_core.report.found_pages import _audit_words
    rows = [r.to_dict() for r in _audit().values()]
    values = expected_ceiling()["values"]
    share = {k: 100 * float(np.mean(values >= v)) for k, v in ((32, 2.4632), (24, 2.3945))}
    landing, page = " ".join(ceiling_finding(rows)), _audit_words(rows)
    for text in (landing, page):
        assert "per-episode spread" not in text
        assert f"lies above the efficiency ceiling of all but {share[32]:.1f} % of the episodes" in text
        assert "fewer than 5 % of single draws of its data reach it: ruled out at the one-sided 5 % level" in text
    assert f"{share[24]:.1f} % of single draws reach it, 5 % or more: ruled out only as a mean" in landing
    caption = claims_page.rows_table(list(_audit().values()), "audit").markdown.splitlines()[0]
    assert "per-episode spread" not in caption and "below 5 %, the number is ruled out for a single draw" in caption


# -- B14-3: the LP check's sizes as solved ---------------------------------------------------------------------
def test_the_lp_sentence_names_each_size_the_check_solved():
    from uavdc_core.report.system_model_page import lp_text
    from uavdc_core.sim.allocator import compare_methods
    check = {"100x10": {}, "5x10": {}, "10x10": {}, "30x3": {}, "7x2": {}}
    text = lp_text(SimpleNamespace(check=check, lp_instances=3, worst_gap=0.0)).markdown
    assert ("100 × 10, the paper's ($N$ = 100, $M$ = 10); 5 × 10, fewer devices than RBs; 10 × 10, as many devices as "
            "RBs; 30 × 3, more devices than RBs; 7 × 2, more devices than RBs") in text
    for n, m in inspect.signature(compare_methods).parameters["sizes"].default:   # the sizes the page solves
        assert f"{n} × {m}" in lp_text(SimpleNamespace(check={f"{n}x{m}": {}}, lp_instances=1, worst_gap=0.0)).markdown
    cells = json.loads((ROOT / "notebooks" / "01_system_model.ipynb").read_text())["cells"]
    prose = " ".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    assert "fewer devices than RBs" not in prose and "($N=100$, $M=10$) and others" not in prose
    assert any("p01.lp_text(m).show()" in "".join(c["source"]) for c in cells if c["cell_type"] == "code")


# -- B14-10: the untrained row links to its comparisons' page -------------------------------------------------
def test_the_untrained_row_links_to_the_page_of_its_comparisons():
    from uavdc_core.report.audit import UNTRAINED, context_rows
    r03 = OfflineComparisonResults.from_dict({
        "methods": {"td3": seeds(0.05, 0.15), "sac": seeds(0.32, 0.22), "dt": seeds(0.10, 0.08),
                    "llm_crdt": seeds(0.5, 0.52)},
        "upper_bound": 0.5, "behaviour_dataset": seeds(0.2, 0.3),
        "reference": {"planner": seeds(0.4, 0.41), "random": seeds(0.18, 0.15)}})
    r02 = {"curves": {"sac": [{"steps": [0, 600], "returns": [0.293, 0.319]}, {"steps": [0, 600], "returns": [0.32, 0.22]}]}}
    row = {r.claim: r for r in context_rows(r03, r02)}[UNTRAINED]
    assert row.page == "03_offline_comparison"
    assert "behaviour policies page (02)" in row.note     # where the untrained agents' curves are


# -- B14-12: Table I's system, this build's or not --------------------------------------------------------------
def test_the_planner_flight_says_whether_table_is_system_is_this_builds():
    from uavdc_core.report.audit import expected_ceiling
    from uavdc_core.report.system_model_page import planner_words
    from uavdc_core.sim.config import SystemConfig
    t, e = {"planner": PLANNER}, expected_ceiling()
    other, own = "Table I's system, not the one this build trains on,", "flying Table I's system on"
    for words, table_i in ((planner_words(t, e, SMOKE_SYSTEM), False), (planner_words(t, e, SystemConfig()), True),
                           (planner_words(t, e, {}), True)):     # a profile that sets no system field flies Table I's
        assert "whether or not" not in words and (other in words) != table_i and (own in words) == table_i
    default = lambda audit: next(r.note for c, r in audit.items() if "default setting" in c)  # noqa: E731
    assert other in default(_audit(SMOKE_SYSTEM)) and "whether or not" not in default(_audit(SMOKE_SYSTEM))
    assert own in default(_audit({})) and other not in default(_audit({}))

"""Issue 32 item 1's last request: the paper's default point beside page 01's planner flown on Table I's
system (not this build's), so that "96.5 % of the ceiling" can be read against a flight that knows every
device's data."""
import numpy as np

from uavdc_core.profiles import load_profile


def test_page_01_flies_the_planner_on_table_i_where_its_system_differs():
    from uavdc_core.report.pages import is_table_i
    from uavdc_core.report.system_model_page import system_model, table1_ceiling
    prof = load_profile("smoke")
    assert not is_table_i(prof.system)
    m = system_model(prof, lp_instances=1)
    t = table1_ceiling(m)
    own = [ep.episode_return for ep in m.runs["planner"]]
    assert len(m.table1_planner) == len(prof.evaluation.seeds) == len(t["planner"]["per_episode"])
    assert all(0 < p < b for p, b in zip(m.table1_planner, m.table1_bounds))     # no flight beats its ceiling
    assert not np.allclose(m.table1_planner, own)                                # another system than this build's
    assert t["planner"]["mean"] == np.mean(m.table1_planner)
    from uavdc_core.report.audit import expected_ceiling
    from uavdc_core.report.system_model_page import ceiling_text
    shown = ceiling_text(m).markdown                                  # page 01 shows the flight the audit cites (B11-1)
    e = expected_ceiling()
    assert f"reaches **{t['planner']['mean']:.3f} MB/J**" in shown and f"{100 * t['planner']['mean'] / e['mean']:.1f} %" in shown


def test_the_default_point_row_sets_the_paper_against_the_planner_on_table_i():
    from uavdc_core.report.audit import ceiling_rows, expected_ceiling
    from uavdc_core.report.results import OfflineComparisonResults, SystemModelResults
    e = expected_ceiling()
    planner = [0.80 * e["mean"], 0.90 * e["mean"]]
    r01 = SystemModelResults.from_dict({"table1_ceiling": {"mean": 2.35, "min": 2.34, "max": 2.36, "per_episode": [2.34, 2.36],
                                                           "planner": {"mean": float(np.mean(planner)), "per_episode": planner}}})
    ci = {"mean": 0.3, "ci95": 0.1, "values": [0.2, 0.4]}
    r03 = OfflineComparisonResults.from_dict({"methods": {"llm_crdt": ci}, "behaviour_dataset": ci, "upper_bound": 0.5,
                                              "paper": {"llm_crdt": 2.2975}, "reference": {"planner": ci, "random": ci}})
    row = next(r for r in ceiling_rows(r01, r03, None) if "r = 16" in r.claim)
    assert "the full-knowledge planner of the system model page" in row.note and "on the seeds of the build's 2 evaluation episodes" in row.note
    assert f"reaches {np.mean(planner):.3f} MB/J, 85.0 % of the expected ceiling" in row.note
    assert f"lies {100 * 2.2975 / e['mean'] - 85.0:.1f} points of the ceiling above that heuristic flight" in row.note
    assert "Table I's ceiling on this build's evaluation episodes is 2.340–2.360" in row.context   # the caption's
    r01.table1_ceiling.pop("planner")                  # an older page 01: no planner words, the rest unchanged
    assert "planner" not in next(r for r in ceiling_rows(r01, r03, None) if "r = 16" in r.claim).note

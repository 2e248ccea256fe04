"""The verdict rules of the claims page: a claim holds only where 95 % intervals are disjoint."""
from __future__ import annotations

import numpy as np
import pytest

from uavdc_core.sim.evaluation import mean_ci
from uavdc_core.report.verdicts import (HELD, INCONCLUSIVE, MEASURED, NOT_HELD, NOT_TESTED, VERDICTS, compare, equal,
                                        overlap, verdict)


def ci(mean, half):
    return {"mean": mean, "ci95": half}


def test_compare_uses_disjoint_intervals():
    assert compare(ci(1.0, 0.1), ci(0.5, 0.1)) == 1
    assert compare(ci(0.5, 0.1), ci(1.0, 0.1)) == -1
    assert compare(ci(1.0, 0.3), ci(0.5, 0.3)) == 0          # a 2x gap, but the intervals overlap
    assert overlap(ci(1.0, float("nan")), ci(0.0, 0.0))      # one seed: its interval is unknown
    assert compare(ci(1.0, float("nan")), ci(0.0, 0.0)) == 0


def test_verdict_rules():
    assert verdict([1, 1]) == HELD
    assert verdict([1, 0]) == INCONCLUSIVE                   # "beats every method" needs all
    assert verdict([1, 0], need="some") == HELD              # "up to x %" needs one
    assert verdict([1, -1], need="some") == NOT_HELD         # ... and none against
    assert verdict([0, 0], need="some") == INCONCLUSIVE
    assert verdict([]) == NOT_TESTED
    assert set(VERDICTS) >= {HELD, NOT_HELD, INCONCLUSIVE, NOT_TESTED}


def test_claims_table_on_synthetic_results(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: ci(0.5, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt")}
    methods["llm_crdt"] = ci(1.5, 0.05)
    budget = {m: {"at_plateau": True} for m in methods}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r.claim: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"].verdict == HELD
    # DT 0.5 ± 0.05 against 0.5 ± 0.01: the intervals overlap, but a difference of up to 12 % is
    # not ruled out, so equality is not shown.
    theorem1 = rows["DT performs like its behaviour policy (Theorem 1)"]
    assert theorem1.verdict == INCONCLUSIVE and "does not show equality" in theorem1.note
    # where the page recorded DT against its own dataset seed by seed, the paired interval decides
    # (review 4, item 17): within +-5 % of the data's return holds, clear of zero beyond it does not
    for paired, expected in (((0.005, -0.004, 0.001), HELD), ((0.2, 0.21, 0.19), NOT_HELD),
                             ((0.2, -0.2, 0.01), INCONCLUSIVE)):
        save_results("03_offline_comparison", "syn", {
            "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
            "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)},
            "above_own_dataset": {"dt": mean_ci(list(paired))}})
        row = {r.claim: r for r in claims_table("syn")}["DT performs like its behaviour policy (Theorem 1)"]
        assert row.verdict == expected, (paired, row)
        assert "DT − its seed's own dataset paired" in row.ours
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    assert "above: LLM-CRDT" in rows["Learned methods against the random policy"].ours
    # Pages whose results are missing are reported as such, never guessed.
    assert rows["Efficiency rises then falls with height"].verdict == NOT_TESTED
    methods["sac"] = ci(1.4, 0.2)  # now within LLM-CRDT's interval
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r.claim: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"].verdict == INCONCLUSIVE
    assert np.isfinite(float(rows["LLM-CRDT beats every benchmark"].ours.split()[1]))
    # A model that more training might still change is not judged.
    budget["dt"] = {"at_plateau": False}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "budget_check": budget,
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    rows = {r.claim: r for r in claims_table("syn")}
    assert rows["LLM-CRDT beats every benchmark"].verdict == NOT_TESTED
    assert "not at plateau" in rows["LLM-CRDT beats every benchmark"].note
    # ... but the reader learns what the methods at their plateau show
    assert "at their plateau it would read inconclusive" in rows["LLM-CRDT beats every benchmark"].note
    assert "SAC: undecided" in rows["LLM-CRDT beats every benchmark"].note
    assert "DT" in rows["DT performs like its behaviour policy (Theorem 1)"].note


def scheduler_table(optimal: list[float], baseline: list[float], schedulers=("random", "data_aware", "gain_aware")) -> dict:
    """Page 06's Table I results: LLM-CRDT's per-seed scores under Algorithm 1 and under each baseline."""
    from uavdc_core.pipeline.studies import scheduler_gains
    from uavdc_core.sim.evaluation import mean_ci
    t1 = {"optimal": {"llm_crdt": mean_ci(optimal), "planner": mean_ci([2.0, 2.1])}}
    t1 |= {s: {"llm_crdt": mean_ci(baseline), "planner": mean_ci([1.9, 2.0])} for s in schedulers}
    return {"table_i": t1, "table_i_paired": {c: scheduler_gains(t1, c) for c in ("llm_crdt", "planner")},
            "table_i_gain_pct": {"llm_crdt": {s: 1.0 for s in schedulers}}}


def test_scheduler_claim_is_judged_at_table_i_on_the_main_models_paired(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    claim = "The optimal scheduler beats the baselines (by up to 55 %)"
    methods = {m: ci(1.0, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt", "llm_crdt")}
    optimal = [1.5, 1.0, 2.0]   # the seeds differ a lot: unpaired, every interval is wide

    def save(plateau: bool, shift: list[float]) -> dict:
        save_results("03_offline_comparison", "syn", {
            "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0,
            "budget_check": {m: {"at_plateau": plateau} for m in methods},
            "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
        page = scheduler_table(optimal, [o - d for o, d in zip(optimal, shift)])
        # the sweep's study-budget models say the opposite: they must not decide the verdict
        save_results("06_scheduler_comparison", "syn", page | {
            "results": {"50": {s: {"llm_crdt": ci(0.1, 0.01)} for s in page["table_i"]}}, "gain_pct": {"50": {"random": -50.0}}})
        return {r.claim: r for r in claims_table("syn")}[claim]

    # 0.3 MB/J below Algorithm 1 on every seed: the unpaired intervals overlap, the paired ones do not
    assert compare(ci(1.5, 0.62), ci(1.2, 0.62)) == 0
    row = save(True, [0.3, 0.32, 0.28])
    assert row.verdict == HELD and "+2" in row.ours and "%" in row.ours
    assert save(True, [0.3, -0.3, 0.05]).verdict == INCONCLUSIVE
    assert save(True, [-0.3, -0.32, -0.28]).verdict == NOT_HELD
    row = save(False, [0.3, 0.32, 0.28])
    assert row.verdict == NOT_TESTED and "LLM-CRDT" in row.note


def test_scheduler_gains_pair_the_same_models_and_episodes():
    from uavdc_core.pipeline.studies import scheduler_gains
    page = scheduler_table([1.5, 1.0, 2.0], [1.2, 0.7, 1.7])
    g = page["table_i_paired"]["llm_crdt"]["random"]
    assert g["difference"]["values"] == [pytest.approx(0.3)] * 3 and g["difference"]["ci95"] == pytest.approx(0.0, abs=1e-9)
    # each model's difference in % of the baseline's mean over the models (1.2): the mean is the ratio of the means
    assert g["gain_pct"]["values"] == pytest.approx([25.0] * 3)
    assert g["gain_pct"]["mean"] == pytest.approx(100 * (4.5 / 3.6 - 1))
    t1 = page["table_i"]
    t1["random"]["llm_crdt"]["values"] = [1.2, 0.7]
    with pytest.raises(ValueError, match="scheduler 'random' has 2 values of 'llm_crdt', optimal has 3"):
        scheduler_gains(t1)


def test_a_claim_of_equality_needs_an_equivalence_margin():
    assert equal(ci(0.5, 0.005), ci(0.5, 0.005)) == HELD          # the difference's interval is within 5 %
    assert equal(ci(0.5, 0.1), ci(0.5, 0.01)) == INCONCLUSIVE      # overlapping, but wide
    assert equal(ci(0.8, 0.01), ci(0.5, 0.01)) == NOT_HELD         # disjoint
    assert equal(ci(0.5, float("nan")), ci(0.5, 0.01)) == INCONCLUSIVE


def _synthetic(tmp_path, monkeypatch):
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: ci(0.5, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt")}
    methods["llm_crdt"] = ci(1.5, 0.05)
    methods["sac_n"] = ci(1.9, 0.05)   # above LLM-CRDT
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": ci(0.5, 0.01), "upper_bound": 2.0, "paper": {"llm_crdt": 2.2975},
        "budget_check": {m: {"at_plateau": True} for m in methods},
        "reference": {"planner": ci(1.8, 0.01), "random": ci(1.0, 0.1)}})
    save_results("01_system_model", "syn", {"table1_ceiling": {"mean": 2.384, "min": 2.35, "max": 2.44}})
    save_results("07_lora_rank", "syn", {"efficiency": {"0": ci(1.0, 0.1)},  # no budget check: not judged
                                         "paper": {"0": [1.1704, 0, 0], "16": [2.2975, 0, 0], "24": [2.3945, 0, 0],
                                                   "32": [2.4632, 0, 0]}})


def test_notes_name_methods_never_keys(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.pipeline.experiments import METHODS
    _synthetic(tmp_path, monkeypatch)
    rows = claims_table("syn")
    assert "SAC-N" in rows[0].note
    for row in rows:
        for field in ("claim", "ours", "note", "paper"):
            words = set(getattr(row, field).replace(",", " ").replace(";", " ").replace(":", " ").split())
            assert not words & set(METHODS), (field, getattr(row, field))
        assert row.page, row.claim


def test_ceiling_audit_says_which_bound_rules_each_paper_number_out(tmp_path, monkeypatch):
    """Issue 32 item 1: each number against the expected ceiling of Table I with its per-episode
    spread, and against this build's evaluation episodes; the numbers from the draws, none typed."""
    from uavdc_core.report.audit import MEAN_OF_EPISODES, SINGLE_EPISODE, expected_ceiling
    from uavdc_core.report.claims import claims_table
    _synthetic(tmp_path, monkeypatch)
    audit = {r.claim: r for r in claims_table("syn") if r.ceiling_audit}
    assert len(audit) == 4 and all(r.verdict == MEASURED and r.page == "01_system_model" for r in audit.values())
    r32, r24, r0 = (next(r for c, r in audit.items() if f"r = {k}" in c) for k in (32, 24, 0))
    e = expected_ceiling()
    assert f"{100 * 2.4632 / e['mean']:.1f} % of the expected ceiling," in r32.ours
    assert f"expected ceiling is {e['mean']:.3f} MB/J (per-episode SD {e['sd']:.3f}" in r32.context   # the caption's
    assert f"{(2.4632 - e['mean']) / e['sd']:.2f} per-episode SDs above" in r32.note
    assert "ruled out at the one-sided 5 % level even for a single draw of its data" in r32.note  # < 5 % of draws reach it
    assert "whose data are drawn anew (the paper does not say" in r32.note    # what a mean's rule-out assumes
    assert r32.above_ceiling == SINGLE_EPISODE                                 # 2.4632 > 2.44: above both episodes
    assert "above Table I's ceiling on each of this build's 2 evaluation episodes" in r32.note
    # 2.3945: above the expected ceiling, but a third of single episodes reach it: only a mean over
    # many episodes is ruled out; above the mean of our episodes' ceilings, not above all of them
    assert "a mean over" in r24.note and "or more episodes" in r24.note and "single episode" not in r24.note
    assert r24.above_ceiling == MEAN_OF_EPISODES and "above Table I's ceiling on 1 of this build's 2 evaluation episodes" in r24.note
    # the landing page's finding names r = 32 as out of reach of any episode, r = 24 only as a mean
    from uavdc_core.report.book import ceiling_finding
    finding = " ".join(ceiling_finding([r.to_dict() for r in audit.values()]))
    head, also = finding.split("episodes its own Table I system draws (", 1)[1].split("redrew them).", 1)
    assert "r = 32" in head and "r = 24" not in head and "r = 24" in also and "only as a mean" in also
    assert r0.note.startswith("below the expected ceiling: it rules nothing out") and r0.above_ceiling == ""


def test_the_paper_default_point_is_set_against_a_ceiling_without_hovering(tmp_path, monkeypatch):
    """Issue 32 item 1: r = 16 against a ceiling that assumes no hovering; review 6, item 2: beside the
    computed ceiling that charges the least hover collection needs, not the planner's share of another system."""
    from uavdc_core.report.audit import expected_ceiling
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    _synthetic(tmp_path, monkeypatch)
    save_results("01_system_model", "syn", {"table1_ceiling": {"mean": 2.384, "min": 2.35, "max": 2.44},
                                            "reference": {"planner": ci(0.41, 0.1)}, "upper_bound": 0.48})
    row = next(r for r in claims_table("syn") if r.ceiling_audit and "r = 16" in r.claim)
    e = expected_ceiling()
    assert f"at {100 * 2.2975 / e['mean']:.1f} % of the ceiling, which assumes no hovering at all" in row.note
    assert f"{e['hover_power_w']:.2f} W" in row.note and f"{e['min_power_w']:.2f} W" in row.note
    assert f"lowers the expected ceiling to {e['hover_aware']:.3f} MB/J" in row.note
    assert "almost no room" not in row.note and "planner" not in row.note


def test_claims_markdown_has_badges_and_links(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_markdown, claims_table
    _synthetic(tmp_path, monkeypatch)
    rows = claims_table("syn")
    md = claims_markdown(rows, only_claims=True, caption="c", name="x")
    assert "{bdg-danger}`did not hold`" in md                       # SAC-N beats LLM-CRDT here
    assert "{doc}`LLM-CRDT beats every benchmark </generated/03_offline_comparison>`" in md
    assert "Ceiling audit" not in md and ":name: tbl-x" in md
    full = claims_markdown(rows)
    assert "{bdg-info}`measured`" in full
    assert "{ref}`Ceiling audit: LLM-CRDT, LoRA rank r = 32 (Table II) <ceiling>`" in full   # to its derivation


def _every_page(tmp_path, monkeypatch, llm_crdt=1.5, dt=1.0):
    """A complete synthetic results set, every study with a passing budget check."""
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    ok = lambda ms: {m: {"at_plateau": True} for m in ms}  # noqa: E731
    methods = {m: ci(1.0, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt")} | {"llm_crdt": ci(llm_crdt, 0.05)}
    pages = {"01_system_model": {"table1_ceiling": {"mean": 2.384, "min": 2.35, "max": 2.44},
                                 "lp_hungarian_max_gap": 0.0, "allocator_check": {"5x10": {"max_gap": 0.0}}},
             "03_offline_comparison": {"methods": methods, "behaviour_dataset": ci(1.0, 0.01), "upper_bound": 2.0,
                                       "budget_check": ok(methods), "paper": {"llm_crdt": 2.2975},
                                       "paired": {"llm_crdt-llm_dt": ci(llm_crdt - 1.0, 0.05)},
                                       "reference": {"planner": ci(1.8, 0.01), "random": ci(0.5, 0.1)}}}
    for s, vals in (("n_devices", ["50", "150"]), ("d_max", ["10", "30"]), ("omega_max", ["0.6", "1.2"]),
                    ("height", ["60", "100", "200"])):
        crdt = {v: ci(llm_crdt + (0.5 if v == "100" else 0.0), 0.05) for v in vals}
        pages[f"04_system_settings_{s}"] = {"methods": {"llm_crdt": crdt, "dt": {v: ci(dt, 0.05) for v in vals}},
                                            "gain_over_dt_pct": {v: 100 * (crdt[v]["mean"] / dt - 1) for v in vals},
                                            "budget_check": ok(["llm_crdt", "dt"])}
    fam = lambda: {"llm_crdt": ci(llm_crdt, 0.05), "llm_dt": ci(1.2, 0.05), "dt": ci(dt, 0.05)}  # noqa: E731
    pages["05_dataset_quality"] = {"quality": {"sac": fam(), "td3": fam()}, "quantity": {"0.1": fam(), "1.0": fam()},
                                   "budget_check": ok(["llm_crdt", "llm_dt", "dt"])}
    pages["06_scheduler_comparison"] = scheduler_table([1.5, 1.52, 1.48], [1.0, 1.01, 0.99], ("random", "gain_aware")) | {
        "gain_pct": {"50": {"random": 10.0}}}
    pages["07_lora_rank"] = {"efficiency": {"0": ci(1.0, 0.05), "16": ci(1.5, 0.05), "32": ci(1.52, 0.05),
                                            "full": ci(1.1, 0.05)}, "budget_check": ok(["llm_crdt"]), "paper": {}}
    pages["08_context_and_backbone"] = {"smollm2": [{"layers": n, "context_len": k, **ci(1.0 + 0.1 * n + 0.01 * k, 0.01)}
                                                    for n in (1, 2) for k in (5, 20)], "budget_check": ok(["llm_crdt"])}
    for page, data in pages.items():
        save_results(page, "syn", data)
    return pages


def test_every_claim_is_judged_when_every_page_is_at_plateau(tmp_path, monkeypatch):
    from uavdc_core.report.claims import CLAIMS, claims_table
    _every_page(tmp_path, monkeypatch)
    rows = {r.claim: r for r in claims_table("syn")}
    verdicts = {text: rows[text].verdict for text, *_ in CLAIMS}
    assert NOT_TESTED not in verdicts.values(), verdicts
    assert verdicts["LLM-CRDT beats every benchmark"] == HELD
    assert verdicts["Efficiency rises then falls with height"] == HELD          # the peak at H = 100
    assert verdicts["The optimal scheduler beats the baselines (by up to 55 %)"] == HELD
    # DT 1.0 ± 0.05 against its data's 1.0 ± 0.01: a difference of up to 6 % is not ruled out
    assert verdicts["DT performs like its behaviour policy (Theorem 1)"] == INCONCLUSIVE

def test_a_renamed_result_stops_the_claims_page(tmp_path, monkeypatch):
    import pytest
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    pages = _every_page(tmp_path, monkeypatch)
    r07 = dict(pages["07_lora_rank"])
    r07["efficiency_by_rank"] = r07.pop("efficiency")
    save_results("07_lora_rank", "syn", r07)
    with pytest.raises(KeyError, match="efficiency"):
        claims_table("syn")


def test_results_of_two_commits_are_not_mixed(tmp_path, monkeypatch):
    import json

    import pytest
    from uavdc_core.report.claims import StaleResults, claims_table
    _every_page(tmp_path, monkeypatch)
    for page, commit in (("03_offline_comparison", "a" * 40), ("07_lora_rank", "b" * 40)):
        path = tmp_path / "syn" / f"{page}.json"
        path.write_text(json.dumps(json.loads(path.read_text()) | {"commit": commit}))
    with pytest.raises(StaleResults, match="07_lora_rank.*make book PROFILE=syn"):
        claims_table("syn")


def _costs(profile):
    return {"smoke": (120, 0.04), "cpu": (121, 1.5), "full": (695, 65.0), "paper": (695, 50928.6)}.get(profile)


def _study_pages(tmp_path, monkeypatch, overrides: dict, fractions=("0.2", "1.0"), plateau=True, system=None,
                 study_plateau: bool | None = True):
    """Page 03 and the dataset study, written as a profile writes them (with its sections); the
    study with its own budget check (``study_plateau`` None: without one)."""
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: ci(1.0, 0.05) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt", "llm_crdt")}
    sections = {"system": {"n_devices": 20} if system is None else system, "studies": {"overrides": overrides},
                "dt": {"steps": 20}}
    save_results("03_offline_comparison", "syn", {
        "profile_sections": sections, "methods": methods, "behaviour_dataset": ci(1.0, 0.01), "upper_bound": 2.0,
        "budget_check": {m: {"at_plateau": plateau} for m in methods},
        "reference": {"planner": ci(1.8, 0.01), "random": ci(0.5, 0.1)}})
    fam = {"llm_crdt": mean_ci([1.49, 1.5, 1.51]), "llm_dt": mean_ci([1.19, 1.2, 1.21]), "dt": mean_ci([0.99, 1.0, 1.01])}
    check = None if overrides or study_plateau is None else {
        m: {"at_plateau": study_plateau, "not_at_plateau": [] if study_plateau else ["TD3 data"]} for m in fam}
    save_results("05_dataset_quality", "syn", {"profile_sections": sections, "quality": {"sac": fam, "td3": fam},
                                               "quantity": {f: fam for f in fractions}, "fractions": list(fractions),
                                               "budget_check": check})


def test_a_study_at_the_main_budgets_is_judged_by_its_own_budget_check(tmp_path, monkeypatch):
    """Issue 22: a study's models are judged by the study's own budget check, point by point; page
    03's passing check does not vouch for a model trained on other data."""
    from uavdc_core.report.claims import claims_table
    claim = "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC"
    _study_pages(tmp_path, monkeypatch, overrides={})
    row = {r.claim: r for r in claims_table("syn", cost=_costs)}[claim]
    assert row.verdict == HELD, row
    _study_pages(tmp_path, monkeypatch, overrides={}, study_plateau=False)     # page 03 passes, the study does not
    row = {r.claim: r for r in claims_table("syn", cost=_costs)}[claim]
    assert row.verdict == NOT_TESTED and "not at plateau" in row.note and "the dataset study" in row.note
    assert "at TD3 data" in row.note
    _study_pages(tmp_path, monkeypatch, overrides={}, study_plateau=None)      # at the main budgets, but unchecked
    row = {r.claim: r for r in claims_table("syn", cost=_costs)}[claim]
    assert row.verdict == NOT_TESTED and "has no budget check" in row.note
    _study_pages(tmp_path, monkeypatch, overrides={"dt.steps": 5})
    row = {r.claim: r for r in claims_table("syn", cost=_costs)}[claim]
    assert row.verdict == NOT_TESTED and "smaller budgets" in row.note
    assert row.ours.startswith("LLM-CRDT(TD3) − LLM-CRDT(SAC) paired +0.000")                       # what was measured, though not judged
    assert "tested at profile cpu (121 jobs, 1.5 core-hours)" in row.note   # cpu judges the dataset study


def test_every_not_tested_row_names_a_profile_and_its_cost(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    _study_pages(tmp_path, monkeypatch, overrides={})
    rows = claims_table("syn", cost=_costs)
    untested = [r for r in rows if r.verdict == NOT_TESTED]
    assert len(untested) >= 5                                          # the pages that have not run, and the grid
    for r in untested:
        assert "profile" in r.note, r
    below = next(r for r in rows if r.claim.startswith("Below 40 %"))
    # its grid (20 %, 100 %) cannot test the claim's shape; the cpu profile's can, and judges the study
    assert "cannot test DT's stall “below 40 %”" in below.note and "tested at profile cpu" in below.note
    assert "20 %: DT" in below.ours


def test_a_grid_that_cannot_test_the_whole_claim_says_so():
    from uavdc_core.report import grids
    assert "cannot test" in grids.low_data({"fractions": [0.2, 1.0]}) and grids.low_data({"fractions": [0.1, 0.2, 1.0]}) is None
    assert "above it" in grids.lora({"lora_ranks": [0, 4, "full"]})
    assert grids.lora({"lora_ranks": [0, 8, 16, 24, 32, "full"]}) is None
    assert "K = 20 and a K above it" in grids.context({"context_lens": [3, 5]})
    assert grids.context({"context_lens": [5, 10, 20, 30]}) is None
    # the context claim needs one backbone depth, the backbone claim two (the cpu profile trains one)
    assert "needs two" in grids.depth({"backbone_layers": [1]}) and grids.depth({"backbone_layers": [1, 2]}) is None
    assert "three heights" in grids.height({"height": [60, 100]}) and grids.height({"height": [60, 100, 150]}) is None
    from uavdc_core.pipeline.studies import study_config
    cpu = study_config("cpu").to_dict()
    assert all(g(cpu) is None for g in (grids.low_data, grids.lora, grids.context))  # the four studies, at cpu


def test_the_scheduler_row_names_the_system_it_ran_at(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    for system, words in (({"n_devices": 20}, "at this build's system, LLM-CRDT flying"), ({}, "at Table I's system")):
        _study_pages(tmp_path, monkeypatch, overrides={}, system=system)
        save_results("06_scheduler_comparison", "syn", {
            "profile_sections": {"system": system, "studies": {"overrides": {}}, "dt": {"steps": 20}},
            **scheduler_table([1.0, 1.1], [1.0, 1.1], ("random",)), "gain_pct": {"10": {"random": 1.0}}})
        row = next(r for r in claims_table("syn", cost=_costs) if r.claim.startswith("The optimal scheduler"))
        assert words in row.ours, row.ours
        assert "$N$ = 20" not in row.ours   # the banner gives the system's values (review 5, item 15)


def test_the_forest_rows_scheduler_label_names_every_baselines_gain(tmp_path, monkeypatch):
    """Fig. 1's scheduler row showed only the gain over random (+3.5 %), hiding the two negative
    gains over the other baselines (reader review): its label names them."""
    from uavdc_core.report.forest import forest_rows
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    page = scheduler_table([1.5, 1.52, 1.48], [1.0, 1.01, 0.99], ("random",))
    worse = scheduler_table([1.5, 1.52, 1.48], [1.6, 1.62, 1.58], ("data_aware", "gain_aware"))
    for key in ("table_i_paired",):
        for ctrl in page[key]:
            page[key][ctrl] |= worse[key][ctrl]
    save_results("06_scheduler_comparison", "syn", page)
    row = next(f for f in forest_rows("syn") if f.label.startswith("Algorithm 1"))
    assert row.where == "over random", row.where     # review 6, item 15: each baseline beside its own number
    assert row.others == "over remaining-data-aware and channel-gain-aware −6.3 % (−6.3 to −6.3 %) each, below", row.others
    assert "(over random +" in row.figure_label and "; over remaining-data-aware and channel-gain-aware −6.3 % (−6.3 to −6.3 %) each, " \
        "below)" in " ".join(row.figure_label.split("\n"))
    assert row.ours["mean"] > 40

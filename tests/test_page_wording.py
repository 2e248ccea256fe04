"""The pages' words (issue 32, item 11): one name for the per-episode energy-efficiency bound, "the
efficiency ceiling", in every table, legend and caption of pages 01-06, and captions that do not
say "this build runs this build's system"."""
from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from uavdc_core import load_profile  # noqa: E402
from uavdc_core.report import behaviour_page, offline_comparison, plotting, system_model_page  # noqa: E402

OTHER_NAMES = ("upper bound", "the bound", "of the bound")


def _summary(mean: float) -> dict:
    return {"mean": mean, "ci95": 0.01, "n": 2, "wall_s": 1.0, "n_trainable": 10, "values": [mean, mean]}


def _words(table) -> str:
    """Everything a reader sees of a table: its caption, row names and column names."""
    return " ".join([table.caption, *table.rows, *(c for r in table.rows.values() for c in r)]).lower()


@pytest.fixture(scope="module")
def smoke():
    return load_profile("smoke")   # not Table I's system: the captions name this build's


def test_page_03s_methods_table_says_where_it_was_measured_once(smoke):
    c = SimpleNamespace(profile=smoke, summary={"dt": _summary(0.3), "llm_crdt": _summary(0.4)},
                        reference={"planner": {"mean": 0.5, "ci95": 0.02}, "upper_bound": {"mean": 0.6, "ci95": 0.01}}, behaviour=_summary(0.2), upper_bound=0.6)
    table = offline_comparison.methods_table(c)
    assert "this build runs" not in table.caption
    assert table.caption.count("this build's system") == 1
    assert "efficiency ceiling" in table.rows and not any(w in _words(table) for w in OTHER_NAMES)


def test_page_02s_table_and_figure_name_the_ceiling(smoke):
    ref = {"planner": {"mean": 0.5, "ci95": 0.02}, "random": {"mean": 0.1, "ci95": 0.02},
           "upper_bound": {"mean": 0.6, "ci95": 0.0}}
    summary = {"sac": _summary(0.3), "bc": _summary(0.2)}
    table = behaviour_page.methods_table(smoke, summary, ref)
    assert "efficiency ceiling" in table.rows and not any(w in _words(table) for w in OTHER_NAMES)
    fig = behaviour_page.methods_figure(smoke, summary, ref).fig
    legend = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert "efficiency ceiling" in legend and not any(w in " ".join(legend) for w in OTHER_NAMES)
    plt.close(fig)


def test_page_01s_reference_rows_name_the_ceiling_and_keep_the_results_key():
    episode = SimpleNamespace(episode_return=0.3, collected_fraction=1.0, length=10)
    m = SimpleNamespace(runs={"random": [episode, episode]}, bounds=[0.6, 0.62])
    rows = system_model_page.reference_rows(m)
    assert "efficiency ceiling" in rows and "share of the ceiling (%)" in rows["random"]
    assert not any(w in " ".join([*rows, *rows["random"]]).lower() for w in OTHER_NAMES)


def test_every_reference_line_has_a_look():
    for name in ("planner (full knowledge)", "efficiency ceiling", "random"):
        assert plotting.reference_key(name) in plotting.REFERENCE_STYLE
    assert "upper bound" not in plotting.REFERENCE_STYLE


def test_page_08s_legends_count_layers_in_the_right_number():
    from uavdc_core.report.backbone_pages import smollm2_words
    assert smollm2_words(1) == "SmolLM2, 1 layer" and smollm2_words(2) == "SmolLM2, 2 layers"


def test_page_03s_critic_greedy_sentence_says_where_the_ranking_fails():
    """Issue 33: the sentence follows the paired intervals: the first spread around the data's actions
    whose interval lies below zero is where the critics' ranking fails."""
    def d(mean, ci=0.01):
        return {"mean": mean, "ci95": ci, "low": mean - ci, "high": mean + ci, "values": [mean, mean]}

    spreads = ["0.0", "0.05", "0.1", "0.3", "uniform"]
    greedy = {"spreads": spreads, "minus_base": {
        "behaviour": {"0.05": d(0.002, 0.05), "0.1": d(0.03), "0.3": d(-0.2), "uniform": d(-1.0)},
        "dt": {"0.05": d(0.0, 0.05), "0.1": d(0.0, 0.05), "0.3": d(-0.4), "uniform": d(-1.0)}}}
    text = offline_comparison.greedy_text(SimpleNamespace(greedy=greedy)).markdown
    assert "σ = 0.05 undecided, σ = 0.1 above the base, σ = 0.3 below the base" in text
    # uniform candidates ignore the base: page 03's table flies them once, against the SAC agent, as the text says
    own = text.split("around LLM-CRDT's own action: ")[1].split(" (by the paired")[0]
    assert "uniform" not in own and "level" not in text and "no worse" not in text
    assert "fails from σ = 0.3 around the data's actions on" in text
    greedy["minus_base"]["behaviour"]["0.3"] = d(0.0, 0.05)
    # where the ranking holds near the data, the closing names the cause the build shows: the critic term's weak pull
    log = {"step": list(range(20)), "grad/q_term": [0.5] * 10 + [0.02] * 10, "grad/dt": [1.0] * 20}
    far = offline_comparison.greedy_text(SimpleNamespace(greedy=greedy, records={"llm_crdt": [{"log": log}]})).markdown
    assert "ranking failing far from the data (candidates uniform in the box); near it no interval shows their choice below" in far and "critic term's share of its MSE term's force, given with" in far
    greedy["minus_base"]["behaviour"]["0.05"] = d(-0.1)
    assert "fails at the smallest spread" in offline_comparison.greedy_text(SimpleNamespace(greedy=greedy)).markdown
    for sp in spreads[1:]:
        greedy["minus_base"]["behaviour"][sp] = d(0.1)
    assert "holds at every spread" in offline_comparison.greedy_text(SimpleNamespace(greedy=greedy)).markdown


def test_an_early_renders_landing_page_says_what_is_still_training(tmp_path, monkeypatch):
    """While the studies train, the landing page of the early render says so under its title; the
    final render has no such banner."""
    from pathlib import Path

    from uavdc_core.report import book

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path / "results"))   # no results: every page not run yet
    root = Path(__file__).resolve().parents[1]
    pages = book.load_pages(root / "book" / "pages.yml")
    early = book.write_intro(root, "smoke", pages, tmp_path, early="the studies train for about 2 h more").read_text()
    title, _, rest = early.partition("\n")
    assert title.startswith("# ") and rest.lstrip().startswith("```{warning}\nAn early render: the studies train")
    final = book.write_intro(root, "smoke", pages, tmp_path).read_text()
    assert "An early render" not in final and final.partition("\n")[0] == title


def test_a_sweep_page_says_where_llm_crdt_stands_among_all_the_methods():
    """A sweep summary over DT alone hid that SAC led at every point (reader review): the closing
    section names the strongest other method at each point and LLM-CRDT against it."""
    from uavdc_core.report.study_pages import standing_words

    res = {"sweep": "omega_max", "methods": {"llm_crdt": {"0.8": {"mean": 0.096}, "1.0": {"mean": 0.30}},
                                             "dt": {"0.8": {"mean": 0.03}, "1.0": {"mean": 0.10}},
                                             "sac": {"0.8": {"mean": 0.175}, "1.0": {"mean": 0.27}}}}
    text = standing_words(res)
    assert "at $\\omega_{\\max}$ = 0.8 rad, against SAC: undecided (by the means 45.1 % lower: 0.096 against 0.175 MB/J)" in text
    assert "at $\\omega_{\\max}$ = 1.0 rad, against SAC: undecided (by the means 11.1 % higher" in text
    assert "no interval where a point has no per-seed values" in text     # the page's file holds none here
    # review 5, item 2: with per-seed values every point's gain has its paired interval, never "no interval"
    from uavdc_core.sim.evaluation import mean_ci
    for m, per in res["methods"].items():
        for v, s in per.items():
            per[v] = mean_ci([s["mean"] * 0.95, s["mean"] * 1.05])
    text = standing_words(res)
    assert "no interval" not in text and "the paired gain: each seed's difference in % of that method's mean" in text
    assert "against SAC: below (95 % interval −73.8 to −16.5 %; by the means 45.1 % lower: 0.096 against 0.175 MB/J" in text
    assert "per seed, each seed's own gain over the same seed's model: −45.1 %, −45.1 %" in text


def test_the_pages_without_claims_end_with_what_they_found(tmp_path, monkeypatch):
    """Page 02 and the claims page had no closing section (second reader review, class 12): page 02
    says which behaviour policies lie below the random policy, the claims page tallies its verdicts."""
    from uavdc_core.report import book
    from uavdc_core.report.results import save_results

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    ci = lambda m: {"mean": m, "ci95": 0.1, "n": 2}  # noqa: E731
    save_results("02_behaviour_policies", "syn", {
        "methods": {"td3": ci(0.092), "sac": ci(0.270)}, "reference": {"random": ci(0.165)},
        "datasets": {"SAC": {"mean return (MB/J)": 0.234}}})
    text = book.page_found("02_behaviour_policies", "syn", {"rows": []}, forest=[])
    assert text.startswith(f"## {book.FOUND_HEADING}")
    assert ("by the means alone, higher than the random policy's 0.165 (beyond +5 %): SAC 0.270 ± 0.100; close to it (less "
            "than 5 % apart): none; lower (beyond −5 %): TD3 0.092 ± 0.100") in text
    # review 4, item 31: both lists are hedged, by the intervals the claims page reads
    assert "above it: none; below it: none; overlapping it: TD3, SAC" in text
    assert "no method of this page is shown to fly better than at random, nor worse" in text
    # review 3 named the datasets as seed 0's; review 6, item 7 compares every seed's (tests/test_review6_prose.py)
    assert "seed-0 SAC agent's dataset" not in text and "seed by seed" not in text   # no per-seed values here
    rows = [{"page": "03_offline_comparison", "claim": "A", "verdict": "held"},
            {"page": "05_dataset_quality", "claim": "B", "verdict": "inconclusive"},
            {"page": "01_system_model", "claim": "audit", "verdict": "measured"}]
    claims = book.page_found(book.CLAIMS_PAGE, "syn", {"rows": rows}, forest=[])
    assert "Of the 2 claims of the paper on this page, 1 held, 1 inconclusive" in claims
    assert "* held: A." in claims and "* inconclusive: B." in claims


def test_page_05_says_when_the_dt_family_is_not_in_the_papers_order():
    """Review 2, class 6: on the smoke book's TD3 data DT > LLM-DT > LLM-CRDT went unsaid, the reverse
    of the paper's order; the closing section ranks the three on each dataset and says so."""
    from uavdc_core.report.study_pages import order_words

    res = {"quality": {"sac": {"dt": _summary(0.09), "llm_dt": _summary(0.22), "llm_crdt": _summary(0.25)},
                       "td3": {"dt": _summary(0.24), "llm_dt": _summary(0.20), "llm_crdt": _summary(0.17)}}}
    words = order_words(res)
    assert "on the SAC data LLM-CRDT 0.250 > LLM-DT 0.220 > DT 0.090 (the paper's order;" in words
    assert "on the TD3 data DT 0.240 > LLM-DT 0.200 > LLM-CRDT 0.170 (not the paper's LLM-CRDT > LLM-DT > DT;" in words
    res["quality"]["td3"] = {"dt": _summary(0.21), "llm_dt": _summary(0.20), "llm_crdt": _summary(0.191)}   # steps within ±5 %
    assert ("on the TD3 data DT 0.210 ≈ LLM-DT 0.200 ≈ LLM-CRDT 0.191 (not the paper's LLM-CRDT > LLM-DT > DT, though "
            "each step against it is close by the means (less than 5 % apart);") in order_words(res)
    assert order_words({"quality": {}}) == ""


def test_page_05_decides_each_step_of_an_order_on_its_paired_difference():
    """Review 4, item 15: page 05 ranked by whether the methods' own intervals overlap, against the
    book's rule; each step "a > b" now reads the paired difference a − b of Table p05-paired."""
    from uavdc_core.report.study_pages import order_words

    fam = {"dt": _summary(0.214), "llm_dt": _summary(0.199), "llm_crdt": _summary(0.193)}
    paired = {"llm_crdt-llm_dt": {"mean": -0.005, "ci95": 0.063}, "llm_crdt-dt": {"mean": -0.020, "ci95": 0.010},
              "llm_dt-dt": {"mean": -0.015, "ci95": 0.111}}
    words = order_words({"quality": {"td3": fam}, "paired": {"quality": {"td3": paired}}})
    assert "DT − LLM-DT paired +0.015 ± 0.111, undecided" in words      # the sign turned for the step's way
    assert "LLM-DT − LLM-CRDT paired +0.005 ± 0.063, undecided" in words
    assert "overlap" not in words and "{numref}`tbl-p05-paired`" in words
    paired["llm_dt-dt"] = {"mean": -0.015, "ci95": 0.005}              # now clear of zero: the step is shown
    assert "DT − LLM-DT paired +0.015 ± 0.005, above" in order_words(
        {"quality": {"td3": fam}, "paired": {"quality": {"td3": paired}}})
    paired["llm_dt-dt"] = {"mean": -0.001, "ci95": 0.002}              # inside ±5 % of LLM-DT's mean
    assert "paired +0.001 ± 0.002, within ±5 % of LLM-DT's mean;" in order_words(
        {"quality": {"td3": fam}, "paired": {"quality": {"td3": paired}}})


def test_page_05_checks_its_premise_that_the_td3_dataset_is_the_weaker(monkeypatch):
    """Review 4, item 6: the quality study takes the TD3 dataset to be weaker; the page says, seed by
    seed, whether it is at this build (here with trained collectors; review 8's untrained ones below)."""
    from uavdc_core.report import behaviour_page
    from uavdc_core.report import study_pages as p05
    trained = {"td3": {"per_seed": [{"seed": s, "steps": 400, "of_steps": 600, "validation_episodes": 5,
                                     "keep_best": True} for s in (0, 1)]}}
    monkeypatch.setattr(behaviour_page, "collecting_checkpoints", lambda prof: trained)
    d = p05.DatasetStudy(load_profile("smoke"), [1.0])
    d.__dict__["dataset_returns"] = {"sac": {0: 0.234, 1: 0.131}, "td3": {0: 0.186, 1: 0.20}}
    d.__dict__["q"] = {"sac": {m: {"mean": 0.2, "values": [0.2, 0.2]} for m in ("dt", "llm_dt", "llm_crdt")},
                       "td3": {m: {"mean": 0.2, "values": [0.2, 0.2]} for m in ("dt", "llm_dt", "llm_crdt")}}
    text = p05.premise_text(d).markdown
    assert "seed 0: SAC 0.234, TD3 0.186; seed 1: SAC 0.131, TD3 0.200" in text
    assert "weaker on 1 of the 2 seeds (0) only" in text
    # review 5, item 4: one seed is "that seed", and the average says which dataset is the weaker overall
    assert "holds on that seed alone" in text and "those alone" not in text
    assert "averaged over the seeds, SAC 0.182 and TD3 0.193 MB/J: the TD3 datasets are the stronger on average" in text
    d.__dict__["dataset_returns"] = {"sac": {0: 0.234, 1: 0.3}, "td3": {0: 0.186, 1: 0.20}}
    assert "On every seed the TD3 dataset is the weaker" in p05.premise_text(d).markdown
    d.__dict__["dataset_returns"] = {"sac": {0: 0.1, 1: 0.1}, "td3": {0: 0.186, 1: 0.20}}
    assert "premise does not hold" in p05.premise_text(d).markdown
    d.__dict__["dataset_returns"] = {"sac": {0: 0.234, 1: 0.3}, "td3": {0: 0.186, 1: 0.20}}
    for x in trained["td3"]["per_seed"]:
        x["steps"] = 0   # the untrained actor flew every seed's TD3 data: no seed meets the premise (review 8, B-6)
    text = p05.premise_text(d).markdown
    assert "holds on no seed" in text and "On every seed the TD3 dataset is the weaker" not in text


def test_a_sweeps_budget_check_names_its_points_with_their_units(monkeypatch):
    """The sweep rows' budget notes said "LLM-CRDT (at 0.8, 1.0)": the sweep's check names a point as
    the claims do ("ω_max = 0.8 rad"), its table row as the page's other tables ("$\\omega_{\\max}$ = 0.8 rad")."""
    from uavdc_core.pipeline import studies
    from uavdc_core.report import pages, study_pages
    from uavdc_core.report.where_tested import budget_gap

    monkeypatch.setattr(studies, "checked", lambda prof, study: True)
    monkeypatch.setattr(studies, "sweep_points", lambda prof, sweep, values: {v: None for v in values})
    monkeypatch.setattr(studies, "budget_checks", lambda points, results, label=str: {
        "points": {label(k): {"llm_crdt": {}} for k in points},
        "methods": {"llm_crdt": {"at_plateau": False, "not_at_plateau": [label(k) for k in points]}}})
    s = study_pages.SystemSettings(load_profile("smoke"), "omega_max", [0.8, 1.0])
    s.__dict__["results"] = {}
    assert list(s.check["points"]) == ["ω_max = 0.8 rad", "ω_max = 1.0 rad"]
    res = SimpleNamespace(budget_check=s.check["methods"], profile_sections=None)   # what budget_gap reads
    note, _ = budget_gap(res, ["llm_crdt"], "the azimuth sweep", "sweeps")
    assert note.endswith("LLM-CRDT (at ω_max = 0.8 rad, ω_max = 1.0 rad)"), note
    check = {"points": {k: {"dt": {"half": 0.1, "full": 0.1, "change": 0.0, "change_ci95": 0.1, "margin": 0.005,
                                   "status": "undetermined"}} for k in s.check["points"]},
             "methods": {"dt": {"at_plateau": False, "not_at_plateau": ["ω_max = 0.8 rad"]}}}
    point = {s.check_label(v): s.point(v) for v in s.values}
    table = pages.budget_view(check, {}, "x", point=lambda k: point.get(k, k))
    assert "$\\omega_{\\max}$ = 0.8 rad · DT" in table.rows
    assert "DT at $\\omega_{\\max}$ = 0.8 rad;" in table.caption


def _plateau(change: float, ci: float, margin: float, per: list[float], status: str = "undetermined") -> dict:
    return {"change": change, "change_ci95": ci, "margin": margin, "per_seed_change": per, "status": status}


def test_an_undetermined_budget_check_says_why_seeds_or_budget_would_decide_it():
    """Review 4, item 28: "lies close to the margin ... so no interval fits between them: a larger
    budget" left the reader to guess; the words say where the mean change lies against the margin,
    how narrow an interval a plateau needs, and so why a larger budget (or more seeds) decides it."""
    from uavdc_core.report.pages import decide_note, decide_words

    # review 14, B14-11: a row gives its kind and numbers, the remedy is said once under the table (decide_note)
    near_check = _plateau(0.00922, 0.202, 0.0113, [0.025, -0.0066])
    near = decide_words(near_check)
    assert "near the margin's edge (+0.00922 inside ±0.0113, 0.0021 from its edge; interval ±0.202" in near
    assert "a plateau needs an interval narrower than that distance" in decide_note([near_check])
    assert "a larger budget, the cheaper test" in decide_note([near_check]) and "between them" not in near
    rise_check = _plateau(0.075, 0.100, 0.013, [0.07, 0.08])
    rise = decide_words(rise_check)
    assert rise == "rise beyond the margin (+0.075 against ±0.013; interval ±0.1)"
    assert "a larger budget would show where the score levels off" in decide_note([rise_check])
    fall_check = _plateau(-0.127, 0.564, 0.004, [-0.1, -0.15])
    fall = decide_words(fall_check)
    assert fall == "fall beyond the margin (−0.127 against ±0.004; interval ±0.564)"   # review 6
    assert "a smaller or a larger budget" in decide_note([fall_check])
    spread = decide_words(_plateau(0.0013, 0.124, 0.0031, [0.0111, -0.0085]))
    assert spread.startswith("a wide interval near zero (changes +0.0111, −0.0085; interval ±0.124, margin ±0.0031: about ")
    few = decide_words(_plateau(0.0, 0.02, 0.01, [0.004, -0.004]))
    assert few.startswith("about ") and "training seeds would narrow the interval (now ±0.02)" in few
    crdt = {**_plateau(0.0, 0.0, 0.01, [0.0, 0.0], "critic undetermined"), "efficiency_status": "at plateau",
            "critic": _plateau(0.0013, 0.124, 0.0031, [0.0111, -0.0085])}
    assert decide_words(crdt).startswith("critics (their mean Q): a wide interval near zero")
    assert decide_words(_plateau(0.0, 0.001, 0.01, [0.0, 0.0], "at plateau")) == "–"


def test_two_methods_whose_means_print_alike_by_chance_are_said_to_be_a_coincidence(smoke):
    """Review 4, item 21: TD3 and DT both read 0.092 MB/J (19.2 % of the ceiling), a coincidence
    at the 5th decimal that a reader takes for a copy bug; the page says so, only when it happens."""
    from uavdc_core.report import audit, pages

    td3 = {"mean": 0.0922146, "ci95": 0.68, "values": [0.146, 0.0383]}
    dt = {"mean": 0.0922232, "ci95": 0.17, "values": [0.1057, 0.0788]}
    crdt = {"mean": 0.2495, "ci95": 1.38, "values": [0.1408, 0.3583]}
    llm_dt = {"mean": 0.2495, "ci95": 1.38, "values": [0.1406, 0.3583]}   # the same model nearly: seeds agree
    summary = {"td3": td3, "dt": dt, "llm_dt": llm_dt, "llm_crdt": crdt}
    assert pages.same_means(summary) == [("td3", "dt", 5)]
    words = pages.same_means_words(summary)
    assert words.startswith("TD3 and DT show the same mean, 0.092 MB/J, though they are different models")
    assert "part only at the 5th decimal (0.09221 against 0.09222)" in words and "coincidence" in words
    assert pages.same_means_words({"td3": td3, "dt": {**dt, "mean": 0.0931}}) == ""
    c = SimpleNamespace(summary={"td3": td3, "dt": dt})
    assert "coincidence" in offline_comparison.same_means_text(c).markdown
    assert offline_comparison.same_means_text(SimpleNamespace(summary={"td3": td3})) is None
    r03 = SimpleNamespace(upper_bound=0.48, methods={"td3": td3, "dt": dt, "llm_crdt": crdt}, critic_trust=None,
                          reference={"planner": {"mean": 0.41, "ci95": 0.1}, "random": {"mean": 0.165, "ci95": 0.1}})
    notes = {r.claim: r.note for r in audit.context_rows(r03)}
    assert notes["TD3: share of the efficiency ceiling"].startswith("the same share as DT by chance")


def test_page_01_and_page_08_say_what_their_own_measurements_mean():
    """Review 4, item 29: page 01's closing section restated Remark 1's row (calling itself "page
    01") and left its reference policies and ceilings unread; page 08's restated its two rows."""
    from uavdc_core.report import backbone_pages, book, system_model_page

    r01 = {"reference": {"random": {"mean": 0.165}, "planner": {"mean": 0.41}}, "upper_bound": 0.48,
           "table1_ceiling": {"mean": 2.354}, "lp_hungarian_max_gap": 0.0,
           "allocator_check": {"100x10": {"lp_ms": 96.5, "hungarian_ms": 0.068}, "5x10": {"lp_ms": 5.2, "hungarian_ms": 0.08}}}
    words = system_model_page.found_words(r01, load_profile("smoke").system)
    assert "between the full-knowledge planner's 0.410 MB/J (85.4 % of the ceiling) and the ceiling's 0.480" in words
    assert "flying at random reaches 0.165 (34.4 %)" in words
    assert "2.354 MB/J, is 4.9 times this build's" in words and "which alone gives 5.0 times" in words
    assert "costs 65 to 1419 times the Hungarian algorithm's time" in words
    assert "Table I's ceiling" not in system_model_page.found_words(r01, load_profile("paper").system)
    r08 = {"smollm2": [{"layers": n, "context_len": k, "mean": m} for n, k, m in
                       ((1, 3, 0.167), (1, 5, 0.250), (2, 3, 0.231), (2, 5, 0.273))]}
    words = backbone_pages.context_found(r08)
    assert "with SmolLM2, 1 layer, from 0.167 at K = 3 to 0.250 at K = 5 (+49.7 %)" in words
    assert "undecided at every depth; by the means higher at every depth" in words and "by the means higher at every K" in words
    r08["smollm2"][1]["mean"] = 0.1
    assert "by the means lower with 1 layer, higher with 2 layers" in backbone_pages.context_found(r08)
    rows = [{"page": "01_system_model", "claim": "Remark 1", "verdict": "held", "paper": "equal",
             "ours": "agree to the last bit, over page 01's random instances"}]
    text = book.page_found("01_system_model", "smoke", {"rows": rows}, forest=[])
    assert "over this page's random instances" in text and "page 01's" not in text


def test_the_figures_axes_say_what_the_papers_mb_is(smoke):
    """Review 4, item 30: "MB" reads as a megabyte to a wireless reader; the axes write the book's
    reading (10^6 bits: Mbit), every page's banner says it once, and the landing page says what
    the paper's "maximum azimuth angle" is."""
    from pathlib import Path

    from uavdc_core.report import book, pages

    assert plotting.data_unit(1e6) == "Mbit" and plotting.data_unit(8e6) == "MByte" and plotting.data_unit(1e3) == "MB"
    assert plotting.EFFICIENCY == "energy efficiency (Mbit/J)" and "(Mbit)" in plotting.SWEEP_AXIS["d_max"]
    fig, (a1, a2) = plt.subplots(1, 2)
    plotting.plot_channel(a1, a2, smoke.system)
    assert a2.get_ylabel() == "rate on one RB (Mbit/s)"
    plt.close(fig)
    words = pages.data_unit_words(smoke.system)
    assert words.startswith("Data are in the paper's unit, MB, read here as 1,000,000 bits (a megabit, not a megabyte")
    assert words.endswith("the figures' axes Mbit.")
    root = Path(__file__).resolve().parents[1]
    template = (root / book.INTRO_TEMPLATE).read_text()
    assert "half-angle of the UAV's coverage cone from the vertical" in template and "{{data_unit}}" in template


def test_the_two_sac_n_figures_point_to_each_other(smoke):
    """Review 4, item 24: the same SAC-N models are drawn on page 02 and page 03 with other panels
    and axes; each figure names the other."""
    import json
    from pathlib import Path

    keys = ("sac_n/alpha", "sac_n/entropy", "q/mean", "q/policy", "q/std")
    log = {"step": list(range(20)), **{k: [1.0 + 0.01 * i for i in range(20)] for k in keys}}
    c = SimpleNamespace(records={"sac_n": [{"log": log}]}, target_entropy=-3.0)
    fig = offline_comparison.sac_n_figure(c)
    assert "{numref}`fig-p02-sacn`" in fig.caption
    plt.close(fig.fig)
    nb = json.loads((Path(__file__).resolve().parents[1] / "notebooks" / "02_behaviour_policies.ipynb").read_text())
    cell = next("".join(x["source"]) for x in nb["cells"] if '"p02-sacn"' in "".join(x["source"]))
    assert "{numref}`fig-p03-sac-n`" in cell


def test_a_page_that_trains_in_its_kernel_prints_no_step_time_line(capsys, monkeypatch):
    """With one worker a page's kernel trains its own models; the step-time line is for a terminal
    and would show in the built page as a raw log line (the browser test's raw-name check)."""
    import types

    from uavdc_core.learn.crdt import training
    from uavdc_core.report import pages

    monkeypatch.setattr(training.StepTimeReport, "reported", False)
    monkeypatch.setenv("TQDM_DISABLE", "1")   # what scripts/build_book.py gives its kernels
    pages.setup()
    run = types.SimpleNamespace(step_started=0.0, learner=types.SimpleNamespace(method="llm_crdt"),
                                cfg=types.SimpleNamespace(precision="fp32"))
    training.StepTimeReport(0.1).on_step(run, 2)
    assert "a training step takes" not in capsys.readouterr().out
    monkeypatch.delenv("TQDM_DISABLE")        # a reader running the notebook keeps the line
    monkeypatch.setattr(training.StepTimeReport, "reported", False)
    pages.setup()
    training.StepTimeReport(0.1).on_step(run, 2)
    assert "a training step takes" in capsys.readouterr().out


def test_page_03s_verdict_says_level_as_within_the_margin_of_the_strongest_method():
    """A 5-seed build at 6400 steps read "LLM-CRDT is within ±5 % it" on page 03: each paired outcome is a clause."""
    from uavdc_core.report.offline_comparison import _against
    from uavdc_core.report.verdicts import WITHIN, WORD
    assert [_against(WORD[o]) for o in (1, -1, 0, WITHIN)] == ["above it", "below it", "undecided against it",
                                                               "within ±5 % of it"]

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
    assert "ranking failing only far from the data" in far and "critic term has 2 % of its MSE term's force" in far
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
    assert "at $\\omega_{\\max}$ = 0.8 rad, 45.1 % below SAC (0.096 against 0.175 MB/J)" in text
    assert "at $\\omega_{\\max}$ = 1.0 rad, 11.1 % above SAC" in text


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
    assert "above the random policy's mean (0.165): SAC 0.270 ± 0.100; below it: TD3 0.092 ± 0.100" in text
    assert "the seed-0 SAC agent's dataset, whose episodes return 0.234 MB/J on average" in text  # review 3: one seed's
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
                       "td3": {"dt": _summary(0.21), "llm_dt": _summary(0.20), "llm_crdt": _summary(0.19)}}}
    words = order_words(res)
    assert "on the SAC data LLM-CRDT 0.250 > LLM-DT 0.220 > DT 0.090 (the paper's order)" in words
    assert ("on the TD3 data DT 0.210 > LLM-DT 0.200 > LLM-CRDT 0.190 (not the paper's LLM-CRDT > LLM-DT > DT; the "
            "intervals of DT and LLM-DT, LLM-DT and LLM-CRDT overlap)") in words  # review 3: ties said
    assert order_words({"quality": {}}) == ""


def test_page_05_checks_its_premise_that_the_td3_dataset_is_the_weaker():
    """Review 4, item 6: the quality study takes the TD3 dataset to be weaker; the page says, seed by
    seed, whether it is at this build."""
    from uavdc_core.report import study_pages as p05
    d = p05.DatasetStudy(load_profile("smoke"), [1.0])
    d.__dict__["dataset_returns"] = {"sac": {0: 0.234, 1: 0.131}, "td3": {0: 0.186, 1: 0.20}}
    text = p05.premise_text(d).markdown
    assert "seed 0: SAC 0.234, TD3 0.186; seed 1: SAC 0.131, TD3 0.200" in text
    assert "weaker on 1 of the 2 seeds (0) only" in text
    d.__dict__["dataset_returns"] = {"sac": {0: 0.234, 1: 0.3}, "td3": {0: 0.186, 1: 0.20}}
    assert "On every seed the TD3 dataset is the weaker" in p05.premise_text(d).markdown
    d.__dict__["dataset_returns"] = {"sac": {0: 0.1, 1: 0.1}, "td3": {0: 0.186, 1: 0.20}}
    assert "premise does not hold" in p05.premise_text(d).markdown

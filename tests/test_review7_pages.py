"""Reader review 7 of the smoke book: the pages' mends (the item numbers are the review's), each on
synthetic results built to break it. The numbers echo the smoke book's, where the review found them."""
from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from uavdc_core import load_profile  # noqa: E402
from uavdc_core.sim.evaluation import mean_ci  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _markdown(notebook: str) -> str:
    cells = json.loads((ROOT / "notebooks" / notebook).read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


def _s(*values: float) -> dict:
    return {**mean_ci(list(values)), "wall_s": 0.196, "n_trainable": 10}


def _curves(start: dict[str, list[float]], first_step: int = 0) -> dict[str, list[dict]]:
    return {a: [{"steps": [first_step, 200, 400], "returns": [v, v, 0.3]} for v in vals] for a, vals in start.items()}


# -- item 1: the agents before any update, not the random policy, are the floor -------------------------
def test_the_untrained_agents_are_read_from_step_0_of_their_curves_only():
    from uavdc_core.report.behaviour_page import untrained_scores
    u = untrained_scores(_curves({"sac": [0.293, 0.320], "td3": [0.198, 0.186]}))
    assert u["sac"]["values"] == [0.293, 0.320] and u["td3"]["values"] == [0.198, 0.186]
    assert untrained_scores(_curves({"sac": [0.293, 0.320]}, first_step=100)) == {}   # an offline method's curve
    assert "bc" not in untrained_scores({**_curves({"sac": [0.3, 0.3]}), **_curves({"bc": [0.2, 0.2]})})


def test_page_02_says_an_untrained_agent_beats_random_and_which_agents_end_below_their_start():
    from uavdc_core.report.behaviour_page import untrained_scores, untrained_words
    u = untrained_scores(_curves({"sac": [0.294, 0.320], "td3": [0.198, 0.186]}))
    # SAC's seed 0 ends 2 % above its start: level, within the margin, so it counts for neither side
    methods = {"sac": _s(0.300, 0.221), "td3": _s(0.146, 0.038), "bc": _s(0.268, 0.190)}
    words = untrained_words(methods, u, mean_ci([0.177, 0.154]))
    assert "SAC 0.307 ± " in words and "(per seed 0.294, 0.320), by the means above the random policy's 0.165" in words
    # review 8, B-8: the intervals overlap random's, so "above" is by the means, and the per-episode fact is given
    assert "(intervals overlapping; each seed's mean above every one of random's 2 episodes)" in words
    assert "an untrained agent already lies above it by the means" in words
    assert "Beating the random policy therefore does not show that a method has learned where to fly" in words
    assert "above the untrained SAC agent's 0.307 (beyond +5 %): none" in words
    assert "TD3 on every seed (0.198 → 0.146, 0.186 → 0.038) and SAC on 1 of the 2 seeds (0.320 → 0.221)" in words
    # an agent that ends above its start on every seed is not named; a random policy above both: no "already does"
    up = untrained_words({"sac": _s(0.4, 0.4)}, untrained_scores(_curves({"sac": [0.2, 0.2]})), mean_ci([0.3, 0.3]))
    assert "lowers" not in up and "already does" not in up and "below the random policy's 0.300" in up
    assert untrained_words(methods, {}, mean_ci([0.177, 0.154])) == ""


def test_page_02s_table_and_figure_draw_the_references_beside_the_agents():
    from uavdc_core.report import behaviour_page
    smoke = load_profile("smoke")
    ref = {"planner": mean_ci([0.418, 0.401]), "random": mean_ci([0.177, 0.154]), "upper_bound": mean_ci([0.49, 0.47])}
    u = behaviour_page.untrained_scores(_curves({"sac": [0.293, 0.320]}))
    table = behaviour_page.methods_table(smoke, {"bc": _s(0.268, 0.190)}, ref, u)
    assert "untrained SAC agent (step 0)" in table.rows and table.rows["untrained SAC agent (step 0)"]["seeds"] == 2
    assert table.fmt["train time (s)"] == "{:.1f}"        # BC's 0.196 s printed "0"
    assert "step 0 of {numref}`fig-p02-behaviour`" in table.caption
    assert "untrained" not in behaviour_page.methods_table(smoke, {"bc": _s(0.268, 0.190)}, ref).caption
    online = {a: [{"curve": c} for c in cs] for a, cs in _curves({"sac": [0.29, 0.32], "td3": [0.2, 0.19]}).items()}
    fig = behaviour_page.learning_figure(smoke, online, ref)
    legend = [t.get_text() for ax in fig.fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    assert {"random policy", "planner (full knowledge)", "SAC", "TD3"} <= set(legend)
    # review 8, B-12: the curve is flat up to learning_starts (200 at smoke): every point there is untrained
    assert "dash-dotted: the random policy" in fig.caption and "(step 0, 200: the flat first segment) is each agent " \
        "before any update" in fig.caption
    plt.close(fig.fig)


def test_page_03s_table_holds_the_random_policy_and_the_untrained_agents():
    from uavdc_core.report import offline_comparison
    curves = _curves({"sac": [0.293, 0.320], "td3": [0.198, 0.186]})
    c = SimpleNamespace(profile=load_profile("smoke"), summary={"dt": _s(0.106, 0.079), "llm_crdt": _s(0.14, 0.36)},
                        records={a: [{"curve": x} for x in cs] for a, cs in curves.items()},
                        reference={"planner": mean_ci([0.418, 0.401]), "random": mean_ci([0.177, 0.154]),
                                   "upper_bound": mean_ci([0.49, 0.47])}, behaviour=_s(0.234, 0.131), upper_bound=0.48)
    rows = offline_comparison.methods_table(c).rows
    assert {"untrained SAC agent (step 0)", "untrained TD3 agent (step 0)", "random"} <= set(rows)
    assert rows["untrained TD3 agent (step 0)"]["ours (MB/J)"] == pytest.approx(0.192)


def test_page_01s_closing_no_longer_calls_random_the_floor_where_an_untrained_agent_beats_it():
    from uavdc_core.report import system_model_page
    from uavdc_core.report.behaviour_page import untrained_scores
    r01 = {"reference": {"random": {"mean": 0.165}, "planner": {"mean": 0.41}}, "upper_bound": 0.48}
    system = load_profile("smoke").system
    words = system_model_page.found_words(r01, system, untrained_scores(_curves({"sac": [0.294, 0.320]})))
    assert "flying at random reaches 0.165 (34.4 %); the untrained SAC agent (step 0: its actor before any update) already reaches 0.307 by the means (64.0 % of the ceiling" in words
    assert "beating the random policy does not show that a method has learned where to fly" in words
    assert "the score a learned method must beat" not in words
    assert "flying at random reaches 0.165 (34.4 %)." in system_model_page.found_words(r01, system)


# -- item 2: the TD3 datasets flown by the untrained TD3 agent -----------------------------------------------
def _collecting(td3_steps: list[int]) -> dict:
    per = lambda steps: [{"seed": i, "steps": s, "of_steps": 600, "validation": 0.2, "validation_episodes": 5,  # noqa: E731
                          "efficiency": 0.19, "keep_best": True} for i, s in enumerate(steps)]
    return {"sac": {"per_seed": per([400, 400]), **mean_ci([0.32, 0.32])},
            "td3": {"per_seed": per(td3_steps), **mean_ci([0.198, 0.186])}}


def test_a_step_0_collector_is_named_the_untrained_actor_beside_the_papers_trained_agent():
    from uavdc_core.report.behaviour_page import collecting_how, collecting_text, untrained_collector_words
    col = _collecting([0, 0])
    assert "step 0 is its actor before any update, so the untrained TD3 agent (+ exploration noise) flew its data" in \
        collecting_how(col, "td3")
    words = untrained_collector_words(col)
    assert words.startswith("On every seed (2 of 2) no update had shaped the TD3 actor that flew the TD3 datasets") \
        and "the paper's TD3 data come from a trained TD3 agent" in words
    assert untrained_collector_words(_collecting([0, 400])).startswith("On seed 0 (1 of 2)")
    assert untrained_collector_words(_collecting([400, 400])) == "" and "untrained" not in collecting_how(
        _collecting([400, 400]), "td3")
    last = {"sac": mean_ci([0.319, 0.221]), "td3": mean_ci([0.146, 0.038])}
    assert "a trained TD3 agent." in collecting_text(col, last).markdown


def test_page_05s_reading_of_narrow_td3_data_gives_the_untrained_collector_first():
    from uavdc_core.report.behaviour_page import SECTOR
    from uavdc_core.report.found_pages import quality_found
    data = {"sac": {s: {"std (MB/J)": 0.07, SECTOR: 0.225} for s in ("0", "1")},
            "td3": {s: {"std (MB/J)": 0.009, SECTOR: x} for s, x in (("0", 0.75), ("1", 0.525))}}
    fam = lambda v: {m: mean_ci(v) for m in ("dt", "llm_dt", "llm_crdt")}  # noqa: E731
    r05 = {"quality": {"sac": fam([0.05, 0.13]), "td3": {**fam([0.25, 0.15]), "dt": mean_ci([0.171, 0.253])}}}
    r02 = {"seed_datasets": data, "collecting": _collecting([0, 0]), "profile": "smoke"}
    words = quality_found(r05, r02)
    assert "75 %, 52.5 % of TD3's actions point into one 45° sector against 22.5 %, 22.5 % of SAC's" in words
    assert "A plainer cause comes first for the data themselves: on every seed (2 of 2) the TD3 data are flown by " \
        "the untrained TD3 agent, its actor before any update plus Gaussian noise" in words
    assert "Gaussian noise of σ = 0.1" in words and "a trained TD3 agent" in words
    assert "plainer cause" not in quality_found(r05, {**r02, "collecting": _collecting([0, 400])})


# -- items 4 and 12: the sweeps' closing sentences ---------------------------------------------------------
def _sweep(sweep: str, crdt_llm_gap: float = 0.0, td3: tuple = (0.088, 0.092)) -> dict:
    pts = ("10", "20")
    dt = {"10": _s(0.05, 0.03), "20": _s(0.09, 0.09)}
    llm = {"10": _s(0.13, 0.13), "20": _s(0.25, 0.25)}
    crdt = {v: _s(*(x + crdt_llm_gap for x in llm[v]["values"])) for v in pts}
    return {"sweep": sweep, "methods": {"td3": {v: _s(t, t) for v, t in zip(pts, td3)}, "dt": dt, "llm_dt": llm,
                                        "llm_crdt": crdt}}


def test_a_sweep_page_says_llm_crdt_lies_above_dt_at_every_pair_and_whose_gain_that_is():
    from uavdc_core.report.study_pages import over_dt_words
    words = over_dt_words(_sweep("n_devices"))
    assert "LLM-CRDT lies above DT on every seed at every point (4 of 4)" in words
    assert "LLM-DT lies above DT on every seed at every point (4 of 4)" in words
    assert "within ±5 % of LLM-DT's mean at every point" in words and "it is shown at N = 20 only, not at 1 of 2 points" in words
    apart = over_dt_words(_sweep("n_devices", crdt_llm_gap=0.05))   # the critic adds beyond the margin
    assert "at no point" in apart and "gain over DT is LLM-DT's" not in apart
    assert over_dt_words({"sweep": "n_devices", "methods": {"dt": {}}}) == ""


def test_the_n_and_d_max_pages_say_whether_every_method_rises():
    from uavdc_core.report.study_pages import rise_words
    words = rise_words(_sweep("n_devices"))
    assert "the efficiency rises with $N$, from N = 10 to N = 20, for every method" in words
    assert "Fig. 5 (a) says it of all approaches" in words
    falls = rise_words(_sweep("d_max", td3=(0.092, 0.083)))
    assert "for every method but TD3 (falls)" in falls and "states no such trend" in falls   # one step: no "throughout"
    assert rise_words(_sweep("height")) == ""


def test_page_05s_order_counts_the_seeds_of_each_step():
    from uavdc_core.report.study_pages import order_words
    fam = {"dt": _s(0.05, 0.13), "llm_dt": _s(0.09, 0.41), "llm_crdt": _s(0.09, 0.41)}
    words = order_words({"quality": {"sac": fam}})
    assert "; the paper's order seed by seed, LLM-CRDT against LLM-DT level on every seed (each seed's own gain inside ±5 %), LLM-CRDT " \
           "against DT above on every seed (2 of 2), LLM-DT against DT above on every seed (2 of 2))" in words
    fam["dt"] = _s(0.3, 0.45)    # the TD3 data's reversal: DT above LLM-CRDT on both seeds
    assert "LLM-CRDT against DT below on every seed (2 of 2)" in order_words({"quality": {"td3": fam}})


# -- item 11: the paper's own reading of its full-fine-tuning row ----------------------------------------
def test_page_07_reads_the_full_row_as_the_paper_labels_it():
    from uavdc_core.report import backbone_pages, paper
    gpt2 = backbone_pages.gpt2_counts()
    words = backbone_pages.full_rank_words(gpt2, paper.TABLE_II["full"][1] - paper.TABLE_II[0][1])
    assert "$r = d_{\\rm LLM}$ = 768" in words and "55,296 × 768 = 42,467,328" in words
    assert "not the row's 212,066,996, so neither reading" in words
    assert "does not say what its full-fine-tuning row counts" not in backbone_pages.gpt2_text().markdown


# -- items 7, 13 and 15: wording ------------------------------------------------------------------------
def test_a_backbone_cut_to_one_layer_is_its_first_layer():
    from uavdc_core.report.pages import describe_backbone, first_layers_words
    assert first_layers_words([1], 30) == "its first layer (of 30 layers)"
    assert first_layers_words([2], 30) == "its first 2 layers (of 30)"
    assert first_layers_words([1, 2], 30) == "its first layer or first 2 layers (of 30)"   # review 9, B9-9
    assert first_layers_words([2, 4], 30) == "its first 2 or 4 layers (of 30)"
    assert "1 of 30" not in describe_backbone({"name": "smollm2", "n_layers": 1, "n_layers_full": 30})


def test_the_budget_check_is_glossed_by_the_rules_meaning():
    intro, p03 = (ROOT / "book" / "intro.md").read_text(), _markdown("03_offline_comparison.ipynb")
    for text in (intro, p03):
        assert "more training would not" not in text
    assert "did not move between half and full\n  budget by ±5 % or more" in intro
    assert "not move between half and full budget by ±5 % or more" in p03
    assert "where it was)" not in p03          # the sentence that did not parse at smoke


def test_page_05s_overview_names_the_papers_grid_and_the_untrained_collector():
    text = _markdown("05_dataset_quality.ipynb")
    assert "with 10–100 % of the SAC dataset" not in text and "the paper's grid, 10–100 %" in text
    assert "its TD3 data come from a trained TD3 agent" in text


def test_table_2_3_says_it_merges_the_figures_sectors(monkeypatch):
    from uavdc_core.report import behaviour_page, offline_comparison
    caption = behaviour_page.heading_table({"SAC": {behaviour_page.SECTOR: 0.225, "uniform would be": 0.125}}).caption
    assert "two adjacent sectors of {numref}`fig-p02-heading` merged" in caption
    monkeypatch.setattr(offline_comparison, "late_pull_ratio", lambda c: float("nan"))
    c = SimpleNamespace(paired={"llm_crdt-llm_dt": mean_ci([0.0001, -0.0001])}, summary={"llm_dt": _s(0.25, 0.25)},
                        evidence={0: {"q_over_return": 1.412, "correlation": 0.584}, 1: {"q_over_return": 1.019,
                                                                                        "correlation": 0.369}},
                        critic_check={"status": "undetermined"})
    words = offline_comparison.critic_effect_text(c).markdown
    assert "Q / return = 1.22 (seed 0: 1.41, seed 1: 1.02)." in words
    # §3.6 answers its heading from these numbers (review 24, B24-6): seed 0's scale is 41 % off, the check undetermined
    assert ("Has the critic learned? Held out, its Q is off the return by +41.2 % on seed 0 and +1.9 % on seed 1 and "
            "correlates with it at 0.58 on seed 0 and 0.37 on seed 1") in words, words
    assert "that the critics have learned the returns is not shown at this build" in words


def test_the_closing_sections_count_a_seed_within_the_margin_as_level():
    """found_pages.seeds_above_words follows the one per-seed rule (rules.seed_sides): page 07's "r = 0
    lies above r = 4 on every seed" must not count a seed 3.9 % apart, inside the ±5 % margin."""
    from uavdc_core.report.found_pages import seeds_above_words
    assert seeds_above_words({"0": 0.30, "1": 0.29}, {"0": 0.20, "1": 0.20}) == "on every seed (2 of 2)"
    assert seeds_above_words({"0": 0.30, "1": 0.3125}, {"0": 0.20, "1": 0.3004}) == \
        "on 1 of the 2 seeds (0; seed 1 level, its own gain inside ±5 %)"
    assert seeds_above_words({"0": 0.20, "1": 0.30}, {"0": 0.21, "1": 0.40}) == \
        "on no seed (of 2; seed 0 level, its own gain inside ±5 %; seed 1 below)"

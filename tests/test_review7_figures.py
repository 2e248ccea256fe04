"""Review 7's findings on the landing page's forest plot (item 9), the ceiling audit (item 10), the
untrained agents beside the random policy (item 1's audit row) and the figures (item 13), each on a
small record built to break the rule it checks."""
from __future__ import annotations

import dataclasses

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from uavdc_core.report.results import OfflineComparisonResults, save_results  # noqa: E402
from uavdc_core.sim.evaluation import mean_ci  # noqa: E402

SECTIONS = {"system": {}, "studies": {"overrides": {}}}


def seeds(*values):
    return mean_ci(list(values))


# -- item 9: the LoRA claim's gains on the forest plot ---------------------------------------------------
def _lora(tmp_path, monkeypatch, efficiency):
    """Page 07's results alone, at the smoke profile (whose system the forest's caption names), in a
    results folder of this test's own."""
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    save_results("07_lora_rank", "smoke", {"efficiency": efficiency, "profile_sections": SECTIONS})


def test_the_forest_sets_the_lora_gains_against_what_table_ii_implies(tmp_path, monkeypatch):
    from uavdc_core.report import paper, rules
    from uavdc_core.report.forest import forest_rows
    e = {"0": seeds(0.3, 0.32), "16": seeds(0.25, 0.36), "full": seeds(0.11, 0.04)}
    _lora(tmp_path, monkeypatch, e)
    rows = [r for r in forest_rows("smoke") if r.page == "07_lora_rank"]
    assert [r.where for r in rows] == ["of r = 16 over r = 0", "of full fine-tuning over r = 0"]
    t2 = paper.TABLE_II
    for r, k in zip(rows, (16, "full")):   # the paper's gain from its own efficiencies, never typed
        assert r.derived and r.paper == round(100 * (t2[k].efficiency / t2[0].efficiency - 1), 1)
        assert r.ours == rules.seed_gain(e[str(k)], e["0"]) and r.has_interval
        assert "Table II implies" in r.figure_label


def test_a_rank_the_grid_lacks_has_no_forest_row(tmp_path, monkeypatch):
    from uavdc_core.report.forest import forest_rows
    _lora(tmp_path, monkeypatch, {"0": seeds(0.3, 0.32), "4": seeds(0.2, 0.3), "full": seeds(0.11, 0.04)})
    assert [r.where for r in forest_rows("smoke") if r.page == "07_lora_rank"] == ["of full fine-tuning over r = 0"]


def test_the_forest_marks_a_derived_gain_apart_and_its_caption_counts_claims(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    from uavdc_core.report.claims import CLAIMS
    from uavdc_core.report.forest import forest_markdown, forest_rows, plot_forest
    _lora(tmp_path, monkeypatch, {"0": seeds(0.3, 0.32), "16": seeds(0.25, 0.36), "full": seeds(0.11, 0.04)})
    rows = [r for r in forest_rows("smoke") if r.has_interval]
    ax = Figure().add_subplot()
    plot_forest(ax, rows)
    squares = [ln for ln in ax.lines if ln.get_marker() == "s"]
    assert len(squares) == 2 and sorted(ln.get_xdata()[0] for ln in squares) == sorted(r.paper for r in rows)
    assert "the gain the paper's Table II implies" in [t.get_text() for t in ax.get_legend().get_texts()]
    md = forest_markdown("smoke", tmp_path)   # the smoke profile's system words, this test's results
    assert "open square is the gain that the paper's Table II efficiencies" in md
    assert "state no percentage" not in md
    shown = {r.claim for r in forest_rows("smoke")}
    assert f"The {len(CLAIMS) - len(shown)} other claims state no gain in %" in md   # claims, not rows


def test_a_claims_rows_are_said_together_each_against_the_papers_figure(tmp_path, monkeypatch):
    from uavdc_core.report.forest import claim_sentence, forest_rows
    _lora(tmp_path, monkeypatch, {"0": seeds(0.3, 0.32), "16": seeds(0.25, 0.36), "full": seeds(0.11, 0.04)})
    words = claim_sentence([r for r in forest_rows("smoke") if r.page == "07_lora_rank"])
    first, second = words.split("; our paired gain ")
    assert first.startswith("our paired gain of r = 16 over r = 0 is ") and "96.3 % that the paper's Table II implies" in first
    assert second.startswith("of full fine-tuning over r = 0 is ") and "51.9 % that the paper's Table II implies" in second


# -- item 10: the hover-aware ceiling in every audit row, under both readings of the MB --------------------
def _audit():
    """The audit rows of the paper's default point and four of its LoRA ranks (Table II)."""
    from uavdc_core.report.audit import ceiling_rows
    from uavdc_core.report.results import LoraRankResults, SystemModelResults
    r01 = SystemModelResults.from_dict({"table1_ceiling": {"mean": 2.384, "min": 2.35, "max": 2.44}})
    r03 = OfflineComparisonResults.from_dict({
        "methods": {"llm_crdt": seeds(0.2, 0.3)}, "behaviour_dataset": seeds(0.2, 0.3), "upper_bound": 0.5,
        "paper": {"llm_crdt": 2.2975}, "reference": {"planner": seeds(0.4, 0.41), "random": seeds(0.1, 0.2)}})
    r07 = LoraRankResults.from_dict({"efficiency": {"0": seeds(1.0, 1.1)}, "paper": {
        "0": [1.1704, 0, 0], "16": [2.2975, 0, 0], "24": [2.3945, 0, 0], "32": [2.4632, 0, 0]}})
    return {r.claim: r for r in ceiling_rows(r01, r03, r07)}


def test_the_hover_aware_ceiling_is_computed_under_each_reading_of_the_mb():
    from uavdc_core.report.audit import MB_READINGS, expected_ceiling, hover_aware_ceiling
    from uavdc_core.sim.config import SystemConfig
    from uavdc_core.sim.evaluation import make_env
    e, cfg = expected_ceiling(), SystemConfig()
    assert list(e["hover"]) == list(dict.fromkeys((cfg.data_unit_bits, *MB_READINGS)))
    env = make_env(cfg)
    data = np.array([env.reset(seed=s)[1]["total_data"] for s in range(500)])
    for bits, h in e["hover"].items():   # a fresh draw of 500 episodes lies within a few SEs of the 50,000's mean
        fresh = hover_aware_ceiling(dataclasses.replace(cfg, data_unit_bits=bits), data).mean()
        assert abs(fresh - h["mean"]) < 5 * h["sd"] / np.sqrt(500)
    assert e["hover"][8e6]["mean"] < e["hover"][1e6]["mean"] < e["mean"]   # a slower RB charges more hover


def test_every_audit_row_gives_the_hover_aware_ceiling_and_what_each_reading_rules_out():
    from uavdc_core.report.audit import expected_ceiling
    audit = _audit()
    e = expected_ceiling()
    h1, h8 = e["hover"][1e6], e["hover"][8e6]
    assert len(audit) == 4
    for claim, row in audit.items():
        v = float(row.paper.split()[0])
        assert row.ours.endswith(f"{100 * v / h1['mean']:.1f} % of the hover-aware one")
        assert f"The expected ceiling is {e['mean']:.3f} MB/J" in row.context   # the caption's, with the hover values
        assert f"read as 8·10⁶ bits it is {h8['mean']:.3f} MB/J" in row.note, claim
    note = {k: next(r.note for c, r in audit.items() if f"r = {k}" in c) for k in (0, 16, 24, 32)}
    assert note[0].endswith("which rules nothing out")
    assert note[24].count("not ruled out for a single draw, only as a mean over") == 3   # every bound's, by a mean
    assert note[32].count("ruled out at the one-sided 5 % level even for a single draw") == 3   # the same words
    assert "even for a single draw" not in note[24]   # the landing page's out-of-reach words stay the no-hover bound's
    # the default point says what the hover-aware bound rests on, and both of its values
    assert "with 1 MB read as 10⁶ bits" in note[16] and "holds whatever a MB is in bits" in note[16]
    assert "that ceiling depends on the reading of the MB" in note[16] and f"{h8['mean']:.3f}" in note[16]


def test_the_episodes_are_called_an_illustration_once():
    audit = _audit()
    notes = [r.note for r in audit.values()]
    assert sum("(an illustration: the paper did not fly them" in n for n in notes) == 1
    assert "(an illustration" in notes[0]
    assert all("evaluation episodes" in n for n in notes)


def test_the_hover_reading_words_give_both_readings():
    from uavdc_core.report.audit import expected_ceiling, hover_reading_words
    e = expected_ceiling()
    words = hover_reading_words()
    assert f"{e['hover'][1e6]['mean']:.3f} MB/J with 1 MB read as 10⁶ bits" in words
    assert f"{e['hover'][8e6]['mean']:.3f} with 8·10⁶ bits" in words


# -- item 1's audit row: the untrained agents beside the random policy --------------------------------------
def _r03(**methods):
    m = {"td3": seeds(0.05, 0.15), "sac": seeds(0.32, 0.22), "dt": seeds(0.10, 0.08), "llm_crdt": seeds(0.5, 0.52)} | methods
    return OfflineComparisonResults.from_dict({"methods": m, "upper_bound": 0.5, "behaviour_dataset": seeds(0.2, 0.3),
                                               "reference": {"planner": seeds(0.4, 0.41), "random": seeds(0.18, 0.15)}})


R02 = {"curves": {"sac": [{"steps": [0, 200, 600], "returns": [0.293, 0.293, 0.319]},
                          {"steps": [0, 200, 600], "returns": [0.320, 0.320, 0.221]}],
                  "td3": [{"steps": [0, 600], "returns": [0.198, 0.146]}, {"steps": [0, 600], "returns": [0.186, 0.038]}],
                  "bc": [{"steps": [100, 200], "returns": [0.25, 0.27]}, {"steps": [100, 200], "returns": [0.1, 0.2]}]}}


def test_the_learned_methods_are_set_against_the_untrained_agents():
    from uavdc_core.report.audit import UNTRAINED, context_rows
    from uavdc_core.report.pages import fmt_ci
    rows = {r.claim: r for r in context_rows(_r03(), R02)}
    row, sac0 = rows[UNTRAINED], seeds(0.293, 0.320)
    assert f"SAC {fmt_ci(sac0, unknown='')}" in row.ours and "TD3 0.192" in row.ours and "BC" not in row.ours.split(";")[0]
    assert "each method against the untrained SAC agent, paired by training seed: above: LLM-CRDT;" in row.ours
    ratio = sac0["mean"] / 0.165
    assert f"already scores {ratio:.2f} times the random policy" in row.note
    assert "SAC on 1 of 2 seeds, TD3 on 2 of 2 seeds" in row.note   # their last checkpoints below their own start
    assert "next row" in rows["Learned methods against the random policy"].note
    assert list(rows).index(UNTRAINED) == list(rows).index("Learned methods against the random policy") + 1


def test_no_untrained_row_where_no_curve_starts_at_step_0():
    from uavdc_core.report.audit import UNTRAINED, context_rows
    late = {"curves": {m: [{"steps": [100, 200], "returns": [0.2, 0.3]}] for m in ("sac", "td3")}}
    rows = {r.claim: r for r in context_rows(_r03(), late)}
    assert UNTRAINED not in rows and "next row" not in rows["Learned methods against the random policy"].note


def test_an_untrained_agent_below_random_is_not_called_a_floor_above_it():
    from uavdc_core.report.audit import UNTRAINED, context_rows
    low = {"curves": {"sac": [{"steps": [0, 600], "returns": [0.05, 0.3]}, {"steps": [0, 600], "returns": [0.06, 0.3]}]}}
    rows = {r.claim: r for r in context_rows(_r03(), low)}
    assert "already" not in rows[UNTRAINED].note and "does not by itself" not in rows[UNTRAINED].note
    assert "next row" not in rows["Learned methods against the random policy"].note


# -- item 13: the figures --------------------------------------------------------------------------------
def _two_cut_at_one_x(dodge=0.0):
    import matplotlib.pyplot as plt

    from uavdc_core.report.plotting import plot_sweep
    fig, ax = plt.subplots(figsize=(6, 3.8))
    points = {"dt": {3: seeds(0.16, 0.17), 5: seeds(0.15, 0.35)}, "llm_crdt": {3: seeds(0.23, 0.23), 5: seeds(0.20, 0.33)}}
    plot_sweep(ax, points, "context length $K$", dodge=dodge)
    return fig, ax


def test_every_cut_error_bar_has_a_mark_of_its_own():
    import matplotlib.pyplot as plt

    from uavdc_core.report.panel_scale import CUT_GID, SPREAD_PT, cap_error_bars
    fig, ax = _two_cut_at_one_x()
    cuts = cap_error_bars(fig)
    marks = [ln for ln in ax.lines if ln.get_gid() == CUT_GID]
    assert len(cuts) == len(marks) == 2
    fig.canvas.draw()
    xs = sorted(float(m.get_transform().transform((m.get_xdata()[0], m.get_ydata()[0]))[0]) for m in marks)
    assert xs[1] - xs[0] >= 0.99 * SPREAD_PT * fig.dpi / 72   # apart on the page, though drawn at one x
    assert len(cap_error_bars(fig)) == 2 and len([ln for ln in ax.lines if ln.get_gid() == CUT_GID]) == 2
    plt.close(fig)


def test_a_sweep_is_nudged_by_default():
    import matplotlib.pyplot as plt
    fig, ax = _nudged()
    xs = [tuple(c.lines[0].get_xdata()) for c in ax.containers]
    assert xs[0] != xs[1] and all(abs(a - b) < 0.1 for a, b in zip(*xs))
    plt.close(fig)


def _nudged():
    import matplotlib.pyplot as plt

    from uavdc_core.report.plotting import plot_sweep
    fig, ax = plt.subplots()
    plot_sweep(ax, {"dt": {3: seeds(0.1, 0.11), 5: seeds(0.2, 0.21)}, "llm_dt": {3: seeds(0.1, 0.11), 5: seeds(0.2, 0.21)}},
               "context length $K$")
    return fig, ax


def test_a_figure_whose_cut_ends_are_listed_elsewhere_counts_them_and_points_there():
    import matplotlib.pyplot as plt

    from uavdc_core.report.panel_scale import cap_error_bars, cut_words, list_cut_ends_in
    fig, _ = _two_cut_at_one_x()
    own = cut_words(cap_error_bars(fig))
    assert "K$ = 5: " in own   # listed here where no other caption lists them
    list_cut_ends_in(fig, "the sweep pages' captions")
    words = cut_words(cap_error_bars(fig))
    assert words.startswith(" 2 error bars reach above") and words.endswith("are given in the sweep pages' captions.")
    assert words.count(". ") == 0 and "K$ = 5" not in words   # one sentence, no list
    plt.close(fig)


def test_fig_5_on_the_claims_page_points_to_the_sweep_pages_captions(tmp_path, monkeypatch):
    from uavdc_core import load_profile
    from uavdc_core.report.plotting import system_settings_figure
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    for s, vs in {"n_devices": ("10", "20"), "d_max": ("20.0", "30.0"), "omega_max": ("0.8", "1.0"),
                  "height": ("60.0", "100.0")}.items():
        save_results(f"04_system_settings_{s}", "smoke", {
            "methods": {m: {v: seeds(0.1, 0.3) for v in vs} for m in ("dt", "llm_crdt")},
            "reference": {v: {"planner": seeds(0.4, 0.41), "upper_bound": seeds(0.48, 0.49)} for v in vs}})
    fig = system_settings_figure(load_profile("smoke"))
    tail = fig.caption.split("stay visible.")[-1]
    assert tail.startswith(" 16 error bars reach above") and "1.47" not in tail   # counted, not listed
    assert all(f"{{numref}}`fig-p04-{s}`" in tail for s in ("n_devices", "d_max", "omega_max", "height"))
    import matplotlib.pyplot as plt
    plt.close(fig.fig)


def test_learning_curves_draw_the_reference_policies_as_lines():
    import matplotlib.pyplot as plt

    from uavdc_core.report.plotting import REFERENCE_STYLE, plot_learning_curves
    fig, ax = plt.subplots()
    rec = {"sac": [{"curve": {"steps": [0, 200], "returns": [0.3, 0.32]}}]}
    plot_learning_curves(ax, rec, reference={"random policy": seeds(0.17, 0.15), "planner (full knowledge)": 0.41})
    lines = {ln.get_label(): ln for ln in ax.lines}
    assert list(lines["random policy"].get_ydata()) == [pytest.approx(0.16)] * 2
    assert list(lines["planner (full knowledge)"].get_ydata()) == [0.41, 0.41]
    assert lines["random policy"].get_linestyle() == "-." and lines["planner (full knowledge)"].get_linestyle() == "--"
    assert REFERENCE_STYLE["random"]["color"] == lines["random policy"].get_color()
    plt.close(fig)


def test_the_untrained_row_reads_page_02s_typed_record_as_its_file():
    from uavdc_core.report.audit import UNTRAINED, context_rows
    from uavdc_core.report.results import BehaviourPoliciesResults
    typed = BehaviourPoliciesResults.from_dict({"methods": {}, "reference": {}, "upper_bound": 0.5, "datasets": {},
                                                "heading": {}, "behaviour_wall_s": {}, **R02})
    by_dict, by_record = ({r.claim: r for r in context_rows(_r03(), x)}[UNTRAINED] for x in (R02, typed))
    assert by_dict == by_record

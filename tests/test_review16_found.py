"""Reader review 16 of the smoke book, the closings' findings B16-1 (a count of seeds set beside the paper's claim
without the paired reading), B16-3 (a seed's "level" said in the rules table's "within ±5 %"), B16-4 ("paired by
seed" labelling counts that carry no paired interval) and B16-10 (page 03's closing repeating §3.7), each on
synthetic results built to break it. The numbers echo the smoke book's, where the review found them; every expected
figure is computed by the rules' own functions, not typed in."""
from __future__ import annotations

import pytest

from uavdc_core.report import rules
from uavdc_core.report.pages import fmt_ci
from uavdc_core.sim.evaluation import mean_ci

COLLECTOR = [0.3214, 0.3242]
"""The checkpoints that collected the smoke book's SAC datasets, scored on the evaluation episodes (0.323 MB/J)."""


def _fam(dt: list[float], llm_dt: list[float]) -> dict[str, dict]:
    return {"dt": mean_ci(dt), "llm_dt": mean_ci(llm_dt)}


def _ci(a: dict, b: dict, digits: int = 3) -> str:
    return fmt_ci(rules.paired_difference(a, b), digits, sign=True)


# -- B16-1: the count of seeds over DT gets the paired reading beside it ------------------------------------------
def test_the_count_over_dt_gives_how_many_points_the_paired_interval_decides(monkeypatch):
    from uavdc_core.report import found_pages, results
    # both points lie above DT on every seed; paired, one is decided (+0.030 ± 0.000), the other is wide
    main, wide = _fam([0.10, 0.20], [0.13, 0.23]), _fam([0.10, 0.20], [0.20, 0.25])
    assert rules.outcome(main["llm_dt"], main["dt"]) == 1 and rules.outcome(wide["llm_dt"], wide["dt"]) == 0
    files = {"03_offline_comparison": {"methods": main},
             "04_system_settings_height": {"sweep": "height", "methods": {m: {"100.0": main[m], "60.0": wide[m]}
                                                                          for m in main}}}
    monkeypatch.setattr(results, "load_results", lambda page, profile: files.get(page))
    words = found_pages.learned_words("syn")
    assert ("LLM-DT lies above DT on every seed at every point trained on SAC data (4 of 4 point-seed pairs, at 2 "
            "distinct points), but paired by seed (the interval that decides) LLM-DT − DT is above at 1 of the 2 points "
            f"(the main comparison's point: {_ci(main['llm_dt'], main['dt'])} MB/J) and undecided at 1.") in words
    # where every point's interval lies above, the count and the intervals agree
    files["04_system_settings_height"]["methods"] = {m: {"100.0": main[m], "60.0": _fam([0.1, 0.2], [0.14, 0.24])[m]}
                                                     for m in main}
    assert ", and paired by seed (the interval that decides) LLM-DT − DT is above at both points (" \
        in found_pages.learned_words("syn")


def test_training_lowers_an_agent_only_where_the_paired_change_lies_below():
    from uavdc_core.report.behaviour_page import untrained_scores, untrained_words
    curves = {"td3": [{"steps": [0, 200], "returns": [u, u]} for u in (0.198, 0.186)]}   # the smoke book's TD3 start
    u, rnd = untrained_scores(curves), mean_ci([0.177, 0.154])
    wide = {"td3": mean_ci([0.146, 0.038])}   # below its start on every seed, paired −0.100 ± 0.607: undecided
    words = untrained_words(wide, u, rnd)
    assert "Training lowers" not in words
    assert ("An agent's last checkpoint lies below its own untrained start (step 0 → last checkpoint, beyond the ±5 % "
            "margin): TD3 on every seed (0.198 → 0.146, 0.186 → 0.038), but paired by seed undecided (TD3 "
            f"{_ci(wide['td3'], u['td3'])} MB/J): that training lowers it is not shown.") in words
    low = {"td3": mean_ci([0.100, 0.090])}    # paired −0.097 ± 0.013: below
    assert ("Training lowers an agent below its own untrained start (step 0 → last checkpoint, beyond the ±5 % margin): "
            f"TD3 on every seed (0.198 → 0.100, 0.186 → 0.090), and paired by seed below (TD3 {_ci(low['td3'], u['td3'])} "
            "MB/J).") in untrained_words(low, u, rnd)


# -- B16-3: a seed's status in the rules table's word "level", never in its "within ±5 %" -------------------------
@pytest.mark.parametrize("a, b, want", [
    ([1.01, 0.99], [1.0, 1.0], "level on every seed (each seed's own gain inside ±5 %)"),
    ([1.30, 1.011], [1.0, 1.0], "above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +1.1 %)"),
    ([1.01, 0.99, 0.5], [1.0, 1.0, 1.0], "below on 1 of 3 seeds (2 seeds level, their own gains inside ±5 %: +1.0 %, −1.0 %)"),
])
def test_a_seed_level_is_said_as_the_rules_table_defines_level(a, b, want):
    assert rules.sides_words(mean_ci(a), mean_ci(b)) == want
    # the rules table: "level" is a seed whose own gain lies inside the margin; "within ±5 %" a paired interval
    table = rules.rules_rows()
    assert "its own gain lies beyond ±5 %; inside it the seed is level" in table["“on every seed”, “level”"]["meaning"]
    assert table["“within ±5 %”"]["meaning"].startswith("a paired interval wholly inside ±5 %")
    assert "within" not in want


def test_the_closings_say_a_level_seed_without_the_rules_tables_within():
    from uavdc_core.report.behaviour_page import collector_trained_words
    from uavdc_core.report.found_pages import critic_pairs_words, seeds_above_words
    assert seeds_above_words({"0": 0.30, "1": 0.29}, {"0": 0.20, "1": 0.28}) == \
        "on 1 of the 2 seeds (0; seed 1 level, its own gain inside ±5 %)"
    level = {"at ω_max = 0.8 rad": {"llm_crdt": mean_ci([0.094, 0.1]), "llm_dt": mean_ci([0.0982, 0.1])}}
    words = critic_pairs_words(level)
    assert "every seed lies level (each seed's own gain inside ±5 %), though the paired interval is undecided" in words
    assert "within ±5 %" not in words
    col = {"sac": {"per_seed": [{"seed": s, "steps": 400, "of_steps": 600, "validation": 0.3, "validation_episodes": 5,
                                 "efficiency": e, "keep_best": True} for s, e in enumerate(COLLECTOR)], **mean_ci(COLLECTOR)}}
    curves = [{"steps": [0, 400], "returns": [u, a]} for u, a in zip([0.2933, 0.3203], COLLECTOR)]
    words = collector_trained_words(col, "sac", curves)
    assert "level with it on seed 1 (step 400: +1.2 %, inside ±5 %)" in words and "within ±5 %" not in words


# -- B16-4: "paired by seed" gives the paired intervals, as the untrained reference does --------------------------
def test_the_collector_comparison_gives_each_paired_interval_beside_its_count():
    from uavdc_core.report import found_pages
    methods = {"bc": mean_ci([0.268, 0.190]), "dt": mean_ci([0.106, 0.079])}   # both below the collector on every seed
    res = {"methods": methods, "behaviour_dataset": mean_ci([0.234, 0.131]),
           "above_own_dataset": {k: mean_ci([0.0, 0.0]) for k in methods},
           "curves": {"sac": [{"steps": [0, 400, 600], "returns": [0.29, c, 0.3]} for c in COLLECTOR]},
           "profile_sections": {"evaluation": {"episodes": 2}}}
    r02 = {"collecting": {"sac": {"per_seed": [{"seed": s, "steps": 400, "of_steps": 600, "validation_episodes": 5,
                                                "keep_best": True} for s in (0, 1)], **mean_ci(COLLECTOR)}}}
    words = found_pages.stitching_words(res, r02)
    col = mean_ci(COLLECTOR)
    assert rules.outcome(methods["dt"], col) == -1 and rules.outcome(methods["bc"], col) == 0
    assert ("on the same 2 evaluation episodes: DT lies below it on every seed (2 of 2), and paired by seed below "
            f"(DT {_ci(methods['dt'], col)} MB/J); BC lies below it on every seed (2 of 2), but paired by seed "
            f"undecided (BC {_ci(methods['bc'], col)} MB/J).") in words
    assert "paired by seed: below on every seed" not in words


def test_both_references_of_page_03s_closing_are_read_by_one_module():
    """Review 15's untrained sentence and B16-4's collector sentence share the paired reading's functions."""
    from uavdc_core.report import found_pages, paired_reading
    assert found_pages.stitching_words is paired_reading.stitching_words
    assert found_pages.untrained_reference_words is paired_reading.untrained_reference_words


def test_each_lora_step_gives_its_paired_interval_and_outcome_before_its_seeds():
    from uavdc_core.report.found_pages import rank_steps
    e = {"0": mean_ci([0.30, 0.29]), "4": mean_ci([0.25, 0.3004]), "16": mean_ci([0.14, 0.3583]),
         "full": mean_ci([0.10, 0.05])}
    words = rank_steps(e, {})
    for a, b, w in (("0", "4", "r = 0 − r = 4"), ("4", "16", "r = 4 − r = 16"), ("16", "full", "r = 16 − full fine-tuning")):
        o = rules.outcome(e[a], e[b])
        assert f"{w}: {_ci(e[a], e[b])} MB/J, {('above', 'undecided')[o == 0]}, and seed by seed " in words
    assert "r = 4 − r = 16: " in words and words.index("r = 4 − r = 16: ") < words.index("r = 4 against r = 16: the seeds")
    assert words.startswith("Each step down that order, paired by seed (the interval that decides): r = 0 − r = 4: ")


# -- B16-10: page 03's closing names §3.7 and the critics' section instead of repeating them ----------------------
def test_page_03s_closing_names_the_probes_conclusion_and_the_pull_instead_of_repeating_them():
    from uavdc_core.report.found_pages import greedy_found
    from uavdc_core.report.greedy_seeds import near_conclusion

    from test_review9_found import _greedy
    g, pull = _greedy(), 0.0022
    words = greedy_found(g, pull)
    assert near_conclusion(g) not in words   # §3.7's sentence, said there beside its table
    # its conclusion in the closing's few words, with what the seeds show (review 20, B20-2)
    assert "Near the data no paired interval shows the critics' ranking failing, but the seeds show it failing on 1 of " \
        "2 seeds at every spread ({numref}`tbl-p03-greedy`)." in words
    assert f"with {100 * pull:.3g} % of the force of its MSE term" in words and "{numref}`fig-p03-critics`" in words
    assert "fig-p03-critics" not in greedy_found(g, None)   # a page that recorded no pull names none

"""Review 9 of the smoke book: page 04's table of gains against what the claims page judges (B9-2), and
page 05's and page 02's untrained collector said once (B9-9), the forest plot's labels in the text's unit."""
from __future__ import annotations

import pytest

from uavdc_core.profiles import load_profile
from uavdc_core.sim.evaluation import mean_ci


@pytest.fixture(scope="module")
def smoke():
    return load_profile("smoke")


def _sweep(prof, sweep: str, values: list[float], means: dict[str, list[float]]):
    """A page-04 sweep whose summaries are given: ``means`` {method: [mean at each value]}."""
    from uavdc_core.report.study_pages import SystemSettings
    s = SystemSettings(prof, sweep, values)
    s.__dict__["summary"] = {v: {m: {"mean": ms[i]} for m, ms in means.items()} for i, v in enumerate(values)}
    return s


def _table_i(prof):
    """A profile with Table I's system (cpu's), where the table sets the paper's numbers beside ours."""
    from uavdc_core.report.pages import is_table_i
    cpu = load_profile("cpu")
    assert is_table_i(cpu.system) and not is_table_i(prof.system)
    return cpu


# -- B9-2: a gain "than the benchmarks" is tabulated against the strongest other method ---------------
def test_the_data_amount_table_gives_the_gain_over_the_strongest_other_method_named(smoke):
    from uavdc_core.report.study_pages import gains_table
    # SAC is the strongest other method at 20 MB, LLM-DT at 30 MB; DT is far below both
    s = _sweep(smoke, "d_max", [20.0, 30.0], {"llm_crdt": [0.25, 0.40], "sac": [0.27, 0.30], "llm_dt": [0.24, 0.38],
                                              "dt": [0.10, 0.15]})
    t = gains_table(s)
    rows = list(t.rows.values())
    assert [r["strongest other method"] for r in rows] == ["SAC", "LLM-DT"]
    assert rows[0]["over it (%)"] == pytest.approx(100 * (0.25 / 0.27 - 1))
    assert rows[1]["over it (%)"] == pytest.approx(100 * (0.40 / 0.38 - 1))
    assert rows[0]["over DT (%)"] == pytest.approx(150.0)
    assert "against the gain over the strongest other method (“than the benchmarks”)" in t.caption
    assert "the paired gain the claims page judges" not in t.caption


def test_at_table_i_the_papers_number_stands_only_beside_the_gain_of_its_own_reference(smoke):
    from uavdc_core.report.study_pages import gains_table
    means = {"llm_crdt": [0.25], "sac": [0.20], "dt": [0.10]}
    rows = list(gains_table(_sweep(_table_i(smoke), "d_max", [20.0], means)).rows.values())[0]
    # D_max's 25 % is "than the benchmarks": beside the gain over SAC (+25 %), never subtracted from +150 % over DT
    assert rows["the paper, over the benchmarks (%)"] == 25.0
    assert rows["over it − the paper (points)"] == pytest.approx(0.0)
    assert "the paper, over DT (%)" not in rows and "over DT − the paper (points)" not in rows
    height = list(gains_table(_sweep(_table_i(smoke), "height", [100.0], means)).rows.values())[0]
    assert height["over DT − the paper (points)"] == pytest.approx(150.0 - 25.0) and "over it (%)" not in height
    # the azimuth sweep has both readings: the abstract's over DT, Section V-A's over the benchmarks
    az = list(gains_table(_sweep(_table_i(smoke), "omega_max", [1.0], means)).rows.values())[0]
    assert az["the paper, over DT (%)"] == 36.7 and az["the paper, over the benchmarks (%)"] == 36.7
    assert az["over it − the paper (points)"] == pytest.approx(25.0 - 36.7)


def test_the_papers_sweep_numbers_say_what_each_is_a_gain_over():
    from uavdc_core.report import paper
    assert paper.PAPER_SWEEP_GAIN_OVER == {"n_devices": "dt", "d_max": "benchmarks", "omega_max": "benchmarks",
                                           "height": "dt"}
    assert paper.GAIN_OVER_DT_PCT is paper.PAPER_SWEEP_GAIN_PCT   # the old name, kept for its callers
    assert paper.sweep_readings("d_max") == {"benchmarks": 25.0}
    assert paper.sweep_readings("omega_max") == {"dt": paper.MAX_GAIN_OVER_DT_PCT, "benchmarks": 36.7}


def test_the_device_count_text_names_the_paired_gain_not_a_per_seed_one(smoke):
    from uavdc_core.report.study_pages import gains_text
    for sweep, v in (("n_devices", 10), ("height", 100.0)):
        words = gains_text(_sweep(smoke, sweep, [v], {"llm_crdt": [0.25], "dt": [0.1]})).markdown
        assert "judges it on the paired gain over DT" in words and "per-seed gain" not in words
    words = gains_text(_sweep(smoke, "d_max", [20.0], {"llm_crdt": [0.25], "sac": [0.3], "dt": [0.1]})).markdown
    assert "gives ours over DT and over the strongest other method there" in words


# -- B9-9: the untrained collector, once ------------------------------------------------------------------
def _td3(steps: list[int]) -> dict:
    return {"per_seed": [{"seed": i, "steps": s, "of_steps": 600, "validation": 0.2, "validation_episodes": 5,
                          "efficiency": 0.19, "keep_best": True} for i, s in enumerate(steps)], **mean_ci([0.198, 0.186])}


RETURNS = {"sac": {"0": 0.234, "1": 0.131}, "td3": {"0": 0.186, "1": 0.200}}


def test_the_premise_says_once_that_an_untrained_actor_flew_the_data_with_its_step():
    from uavdc_core.report.study_pages import premise_words
    words = premise_words(RETURNS, _td3([0, 0]))
    assert words.count("untrained") == 1, words
    assert "on every seed the untrained TD3 agent flew it (its collecting checkpoints: steps 0, 0 of 600;" in words
    assert "holds on no seed" in words
    # the fact is said in every branch, not only where an untrained seed is among the weaker ones
    stronger = premise_words({"sac": {"0": 0.1, "1": 0.1}, "td3": {"0": 0.2, "1": 0.2}}, _td3([0, 400]))
    assert "on seed 0 the untrained TD3 agent flew it (its collecting checkpoints: steps 0, 400 of 600;" in stronger
    assert "untrained" not in premise_words(RETURNS, _td3([400, 400]))


def test_page_05_leaves_the_collector_to_the_premise_where_the_untrained_actor_flew(monkeypatch):
    from uavdc_core.report import behaviour_page, study_pages
    monkeypatch.setattr(behaviour_page, "collecting_checkpoints", lambda prof: {"td3": _td3([0, 0])})
    assert study_pages.collector_words(None) == ""
    monkeypatch.setattr(behaviour_page, "collecting_checkpoints", lambda prof: {"td3": _td3([400, 400])})
    assert study_pages.collector_words(None).startswith("The TD3 agent's checkpoints that collected its datasets: "
                                                        "best on 5 validation episodes of its seed: steps 400, 400")


def test_page_02_says_once_that_step_0_collected():
    from uavdc_core.report.behaviour_page import collecting_text
    col = {"sac": {**_td3([400, 400]), "per_seed": _td3([400, 400])["per_seed"]}, "td3": _td3([0, 0])}
    last = {a: mean_ci([0.1, 0.2]) for a in ("sac", "td3")}
    words = collecting_text(col, last).markdown
    assert words.count("untrained") + words.count("no update had shaped") == 1, words
    assert "steps 0, 0 of 600)" in words and "a trained TD3 agent." in words


# -- B9-9: the forest plot's label writes D_max as the caption beside it does ------------------------------
def test_the_forest_rows_write_the_data_amount_in_the_texts_unit(tmp_path, monkeypatch):
    from uavdc_core.report.forest import forest_rows
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    seeds = lambda a, b: mean_ci([a, b])  # noqa: E731
    save_results("04_system_settings_d_max", "syn", {"methods": {
        "llm_crdt": {"20.0": seeds(0.3, 0.4)}, "sac": {"20.0": seeds(0.2, 0.3)}, "dt": {"20.0": seeds(0.1, 0.2)}}})
    data = next(r for r in forest_rows("syn") if r.label == "LLM-CRDT over the benchmarks, data amount")
    assert "(D_max = 20 MB)" in data.figure_label and "Mbit" not in data.figure_label

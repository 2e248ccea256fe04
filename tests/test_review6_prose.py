"""Reader review 6 of the smoke book: each prose mend, on synthetic records built to break it (the item
numbers are the review's). Seed counts vary on purpose: the same code writes the cpu book's three seeds."""
from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from uavdc_core.sim.evaluation import mean_ci

ROOT = Path(__file__).resolve().parents[1]


def _markdown(notebook: str) -> str:
    cells = json.loads((ROOT / "notebooks" / notebook).read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


def _collecting(steps: dict[str, list[int]], scores: dict[str, list[float]], keep_best: bool = True,
                of: int = 600) -> dict:
    return {a: {"per_seed": [{"seed": i, "steps": s, "of_steps": of, "validation": 0.3, "validation_episodes": 5,
                              "efficiency": v, "keep_best": keep_best} for i, (s, v) in enumerate(zip(steps[a], scores[a]))],
                **mean_ci(scores[a])} for a in steps}


# -- item 1: the datasets are collected by the validation-selected checkpoint, not the last one -----------
def test_page_02_says_which_checkpoint_collected_the_datasets():
    from uavdc_core.report.behaviour_page import collecting_clause, collecting_text
    last = {"sac": mean_ci([0.319, 0.221]), "td3": mean_ci([0.146, 0.038])}
    col = _collecting({"sac": [400, 400], "td3": [0, 0]}, {"sac": [0.321, 0.324], "td3": [0.198, 0.186]})
    text = collecting_text(col, last).markdown
    assert "The datasets are not collected by the checkpoints this page scores" in text
    assert "SAC: the checkpoints that collected the datasets (best on 5 validation episodes of its seed: steps 400, 400 " \
           "of 600) 0.323 ± 0.019, the last checkpoints 0.270 ± 0.623" in text
    # step 0's collector is said once, by the closing sentence (review 9, B9-9), not in the clause too
    assert "no update had shaped the TD3 actor" in text and "step 0 is the untrained policy" not in text
    assert text.index("SAC:") < text.index("TD3:")
    # without keep_best the last checkpoint collects: the sentence says so and claims no other
    plain = collecting_text(_collecting({"sac": [600] * 3, "td3": [600] * 3}, {"sac": [0.3] * 3, "td3": [0.2] * 3},
                                        keep_best=False), last).markdown
    assert "with its last checkpoint (`keep_best` is off)" in plain and "not collected" not in plain
    assert collecting_clause(col, "sac").startswith("the checkpoints that collected the datasets (best on")
    assert "no entry" in collecting_text(None, last).markdown


def test_the_collecting_checkpoints_are_read_from_the_agents_cache_entries(monkeypatch):
    """Nothing is trained or evaluated: the selected checkpoint's step and evaluation returns are what the
    agent's entry stored when it was trained (learn/agents.py's result.json, via load_behaviour)."""
    from uavdc_core import cache, load_profile
    from uavdc_core.learn import agents
    from uavdc_core.report import behaviour_page

    prof = load_profile("smoke")
    monkeypatch.setattr(cache, "lookup_key", lambda key: Path(key))
    fake = lambda entry, checkpoint: SimpleNamespace(  # noqa: E731
        selected_steps=400, final_efficiency=0.5 if "sac" in str(entry) else 0.2, config=SimpleNamespace(
            val_episodes=5, keep_best=True), curve={"steps": np.array([0, 200, 400, 600]),
                                                   "val_return": np.array([0.1, 0.2, 0.4, 0.3])})
    monkeypatch.setattr(agents, "load_behaviour", fake)
    col = behaviour_page.collecting_checkpoints(prof)
    assert col["sac"]["values"] == [0.5] * len(prof.evaluation.train_seeds)
    assert col["td3"]["per_seed"][0] | {} == {"seed": 0, "steps": 400, "of_steps": 600, "validation": 0.4,
                                              "validation_episodes": 5, "efficiency": 0.2, "keep_best": True,
                                              "untrained": None}   # the curve's step 0 score: none stored here
    monkeypatch.setattr(cache, "lookup_key", lambda key: None)
    assert behaviour_page.collecting_checkpoints(prof) is None


def test_page_02_shows_and_saves_the_collecting_checkpoints():
    from uavdc_core.report.results import BehaviourPoliciesResults
    cells = json.loads((ROOT / "notebooks" / "02_behaviour_policies.ipynb").read_text())["cells"]
    code = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    shown = next(i for i, c in enumerate(code) if "p02.collecting_text(" in c)
    assert shown == next(i for i, c in enumerate(code) if "p02.datasets_table(" in c) + 1   # under the table, §2.2
    assert "collecting=collecting, seed_datasets=p02.seed_datasets(prof)" in code[-1]
    assert {"collecting", "seed_datasets"} <= set(BehaviourPoliciesResults.__dataclass_fields__)
    assert "The checkpoint is named below the table" in _markdown("02_behaviour_policies.ipynb")
    assert "not the last checkpoint that the SAC row below scores" in _markdown("03_offline_comparison.ipynb")


# -- item 2: the ceiling audit computes the room hovering takes; page 01 says which slots count ----------
def test_the_hover_aware_ceiling_is_a_bound_the_even_split_attains():
    from uavdc_core.report.audit import hover_aware_ceiling
    from uavdc_core.sim.config import SystemConfig
    from uavdc_core.sim.physics import achievable_rate, channel_gain, min_power_speed
    from uavdc_core.sim.policies import energy_efficiency_upper_bound

    cfg, total = SystemConfig(), 1500.0
    h = float(hover_aware_ceiling(cfg, total))
    assert h < energy_efficiency_upper_bound(cfg, total)
    # any other split of the data over the slots, each hovering the least its data need, returns less
    rate = cfg.n_rbs * float(achievable_rate(channel_gain(0.0, cfg), 0.0, cfg)) / cfg.data_unit_bits
    p_min, extra = min_power_speed(cfg)[1], cfg.hover_power_w - min_power_speed(cfg)[1]
    rng = np.random.default_rng(0)
    for _ in range(20):
        d = total * rng.dirichlet(np.ones(cfg.horizon) * 0.3)
        assert np.sum(d / (cfg.slot_s * p_min + d / rate * extra)) <= h * (1 + 1e-12)
    # a slower link needs more hover: the bound falls
    slow = SystemConfig(bandwidth_hz=cfg.bandwidth_hz / 100)
    assert float(hover_aware_ceiling(slow, total)) < h


def test_the_default_points_audit_says_what_hovering_costs_not_that_it_leaves_no_room():
    from uavdc_core.report.audit import _default_point_words
    e = {"mean": 2.38, "min_power_w": 126.01, "hover_power_w": 168.49, "hover_aware": 2.377, "rb_rate": 13.29,
         "n_rbs": 10, "horizon": 500}
    words = _default_point_words(2.2975, e)
    assert "almost no room" not in words and "planner" not in words
    assert "lowers the expected ceiling to 2.377 MB/J (99.9 % of it)" in words
    assert "does not by itself rule the paper's default out" in words
    assert "lies above that ceiling too" in _default_point_words(2.378, e)


def test_page_01_says_only_the_slots_that_collect_count_toward_the_ceiling():
    text = _markdown("01_system_model.ipynb")
    assert "every slot to\ncollect data while flying" not in text
    assert "A slot that collects nothing adds 0\nto the return" in text and "slot *that collects data*" in text


# -- item 6: page 03's and page 07's closing sections say what their own results decided -----------------
def _d(mean: float, ci: float, values: list[float]) -> dict:
    return {"mean": mean, "ci95": ci, "low": mean - ci, "high": mean + ci, "n": len(values), "values": values}


def test_page_03s_closing_gives_the_probes_decided_result_and_the_critic_terms_force():
    from uavdc_core.report.found_pages import offline_found
    greedy = {"spreads": ["0.0", "0.1", "uniform"], "minus_base": {
        "behaviour": {"0.1": _d(-0.01, 0.2, [0.01, -0.03]), "uniform": _d(-0.211, 0.034, [-0.208, -0.213])},
        "dt": {"0.1": _d(0.06, 0.9, [0.14, -0.02]), "uniform": _d(-0.14, 1.4, [-0.02, -0.25])}}}
    res = {"methods": {"llm_crdt": {"mean": 0.25}}, "critic_greedy": greedy, "pull_ratio": 0.0022}
    words = offline_found(res)
    assert ("among candidates uniform in the box, their choice lies below the SAC agent's action (the data's policy), "
            "−0.211 ± 0.034 MB/J") in words
    assert "(below on every seed, 2 of 2)" not in words   # a raw sign: the seeds are read by the ±5 % rule (review 9)
    assert "at the 2 other spreads and bases the paired interval contains zero" in words   # dt's uniform: one flight
    assert "eq. (25)'s critic term pulls the DT's actions with 0.22 % of the force of its MSE term" in words   # B20-2
    undecided = {**greedy, "minus_base": {b: {**p, "uniform": _d(-0.1, 0.5, [0.1, -0.3])}
                                          for b, p in greedy["minus_base"].items()}}
    assert "decides no spread" in offline_found({**res, "critic_greedy": undecided, "pull_ratio": None})


def test_page_07s_closing_reads_each_step_of_its_order_seed_by_seed():
    from uavdc_core.report.found_pages import lora_found
    e = {"0": mean_ci([0.276, 0.313, 0.30]), "4": mean_ci([0.251, 0.300, 0.31]), "full": mean_ci([0.116, 0.039, 0.1])}
    text = lora_found({"efficiency": e, "trained_counts": {k: {"trainable": n} for k, n in
                                                            (("0", 77381), ("4", 92741), ("full", 3618053))}})
    # seeds 1 and 2 lie 4.3 % and 3.2 % apart: within the ±5 % margin, level (review 7: one per-seed rule)
    assert ("r = 0 lies above r = 4 on 1 of the 3 seeds (0; seeds 1, 2 level, their own gains inside ±5 %); r = 4 − full "
            "fine-tuning: +0.202 ± 0.157 MB/J, above, and seed by seed r = 4 lies above full fine-tuning on every seed (3 of 3)") in text
    assert "r = 0: 77,381, r = 4: 92,741, full fine-tuning: 3,618,053" in text


# -- item 7: page 02's closing compares SAC and TD3 seed by seed, agents and datasets ---------------------
def _r02(seeds: list[int], sac: list[float], td3: list[float], data_sac: list[float], data_td3: list[float]) -> dict:
    sets = lambda vals, std, share: {str(s): {"mean return (MB/J)": v, "std (MB/J)": std,  # noqa: E731
                                              "largest 45° sector (share of actions)": share} for s, v in zip(seeds, vals)}
    return {"profile_sections": {"evaluation": {"train_seeds": seeds}},
            "methods": {"sac": mean_ci(sac), "td3": mean_ci(td3)}, "reference": {"random": mean_ci([0.16, 0.17])},
            "datasets": {"SAC": {"collection mode": "sample"}, "TD3": {"collection mode": "gaussian"}},
            "collecting": _collecting({"sac": [400] * len(seeds), "td3": [0] * len(seeds)},
                                      {"sac": [0.32] * len(seeds), "td3": [0.19] * len(seeds)}),
            "seed_datasets": {"sac": sets(data_sac, 0.07, 0.2), "td3": sets(data_td3, 0.009, 0.7)}}


def test_page_02s_closing_gives_every_seeds_datasets_and_the_sac_td3_comparison(tmp_path, monkeypatch):
    from uavdc_core.report.found_pages import page_found
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    save_results("02_behaviour_policies", "syn", _r02([0, 1], [0.319, 0.221], [0.146, 0.038], [0.234, 0.131], [0.186, 0.2]))
    text = page_found("02_behaviour_policies", "syn", {"rows": []}, forest=[])
    assert "seed-0 SAC agent's dataset" not in text
    assert "seed 0: SAC 0.319, TD3 0.146; seed 1: SAC 0.221, TD3 0.038: SAC lies above TD3 on every seed (2 of 2)." in text
    assert ("Every seed's datasets, the mean return of their episodes, seed 0: SAC 0.234, TD3 0.186; seed 1: SAC 0.131, "
            "TD3 0.200: SAC against TD3: the seeds disagree (seed 0 above, seed 1 below).") in text   # review 9, B9-5
    assert "SAC best on 5 validation episodes of its seed: steps 400, 400 of 600" in text
    assert "</generated/05_dataset_quality>" in text and "does not carry over to their datasets on every seed" in text
    # three seeds, the order kept everywhere: no reversal is claimed
    save_results("02_behaviour_policies", "syn", _r02([0, 1, 2], [0.3, 0.3, 0.3], [0.1, 0.1, 0.1], [0.2] * 3, [0.1] * 3))
    text = page_found("02_behaviour_policies", "syn", {"rows": []}, forest=[])
    assert "SAC lies above TD3 on every seed (3 of 3)." in text and "does not carry" not in text and "seed 2: SAC 0.200" in text


# -- item 11: no static number in the prose of pages 02 and 03 ------------------------------------------
@pytest.mark.parametrize("notebook, static", [
    ("02_behaviour_policies.ipynb", "1.3 to 1.6 times"), ("02_behaviour_policies.ipynb", "$10^{-3}$ MB/J"),
    ("03_offline_comparison.ipynb", "at\n0.98"), ("03_offline_comparison.ipynb", "2e-3 MB/J"),
    ("03_offline_comparison.ipynb", "800 steps"), ("03_offline_comparison.ipynb", "profile's 5 evaluation episodes"),
    ("03_offline_comparison.ipynb", "at most 0.99 a step")])
def test_the_pages_prose_holds_no_number_this_build_did_not_compute(notebook, static):
    assert static not in _markdown(notebook)


# -- item 13: page 05's closing states each fact once and reads what the datasets differ in ---------------
def test_page_05s_closing_does_not_repeat_section_1_and_reads_the_datasets(tmp_path, monkeypatch):
    from uavdc_core.report.found_pages import page_remarks
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    fam = lambda sac, td3: {"sac": {m: mean_ci(sac) for m in ("dt", "llm_dt", "llm_crdt")},  # noqa: E731
                            "td3": {"dt": mean_ci(td3), "llm_dt": mean_ci([0.25, 0.15]), "llm_crdt": mean_ci([0.25, 0.15])}}
    save_results("05_dataset_quality", "syn", {"quality": fam([0.05, 0.13], [0.171, 0.253]),
                                               "dataset_returns": {"sac": {"0": 0.234, "1": 0.131},
                                                                   "td3": {"0": 0.186, "1": 0.2}}})
    save_results("02_behaviour_policies", "syn", _r02([0, 1], [0.3, 0.2], [0.1, 0.0], [0.234, 0.131], [0.186, 0.2]))
    remarks = page_remarks("05_dataset_quality", "syn")
    text = " ".join(remarks)
    assert "the paper's premise holds" not in text and "against the same seed's model on its SAC dataset" not in text
    assert ("a standard deviation of 0.009, 0.009 MB/J in TD3's against 0.070, 0.070 in SAC's, and 70 %, 70 % of TD3's "
            "actions point into one 45° sector against 20 %, 20 % of SAC's (a uniform heading puts 12.5 % there)") in text
    assert "the rise of DT on them (decided in the quality section above) goes with that" in text
    assert "That reading is not tested here." in remarks[0] and "LLM-DT" not in remarks[0]   # its shift is undecided
    save_results("05_dataset_quality", "syn", {"quality": fam([0.2, 0.3], [0.19, 0.31])})  # no shift decided
    assert "No variant's shift from SAC to TD3 data is decided" in " ".join(page_remarks("05_dataset_quality", "syn"))


# -- item 17: the landing page's pool is the build's rule, not a limit of the machine --------------------
def test_the_landing_pages_pool_says_one_worker_per_core_at_most_4(monkeypatch):
    from uavdc_core.report import book
    monkeypatch.setattr(book, "profile_cost", lambda profile, workers: (153, 21.5, 3600.0 * 21.5 / workers))
    monkeypatch.setattr(book.os, "cpu_count", lambda: 2)
    facts = book.intro_facts("smoke", book.load_pages(ROOT / "book" / "pages.yml"))
    assert "about 10.8 h on 2 workers (a plain build's pool: one worker per core, at most 4; this machine has 2 cores)" \
        in facts["cpu_cost"] and "at most 4 workers" not in facts["cpu_cost"]
    assert "the pool asked for" in book.intro_facts("smoke", book.load_pages(ROOT / "book" / "pages.yml"), 1)["cpu_cost"]


# -- item 20: LoRA is expanded where a page first names it ----------------------------------------------
@pytest.mark.parametrize("text", [
    (ROOT / "book" / "intro.md").read_text(), _markdown("03_offline_comparison.ipynb"), _markdown("07_lora_rank.ipynb")])
def test_lora_is_expanded_at_its_first_mention(text):
    prose = " ".join(line for line in text.splitlines() if not line.startswith("#"))   # a title names it only
    first = prose.index("LoRA")
    assert 0 < prose.find("low-rank", first) - first < 40

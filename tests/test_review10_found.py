"""Reader review 10 of the smoke book, findings B10-1 and B10-2 (the collecting checkpoints against the untrained
actor; the critic's effect seed by seed in the cross-page synthesis), each on synthetic results built to break it.
The numbers echo the smoke book's, where the review found them."""
from __future__ import annotations

from uavdc_core.sim.evaluation import mean_ci


def _per(steps: list[int], eff: list[float], start: list[float] | None = None) -> dict:
    per = [{"seed": i, "steps": s, "of_steps": 600, "validation": 0.3, "validation_episodes": 5, "efficiency": e,
            "keep_best": True, **({"untrained": start[i]} if start else {})} for i, (s, e) in enumerate(zip(steps, eff))]
    return {"per_seed": per, **mean_ci(eff)}


def _curves(start: list[float], at: list[float]) -> list[dict]:
    return [{"steps": [0, 200, 400, 600], "returns": [u, u, a, 0.3]} for u, a in zip(start, at)]


SAC_AT, SAC_START = [0.3214, 0.3242], [0.2933, 0.3203]   # the smoke book's: +9.6 % and +1.2 %


# -- B10-1: a trained collector level with its own step 0 is "not shown trained" ----------------------------------
def test_a_sac_collector_level_with_its_step_0_is_not_shown_trained():
    from uavdc_core.report.behaviour_page import collector_gains, collector_trained_words
    col = {"sac": _per([400, 400], SAC_AT)}
    sides = [(seed, side) for seed, _, _, side in collector_gains(col["sac"], _curves(SAC_START, SAC_AT))]
    assert sides == [(0, 1), (1, 0)]
    words = collector_trained_words(col, "sac", _curves(SAC_START, SAC_AT))
    assert "lie above it on seed 0 (step 400: +9.6 %) and level with it on seed 1 (step 400: +1.2 %, inside ±5 %)" \
        in words
    assert "so on seed 1 (1 of 2) the SAC datasets' collector is not shown trained" in words
    # the record's own step 0 (collecting_checkpoints stores it) serves without the curves
    assert collector_trained_words({"sac": _per([400, 400], SAC_AT, SAC_START)}, "sac") == words
    # a collector beyond the margin on every seed is trained on every seed
    clear = collector_trained_words(col, "sac", _curves([0.25, 0.28], SAC_AT))
    assert "each seed beyond ±5 %" in clear and "not shown trained" not in clear
    # step 0 itself is said elsewhere (untrained_collector_words); nothing known, nothing said
    assert collector_trained_words({"td3": _per([0, 0], [0.198, 0.186])}, "td3", _curves([0.198, 0.186], [0.2, 0.2])) == ""
    assert collector_trained_words(col, "sac") == ""


def test_page_02_says_it_where_the_collecting_checkpoints_are_described():
    from uavdc_core.report.behaviour_page import collecting_text
    col = {"sac": _per([400, 400], SAC_AT), "td3": _per([0, 0], [0.198, 0.186])}
    last = {"sac": mean_ci([0.32, 0.22]), "td3": mean_ci([0.146, 0.038])}
    text = collecting_text(col, last, {"sac": _curves(SAC_START, SAC_AT)}).markdown
    assert "on seed 1 (1 of 2) the SAC datasets' collector is not shown trained" in text
    assert "no update had shaped the TD3 actor" in text


def test_the_quality_premise_fails_where_a_trained_td3_collector_is_level_with_step_0():
    from uavdc_core.report.behaviour_page import quality_premise_words
    r02 = {"seed_datasets": {"sac": {"0": {"mean return (MB/J)": 0.3}, "1": {"mean return (MB/J)": 0.3}},
                             "td3": {"0": {"mean return (MB/J)": 0.2}, "1": {"mean return (MB/J)": 0.2}}},
           "collecting": {"td3": _per([400, 400], [0.25, 0.21])},
           "curves": {"td3": _curves([0.2, 0.205], [0.25, 0.21])}}   # +25 %, +2.4 %
    words = quality_premise_words(r02)
    assert "fails here" in words and "on seed 1 (1 of 2) their collector is not shown above the untrained TD3 agent" in words
    r02["curves"]["td3"] = _curves([0.2, 0.15], [0.25, 0.21])
    assert "holds here" in quality_premise_words(r02)


# -- B10-2 and B10-1 in the cross-page synthesis --------------------------------------------------------------------
def _fam(dt, llm_dt, llm_crdt) -> dict[str, dict]:
    return {"dt": mean_ci(dt), "llm_dt": mean_ci(llm_dt), "llm_crdt": mean_ci(llm_crdt)}


def test_the_synthesis_reads_the_critic_seed_by_seed_and_names_the_level_collector(monkeypatch):
    from uavdc_core.report import results
    from uavdc_core.report.found_pages import learned_words
    main = _fam([0.1, 0.08], [0.2, 0.3], [0.20002, 0.30003])
    files = {
        "03_offline_comparison": {"methods": main, "curves": {"sac": _curves(SAC_START, SAC_AT)}},
        # at 0.8 rad both seeds are level (−4.2 %, −0.0 %) but the interval is wide: undecided
        "04_system_settings_omega_max": {"sweep": "omega_max", "methods": {
            m: {"0.8": _fam([0.1, 0.12], [0.2, 0.5], [0.1915, 0.49995])[m]} for m in main}},
        "05_dataset_quality": {"quality": {"sac": main, "td3": _fam([0.2, 0.2], [0.3, 0.3], [0.3, 0.2844])}},
        "02_behaviour_policies": {"collecting": {"sac": _per([400, 400], SAC_AT)},
                                  "curves": {"sac": _curves(SAC_START, SAC_AT)}}}
    monkeypatch.setattr(results, "load_results", lambda page, profile: files.get(page))
    words = learned_words("syn")
    assert "LLM-CRDT against LLM-DT, per (point, seed) pair: above 0, level 5, below 1 (of 6); off the level: below " \
        "at the TD3 data on seed 1 (−5.2 %)." in words
    assert "At ω_max = 0.8 rad every seed lies level (each seed's own gain inside ±5 %), though the paired interval is undecided." in words
    assert "so on seed 1 (1 of 2) the SAC datasets' collector is not shown trained" in words
    floor, collector = words.index("On the main comparison's point"), words.index("the SAC checkpoints that collected")
    assert floor < collector   # next to the untrained floor
    files["04_system_settings_omega_max"]["methods"]["llm_crdt"]["0.8"] = mean_ci([0.1, 0.49995])  # seed 0: −50 %
    assert "every seed lies level" not in learned_words("syn")


def test_the_collecting_record_keeps_each_seeds_step_0_score(monkeypatch):
    """collecting_checkpoints stores step 0 of the agent's own curve (its mean return on the evaluation episodes),
    so page 02's sentence needs no other input; read from the cache entry, nothing trained."""
    from pathlib import Path
    from types import SimpleNamespace

    import numpy as np

    from uavdc_core import cache, load_profile
    from uavdc_core.learn import agents
    from uavdc_core.report import behaviour_page
    monkeypatch.setattr(cache, "lookup_key", lambda key: Path(key))
    fake = lambda entry, checkpoint: SimpleNamespace(  # noqa: E731
        selected_steps=400, final_efficiency=0.3242, config=SimpleNamespace(val_episodes=5, keep_best=True),
        curve={"steps": np.array([0, 200, 400, 600]), "val_return": np.array([0.1, 0.2, 0.4, 0.3]),
               "mean_return": np.array([0.3203, 0.3203, 0.3242, 0.22])})
    monkeypatch.setattr(agents, "load_behaviour", fake)
    col = behaviour_page.collecting_checkpoints(load_profile("smoke"))
    assert [x["untrained"] for x in col["sac"]["per_seed"]] == [0.3203] * len(col["sac"]["per_seed"])
    assert "level with it on seed 0 (step 400: +1.2 %, inside ±5 %)" in behaviour_page.collector_trained_words(col, "sac")

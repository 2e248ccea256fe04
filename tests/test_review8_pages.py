"""Reader review 8 of the smoke book: the pages' mends (the item numbers are the review's), each on
synthetic results built to break it. The numbers echo the smoke book's, where the review found them."""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("agg")

import pytest  # noqa: E402

from uavdc_core import load_profile  # noqa: E402
from uavdc_core.sim.evaluation import mean_ci  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _curves(start: dict[str, list[float]]) -> dict[str, list[dict]]:
    return {a: [{"steps": [0, 200, 400], "returns": [v, v, 0.3]} for v in vals] for a, vals in start.items()}


def _fam(dt, llm_dt, llm_crdt=None) -> dict[str, dict]:
    return {"dt": mean_ci(dt), "llm_dt": mean_ci(llm_dt), "llm_crdt": mean_ci(llm_crdt or llm_dt)}


# -- B-7: every per-seed count on pages 06 and 08 reads the one ±5 % rule -----------------------------------
def test_page_08s_context_words_count_a_seed_within_the_margin_as_level():
    from uavdc_core.report.backbone_pages import context_found
    r08 = {"smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in
                       ((1, 3, [0.14768, 0.19]), (1, 5, [0.14078, 0.363]), (2, 3, [0.2, 0.26]), (2, 5, [0.22, 0.45]))]}
    words = context_found(r08)   # seed 0 at 1 layer: 0.14078 against 0.14768, −4.7 %: level, no disagreement
    assert "K = 5 − K = 3 paired" in words and "above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: −4.7 %)" in words
    assert "the seeds disagree" not in words
    r08["smollm2"][1] = {"layers": 1, "context_len": 5, **mean_ci([0.12, 0.363])}   # −18.7 %: now it disagrees
    assert "the seeds disagree" in context_found(r08)


# -- B-2: the gain over DT is LLM-DT's, not the pre-trained backbone's alone --------------------------------
def test_the_gain_over_dt_is_not_credited_to_pre_training_alone():
    from uavdc_core.report.study_pages import over_dt_words
    res = {"sweep": "n_devices", "methods": {"10": None}}
    fam = {v: _fam([0.05, 0.1], [0.2, 0.3]) for v in ("10", "20")}
    res["methods"] = {m: {v: fam[v][m] for v in fam} for m in ("dt", "llm_dt", "llm_crdt")}
    words = over_dt_words(res)
    assert "but that gain is not shown at 2 of 2 points (LLM-CRDT − DT, paired by seed: undecided at N = 10 and " \
           "N = 20)" in words
    assert "backbone's" not in words


# -- B-1 and B-13: the untrained reference, and the build's findings across the pages -------------------------
def test_page_03_names_the_methods_below_the_untrained_actor_on_every_seed():
    from uavdc_core.report.found_pages import untrained_reference_words
    curves = _curves({"sac": [0.2933, 0.3203], "td3": [0.198, 0.186]})
    methods = {"td3": mean_ci([0.146, 0.038]), "sac": mean_ci([0.319, 0.221]), "dt": mean_ci([0.106, 0.079]),
               "llm_crdt": mean_ci([0.141, 0.358])}
    words = untrained_reference_words(methods, curves)
    assert words.startswith("Against the untrained SAC agent (step 0 of its learning curve, 0.307 MB/J")
    assert "by the means no method lies above it; TD3 and DT lie below it on every seed (2 of 2" in words
    methods["llm_crdt"] = mean_ci([0.4, 0.5])
    assert "by the means LLM-CRDT lies above it" in untrained_reference_words(methods, curves)
    assert untrained_reference_words(methods, {}) == ""


def test_the_claims_page_gathers_what_the_build_found(monkeypatch):
    from uavdc_core.report import results
    from uavdc_core.report.found_pages import learned_words
    main = _fam([0.106, 0.079], [0.141, 0.358], [0.141, 0.3584])
    files = {
        "03_offline_comparison": {"methods": {**main, "td3": mean_ci([0.146, 0.038])},
                                  "curves": _curves({"sac": [0.2933, 0.3203]})},
        "04_system_settings_height": {"sweep": "height", "methods": {
            m: {"100.0": main[m], "60.0": _fam([0.064, 0.040], [0.1, 0.2], [0.11, 0.17])[m]} for m in main}},
        "05_dataset_quality": {"quality": {"sac": main, "td3": _fam([0.227, 0.201], [0.2, 0.194])}},
        "02_behaviour_policies": {
            "seed_datasets": {"sac": {"0": {"mean return (MB/J)": 0.234}, "1": {"mean return (MB/J)": 0.131}},
                              "td3": {"0": {"mean return (MB/J)": 0.186}, "1": {"mean return (MB/J)": 0.200}}},
            "collecting": {"td3": {"per_seed": [{"seed": 0, "steps": 0}, {"seed": 1, "steps": 0}]}}}}
    monkeypatch.setattr(results, "load_results", lambda page, profile: files.get(page))
    words = learned_words("syn")
    # the main point is on pages 03, 04 and 05: counted once; H = 60 m and the TD3 data are the others
    assert "LLM-DT lies above DT on every seed at every point trained on SAC data (4 of 4 point-seed pairs, at 2 " \
        "distinct points), but paired by seed (the interval that decides) LLM-DT − DT is undecided at both points; on the TD3 data" in words
    assert "lies within ±5 % of LLM-DT's mean at 2 of the 3 distinct points that train both; undecided at H = 60 m" \
        in words
    assert "On the main comparison's point: against the untrained SAC agent" in words
    assert "by the means no method lies above it; DT and TD3 lie below it on every seed" in words
    assert "premise, weaker TD3 data from a trained TD3 agent (the paper's), fails here: the TD3 datasets are the " \
        "weaker by their mean return on seed 0 (1 of 2), and on seeds 0 and 1 (2 of 2) the untrained TD3 agent flew them" \
        in words
    files["02_behaviour_policies"]["collecting"]["td3"]["per_seed"] = [{"seed": 0, "steps": 400}, {"seed": 1, "steps": 400}]
    files["02_behaviour_policies"]["seed_datasets"]["td3"]["1"]["mean return (MB/J)"] = 0.1
    assert "(the paper's), holds here" in learned_words("syn")


# -- B-4: DT on the TD3 data against its own collector ------------------------------------------------------
def test_page_05_sets_dt_on_td3_data_against_its_collector():
    from uavdc_core.report.behaviour_page import SECTOR
    from uavdc_core.report.found_pages import quality_found
    data = {"sac": {s: {"std (MB/J)": 0.07, SECTOR: 0.225} for s in ("0", "1")},
            "td3": {s: {"std (MB/J)": 0.009, SECTOR: 0.6} for s in ("0", "1")}}
    per = [{"seed": i, "steps": 0, "of_steps": 600} for i in (0, 1)]
    r02 = {"seed_datasets": data, "collecting": {"td3": {"per_seed": per, **mean_ci([0.1981, 0.1860])}}}
    r05 = {"quality": {"sac": _fam([0.106, 0.079], [0.14, 0.36]), "td3": _fam([0.2269, 0.2010], [0.2, 0.2])}}
    words = quality_found(r05, r02)
    assert "trained on the TD3 data it scores 0.214 MB/J against that collector's 0.192 on the same evaluation " \
        "episodes (DT − the collector paired +0.022" in words and "above on every seed (2 of 2)" in words
    # above it on every seed, the interval undecided: not "reproduces" (review 15, B15-2)
    assert "Theorem 1's “DT ≈ its behaviour policy” is not shown on the TD3 data" in words and "reproduces" not in words
    r02["collecting"]["td3"]["per_seed"] = [{"seed": 0, "steps": 0}, {"seed": 1, "steps": 400}]
    assert "that collector" not in quality_found(r05, r02)   # only where the collector is step 0


# -- B-8: the untrained agents above random by the means only ------------------------------------------------
def test_page_02_says_the_untrained_agents_lie_above_random_by_the_means():
    from uavdc_core.report.behaviour_page import untrained_scores, untrained_words
    u = untrained_scores(_curves({"sac": [0.293, 0.320]}))
    words = untrained_words({"sac": mean_ci([0.3, 0.22])}, u, mean_ci([0.177, 0.154]))
    assert "by the means above the random policy's 0.165 (intervals overlapping; each seed's mean above every one " \
        "of random's 2 episodes)" in words
    words = untrained_words({"sac": mean_ci([0.3, 0.22])}, u, mean_ci([0.05, 0.31]))
    assert "(intervals overlapping: not shown above it)" in words


# -- B-9: a shape whose steps lie inside the margin is level --------------------------------------------------
def test_the_planners_height_curve_inside_the_margin_is_level():
    from uavdc_core.report.found_pages import height_shapes
    ref = {v: {"planner": mean_ci([m - 0.05, m + 0.05])} for v, m in (("60", 0.4052), ("100", 0.4096), ("150", 0.3978))}
    res = {"methods": {"llm_crdt": {v: {"mean": m} for v, m in (("60", 0.2), ("100", 0.25), ("150", 0.3))}},
           "reference": ref}
    words = height_shapes(res)
    assert "the planner is level from H = 60 m to H = 150 m (each step within ±5 %: +1.1 %, −2.9 %)" in words
    assert "its turn" not in words
    res["reference"]["100"] = {"planner": mean_ci([0.45, 0.55])}
    assert "the planner rises from H = 60 m to its peak at H = 100 m" in height_shapes(res)


# -- B-12: wording ------------------------------------------------------------------------------------------
def test_the_wording_residues_of_review_8():
    from uavdc_core.report.backbone_pages import backbone_words
    from uavdc_core.report.plotting import NUDGED, nudged_words
    from uavdc_core.report.reproducibility import NO_COMMIT, commit_words
    assert backbone_words("smollm2:1") == ("SmolLM2, its first layer (of 30 layers): pre-trained, frozen and "
                                           "LoRA-adapted in this page's LLM-CRDT")
    assert "first 2 layers (of 30)" in backbone_words("smollm2:2")
    assert nudged_words("backbones") == "The lines are nudged sideways so that backbones that coincide stay visible."
    assert "methods that coincide" in NUDGED
    assert commit_words(None) == commit_words("unknown") == NO_COMMIT and "unknown" not in NO_COMMIT
    assert commit_words("26d5455abc", 7) == "`26d5455`"
    cells = json.loads((ROOT / "notebooks" / "02_behaviour_policies.ipynb").read_text())["cells"]
    text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    assert "one checkpoint of an agent" in text and "of a trained agent" not in text


def test_fig_2_1s_caption_says_the_curve_is_flat_until_learning_starts():
    import matplotlib.pyplot as plt
    from uavdc_core.learn.agents import BehaviourConfig
    from uavdc_core.report.behaviour_page import learning_figure
    prof = load_profile("smoke")
    starts = prof.section("behaviour", BehaviourConfig).learning_starts
    online = {"sac": [{"curve": {"steps": [0, starts, 2 * starts], "returns": [0.3, 0.3, 0.31]}}] * 2}
    ref = {"planner": mean_ci([0.4, 0.41]), "random": mean_ci([0.17, 0.15])}
    fig = learning_figure(prof, online, ref)
    plt.close("all")
    assert f"every point up to learning_starts = {starts:,} steps (step 0, {starts:,}: the flat first segment) is " \
        "each agent before any update" in fig.caption
    online = {"sac": [{"curve": {"steps": [0, 2 * starts], "returns": [0.3, 0.31]}}] * 2}
    assert "the first point (step 0) is each agent" in learning_figure(prof, online, ref).caption
    plt.close("all")

"""Review 6's findings on the claims rules and the pages' words (items 3, 4, 5, 8, 9, 10, 12, 14, 15,
16, 18, 19 and 20 in part), each on a small record built to break the rule it checks."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from uavdc_core import load_profile
from uavdc_core.report import rules
from uavdc_core.report.verdicts import HELD, INCONCLUSIVE, NOT_HELD, NOT_TESTED
from uavdc_core.sim.evaluation import mean_ci

from claim_records import BEATS, LORA, QUALITY, SECTIONS, THEOREM1, claim_rows, main_page, seeds

CONTEXT = "Longer contexts help, saturating near K = 20"
REMARK1 = "The LP relaxation of the slot's matching attains the matching's optimum (Remark 1)"


# -- item 3: the sweep points against "beats every benchmark" on every seed; −0.0 % keeps its sign ---
def test_a_negative_gain_that_rounds_to_zero_keeps_its_sign():
    assert rules.signed(-0.01) == "−0.0 %" and rules.signed(0.0) == "0.0 %" and rules.signed(2.44) == "+2.4 %"
    words = rules.seeds_words({}, seeds(0.2543, 0.3000), seeds(0.3000, 0.30003))   # −15.2 %, −0.01 %
    assert "−15.2 %, −0.0 %" in words and "+0.0 %" not in words and "disagree" not in words


def test_the_benchmark_rows_name_the_sweep_points_below_the_strongest_on_every_seed(tmp_path, monkeypatch):
    height = {"methods": {"llm_crdt": {"60.0": seeds(0.05, 0.10), "100.0": seeds(0.14, 0.36), "150.0": seeds(0.3, 0.35)},
                          "bc": {"60.0": seeds(0.20, 0.11), "100.0": seeds(0.27, 0.19), "150.0": seeds(0.35, 0.3501)},
                          "dt": {"60.0": seeds(0.04, 0.05), "100.0": seeds(0.1, 0.08), "150.0": seeds(0.1, 0.1)}},
              "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
              "budget_check": {m: {"at_plateau": True, "not_at_plateau": []} for m in ("llm_crdt", "bc", "dt")}}
    azimuth = {**height, "methods": {"llm_crdt": {"0.8": seeds(0.1, 0.12), "1.0": seeds(0.14, 0.36)},
                                     "sac": {"0.8": seeds(0.2, 0.21), "1.0": seeds(0.32, 0.22)},
                                     "dt": {"0.8": seeds(0.05, 0.1), "1.0": seeds(0.1, 0.08)}}}
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                         "04_system_settings_height": height, "04_system_settings_omega_max": azimuth})
    assert ("across the sweeps, LLM-CRDT lies below the strongest other method on every seed at ω_max = 0.8 rad "
            "(SAC) and H = 60 m (BC)") in rows[BEATS].ours   # H = 100 m: the seeds disagree; H = 150 m: one is level
    assert ("LLM-CRDT lies below the strongest other method on every seed at ω_max = 0.8 rad (SAC)"
            in rows["LLM-CRDT over the benchmarks across azimuth angles"].ours)


# -- item 4: the LoRA row's two halves, the opposite sign, the interval once, r = 16 --------------------
def test_the_lora_row_sets_the_best_small_rank_against_full_fine_tuning_and_says_the_opposite_sign(
        tmp_path, monkeypatch):
    page = {"efficiency": {"0": seeds(0.2755, 0.3125), "4": seeds(0.2505, 0.3004), "full": seeds(0.1157, 0.0393)},
            "budget_check": {"llm_crdt": {"at_plateau": False}}, "profile_sections": SECTIONS}
    ours = claim_rows(tmp_path, monkeypatch, {"07_lora_rank": page})[LORA].ours
    assert ("the best small rank, r = 4: r = 4 − r = 0 (freezing) paired −0.019 ± 0.0") in ours   # review 14, B14-6
    assert ("MB/J: undecided; per seed −0.025 (−9.1 %), −0.012 (−3.9 %): below on 1 of 2 seeds (one seed level, its own gain inside "
            "±5 %: −3.9 %); r = 4 − full fine-tuning paired +0.198 ± 0.") in ours
    assert ("MB/J: undecided; per seed +0.135 (+116.5 %), +0.261 (+664.4 %): above on every seed (2 of 2)") in ours
    assert "full fine-tuning lies below r = 0 on every seed (2 of 2)" in ours   # r = 4's seed 1 (−3.9 %) is level
    full = ours.split("full fine-tuning: ")[-1]
    assert full.startswith("−73.6 %, every seed's own gain goes the other way from the paper's (−58.0 %, −87.4 %), "
                           "though the paper's 51.9 % lies inside our 95 % interval (−100.0 to +171.4 %, cut at −100 %)")
    assert full.count("95 % interval") == 1 and full.count("171.4") == 1                         # the interval once


def test_the_lora_study_always_trains_the_main_comparisons_rank():
    from uavdc_core.pipeline import studies
    from uavdc_core.pipeline.registry import Job, job_key
    from uavdc_core.report.backbone_pages import main_rank_words
    from uavdc_core.report import grids
    assert studies.lora_grid("smoke") == [0, 4, 16, "full"]                     # smoke's grid leaves r = 16 out
    assert "it needs a rank above r = 16, for" in grids.lora({"lora_ranks": studies.lora_grid("smoke")})
    assert studies.lora_grid("cpu") == list(load_profile("cpu").section("studies", studies.StudyConfig).lora_ranks)
    smoke = load_profile("smoke")
    p, fields = studies.lora_points(smoke)[16]
    assert all(job_key(p, Job("llm_crdt", s, **fields)) == job_key(smoke, Job("llm_crdt", s)) for s in (0, 1))
    words = main_rank_words(SimpleNamespace(profile=smoke, ranks=[0, 4, 16, "full"]))
    assert "The r = 16 row is the main comparison's LLM-CRDT" in words
    assert main_rank_words(SimpleNamespace(profile=smoke, ranks=[0, 4, "full"])) == ""


# -- item 5: Theorem 1's row counts its seeds and pairs DT with the SAC agent ---------------------------
def test_the_theorem_1_row_counts_seeds_and_pairs_dt_with_the_sac_agent(tmp_path, monkeypatch):
    dt, data, sac = seeds(0.1057, 0.0788), seeds(0.2339, 0.1312), seeds(0.3194, 0.2209)
    page = main_page(dt=dt, sac=sac) | {"behaviour_dataset": data,
                                         "above_own_dataset": {"dt": mean_ci([0.1057 - 0.2339, 0.0788 - 0.1312])}}
    ours = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": page})[THEOREM1].ours
    assert "DT − its seed's own dataset paired −0.090 ± 0.482 MB/J: undecided; per seed −0.128 (−54.8 %), " \
           "−0.052 (−39.9 %): below on every seed (2 of 2)" in ours
    assert "DT − the SAC row of paper Fig. 4 (its last checkpoint, not the collector) paired −0.178 ± 0.455 MB/J: undecided; per seed " \
           "−0.214 (−66.9 %), −0.142 (−64.3 %): below on every seed (2 of 2)" in ours
    assert "the SAC agent itself" not in ours and "the SAC agent's last checkpoint" in ours


# -- item 8: Table 3.2's trainable column ---------------------------------------------------------------
def test_the_agents_trainable_column_leaves_their_frozen_target_copies_out():
    from uavdc_core.report.behaviour_page import online_parts
    from uavdc_core.report.offline_comparison import params_table
    prof = load_profile("smoke")
    parts = online_parts(prof)
    summary = {a: {"n_trainable": p["trained"] + p["targets"], "n_total": p["trained"] + p["targets"]}
               for a, p in parts.items()} | {"dt": {"n_trainable": 10, "n_total": 10}}
    t = params_table(SimpleNamespace(profile=prof, summary=summary))
    for a, p in parts.items():
        row = t.rows["TD3" if a == "td3" else "SAC"]
        assert row["trainable"] == p["trained"] and row["total"] == p["trained"] + p["targets"]
        assert row["trainable (%)"] == pytest.approx(100 * p["trained"] / (p["trained"] + p["targets"]))
    assert "their trainable column leaves them out" in t.caption and "(and their 100 %)" not in t.caption


# -- item 9: the paper's magnitude never decides; the quality claim's premise ---------------------------
def test_the_rules_table_says_the_papers_magnitude_never_decides():
    rows = {k: v["meaning"] for k, v in rules.rules_rows().items()}
    assert "never decides it" in rows["the paper's magnitude"]
    assert "whatever the size of the gain against the paper's" in rules.verdict_meanings()[HELD]
    assert "the premise the claim rests on fails" in rules.verdict_meanings()[NOT_TESTED]


def _quality(tmp_path, monkeypatch, td3_returns):
    sac = {"llm_crdt": seeds(1.0, 2.0), "llm_dt": seeds(0.5, 1.5), "dt": seeds(0.2, 1.2)}
    page = {"profile_sections": SECTIONS, "quality": {"sac": sac, "td3": {**sac, "llm_crdt": seeds(1.001, 2.001)}},
            "quantity": {"1.0": sac}, "fractions": [1.0],
            "dataset_returns": {"sac": {"0": 0.2, "1": 0.1}, "td3": dict(zip(("0", "1"), td3_returns))},
            "budget_check": {m: {"at_plateau": True} for m in sac}}
    return claim_rows(tmp_path, monkeypatch, {"05_dataset_quality": page})[QUALITY]


def test_the_quality_claim_is_not_judged_where_its_premise_fails(tmp_path, monkeypatch):
    assert _quality(tmp_path, monkeypatch, (0.1, 0.15)).verdict == HELD              # the TD3 data weaker on average
    row = _quality(tmp_path, monkeypatch, (0.1, 0.3))                                 # stronger on average
    assert row.verdict == NOT_TESTED and row.note.startswith("the paper's premise fails at this profile")
    assert "make book" not in row.note                         # no other build is named for a premise of the data


# -- item 10: little gain and saturation are judged on a paired interval ---------------------------------
def test_a_claim_of_little_gain_is_decided_by_the_paired_interval_not_the_means():
    r16 = seeds(1.00, 1.20)
    assert rules.no_gain_outcome(seeds(0.90, 1.40), r16) == 0        # the means move 9 %, the seeds' interval spans it
    assert rules.no_gain_outcome(seeds(1.20, 1.41), r16) == -1       # every seed +20 %: a gain beyond the margin
    assert rules.no_gain_outcome(seeds(1.01, 1.21), r16) == 1        # +1 %: below the margin
    assert rules.no_gain_outcome({"mean": 2.0}, {"mean": 1.0}) == 0  # no seeds: the means never decide


def test_the_lora_and_context_rows_read_their_saturation_on_the_paired_gain(tmp_path, monkeypatch):
    page = {"efficiency": {"0": seeds(0.5, 0.6), "16": seeds(1.0, 1.2), "32": seeds(0.9, 1.6), "full": seeds(0.4, 0.5)},
            "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": SECTIONS}
    row = claim_rows(tmp_path, monkeypatch, {"07_lora_rank": page})[LORA]
    # the means move +13.6 % beyond r = 16 (which read "did not hold"), the seeds −9 % and +36 %: undecided
    assert row.verdict == INCONCLUSIVE and "beyond r = 16, each rank's paired gain over r = 16: r = 32 undecided" in row.note
    page["efficiency"]["32"] = seeds(1.2, 1.41)
    assert claim_rows(tmp_path, monkeypatch, {"07_lora_rank": page})[LORA].verdict == NOT_HELD
    grid = ((1, 5, [0.1, 0.12]), (1, 20, [1.0, 1.2]), (1, 40, [0.9, 1.6]))
    r08 = {"context_lens": [5, 20, 40], "layers": [1], "backbones": {}, "used": [], "efficiency": {},
           "smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in grid],
           "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": SECTIONS}
    row = claim_rows(tmp_path, monkeypatch, {"08_context_and_backbone": r08})[CONTEXT]
    assert row.verdict == INCONCLUSIVE and "beyond K = 20, the paired gain over K = 20: 1 layer, K = 40 undecided" in row.note


# -- item 12: the budget check's advice is the same for a rise and a fall --------------------------------
def test_the_budget_check_advises_a_rise_and_a_fall_alike():
    from uavdc_core.pipeline.experiments import plateau_test
    from uavdc_core.report.pages import decide_note, decide_words

    def check(mean, ci, margin, per):
        return {"change": mean, "change_ci95": ci, "margin": margin, "per_seed_change": per, "status": "undetermined"}
    up, down = check(0.075, 0.1, 0.013, [0.07, 0.08]), check(-0.127, 0.56, 0.004, [-0.1, -0.15])
    rise, fall = decide_note([up]), decide_note([down])   # review 14, B14-11: said once under the table
    assert "more seeds could confirm the rise, not show a plateau; a larger budget" in rise
    assert "more seeds could confirm the fall, not show a plateau; a smaller or a larger budget" in fall
    assert decide_words(down).startswith("fall beyond the margin (−0.127 against ±0.004")
    t = plateau_test([1.0, 0.6], [1.2, 0.61])                                      # a fall, undetermined
    assert t["status"] == "undetermined" and "more seeds could confirm the fall, not show a plateau" in t["decide"]
    plateau = next(v["meaning"] for k, v in rules.rules_rows().items() if k.startswith("“at plateau”"))
    assert "did not move between half and full budget" in plateau and "more budget would not move" not in plateau


# -- item 14: a gain's mean is (the ratio of the means − 1) × 100 ----------------------------------------
def test_a_gains_mean_is_called_the_ratio_of_the_means_less_one():
    from uavdc_core.report.study_pages import SystemSettings, gains_table, standing_words
    rows = {k: v["meaning"] for k, v in rules.rules_rows().items()}
    assert "whose mean is 100 × the ratio of the two means, less 100" in rows["which interval decides"]
    res = {"sweep": "height", "methods": {"llm_crdt": {"100": seeds(0.14, 0.36)}, "sac": {"100": seeds(0.32, 0.22)}}}
    assert "whose mean is 100 × the ratio of the means, less 100" in standing_words(res)
    s = SystemSettings(load_profile("smoke"), "height", [100.0])
    s.__dict__["summary"] = {100.0: {"llm_crdt": {"mean": 0.25}, "dt": {"mean": 0.1}}}
    assert "100 × the ratio of the means over training seeds, less 100" in gains_table(s).caption


# -- items 15 and 16: the forest plot's labels -----------------------------------------------------------
def test_the_forest_labels_name_each_baseline_with_its_number_and_write_mbit(tmp_path, monkeypatch):
    from uavdc_core.report.forest import forest_rows, gain_sentence
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    gain = lambda m: {"gain_pct": mean_ci([m - 1, m + 1]), "difference": mean_ci([0.01, 0.02])}  # noqa: E731
    save_results("06_scheduler_comparison", "syn", {"table_i_paired": {"llm_crdt": {
        "random": gain(2.4), "data_aware": gain(0.3), "gain_aware": gain(0.3)}}})
    save_results("04_system_settings_d_max", "syn", {"profile_sections": SECTIONS, "methods": {
        "llm_crdt": {"20.0": seeds(0.3, 0.4)}, "sac": {"20.0": seeds(0.2, 0.3)}, "dt": {"20.0": seeds(0.1, 0.2)}}})
    rows = {r.label: r for r in forest_rows("syn")}
    sched = rows["Algorithm 1 over a baseline scheduler"]
    assert " ".join(sched.figure_label.split("\n")).startswith("Algorithm 1 over a baseline scheduler (over random "
                                         "+2.4 %; over remaining-data-aware and channel-gain-aware +0.3 % (−12.4 to +13.0 %) each, undecided): ")
    assert gain_sentence(sched).startswith("our paired gain over random is +2.4 % (95 % interval")
    # the sentence gives each gain with its interval and outcome, as the claims row does (review 14, B14-8)
    assert gain_sentence(sched).endswith("; +0.3 % (−12.4 to +13.0 %) over each of remaining-data-aware and channel-gain-aware: "
                                         "undecided")
    data = rows["LLM-CRDT over the benchmarks, data amount"]
    # a row's label is text beside a caption in MB, not an axis: MB too (review 9, B9-9)
    assert "(D_max = 20 MB)" in data.figure_label and data.where == "D_max = 20 MB" and "Mbit" not in data.figure_label


# -- item 18: Table 12.1's words for an outcome ----------------------------------------------------------
def test_an_order_step_within_the_margin_says_so_in_table_12_1s_words():
    from uavdc_core.report.study_pages import step_words
    fam = {"dt": {"mean": 0.214}, "llm_dt": {"mean": 0.199}}
    words = step_words("dt", "llm_dt", fam, {"llm_dt-dt": {"mean": -0.001, "ci95": 0.002}})
    assert words.endswith("within ±5 % of LLM-DT's mean") and "level" not in words


# -- item 19: the true minus, and no "page 01's" ---------------------------------------------------------
def test_negative_numbers_in_tables_and_text_carry_the_true_minus():
    from uavdc_core.report.backbone_pages import gpt2_text
    from uavdc_core.report.pages import table1
    from uavdc_core.report.plotting import table
    from uavdc_core.sim.config import SystemConfig
    md = table({"a": {"x": -0.046, "n": -211964287}}, fmt={"x": "{:.3f}", "n": "{:+,}"}).data
    assert "−0.046" in md and "−211,964,287" in md and "-0" not in md and "-2" not in md
    assert "| −174 | −174 |" in table1(SystemConfig()).data and "-174" not in table1(SystemConfig()).data
    assert "hence our −211,964,287 in that row" in gpt2_text().markdown


def test_the_remark_1_row_names_the_system_model_page_not_its_number(tmp_path, monkeypatch):
    r01 = {"lp_hungarian_max_gap": 0.0, "allocator_check": {"5x10": {}}, "table1_ceiling": {}, "profile_sections": SECTIONS}
    ours = claim_rows(tmp_path, monkeypatch, {"01_system_model": r01})[REMARK1].ours
    assert "over the system model page's random instances" in ours and "page 01's" not in ours


# -- item 20: "a and b lie", and §3.7 no longer says "only" -----------------------------------------------
def test_a_list_of_ranks_reads_as_a_sentence_and_the_probe_says_near_it_undecided():
    from uavdc_core.report import offline_comparison
    assert rules.and_list(["r = 4", "r = 8", "full fine-tuning"]) == "r = 4, r = 8 and full fine-tuning"
    d = lambda m, ci=0.01: {"mean": m, "ci95": ci, "low": m - ci, "high": m + ci, "values": [m, m]}  # noqa: E731
    greedy = {"spreads": ["0.0", "0.05", "uniform"], "minus_base": {"behaviour": {"0.05": d(0.0, 0.05), "uniform": d(-1.0)}}}
    log = {"step": list(range(20)), "grad/q_term": [0.02] * 20, "grad/dt": [1.0] * 20}
    text = offline_comparison.greedy_text(SimpleNamespace(greedy=greedy, records={"llm_crdt": [{"log": log}]})).markdown
    assert "failing far from the data (candidates uniform in the box); near it no interval shows" in text
    assert "failing only" not in text


# -- item 1 in the claims: Theorem 1's row names the checkpoint that collected the data -------------------
def test_the_theorem_1_row_names_the_checkpoint_that_collected_the_sac_data(tmp_path, monkeypatch):
    per = [{"seed": s, "steps": 400, "of_steps": 600, "validation": 0.3, "validation_episodes": 5, "efficiency": v,
            "keep_best": True} for s, v in ((0, 0.31), (1, 0.335))]
    collecting = {"sac": {"per_seed": per, **seeds(0.31, 0.335)}, "td3": {"per_seed": per, **seeds(0.31, 0.335)}}
    behaviour = {"profile_sections": SECTIONS, "collecting": collecting, "methods": {}, "reference": {}, "upper_bound": 2.5,
                 "datasets": {}, "heading": {}, "curves": {}, "behaviour_wall_s": {}}
    ours = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                         "02_behaviour_policies": behaviour})[THEOREM1].ours
    assert "the checkpoints that collected the datasets (best on 5 validation episodes of its seed: steps 400, 400 of " \
           "600) 0.323 ±" in ours


# -- the lead's mends beside the helpers': the tuning records' budget, the critics around the DT's action ----
def test_the_tuning_caption_says_what_the_records_ran_against_this_profiles_models():
    from uavdc_core.report.offline_comparison import _records_config
    words = _records_config([{"dt": {"steps": 800}}, {"dt": {"steps": 800}}], 3200)
    assert "ran 800 steps of the last iterate, before the averaged weights" in words and "run 3200" in words
    assert "last iterate" not in _records_config([{"dt": {"steps": 1600, "ema": 0.99}}], 3200)
    assert _records_config([{"dt": {}}], 3200) == ""


def test_the_probe_says_where_the_ranking_fails_around_the_dts_own_action():
    from uavdc_core.report.offline_comparison import _own_action_words
    words = _own_action_words({"behaviour": "uniform", "dt": 0.3})
    assert words.startswith(" Around LLM-CRDT's own action it fails from σ = 0.3 on")
    assert _own_action_words({"behaviour": "uniform", "dt": None}) == ""


def test_page_03_saves_the_critic_terms_share_of_the_mse_terms_force():
    """The closing section reads it from the results file: NaN (no critic log) is saved as None."""
    from uavdc_core.report.offline_comparison import _finite_or_none
    assert _finite_or_none(float("nan")) is None and _finite_or_none(0.0742) == 0.0742
    import inspect
    from uavdc_core.report import offline_comparison
    assert "pull_ratio=_finite_or_none(late_pull_ratio(c))" in inspect.getsource(offline_comparison.results)

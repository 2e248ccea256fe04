"""Review 7's findings on the claims rows (items 3, 4, 5, 6, 8, 13 and 15 in part), each on a small
record built to break the rule it checks."""
from __future__ import annotations

from uavdc_core.report import rules
from uavdc_core.report.verdicts import HELD, INCONCLUSIVE, NOT_HELD, NOT_TESTED
from uavdc_core.sim.evaluation import mean_ci

from claim_records import BEATS, LORA, QUALITY, SECTIONS, THEOREM1, claim_rows, main_page, seeds

BACKBONE = "Larger backbones help"
DEVICES = "LLM-CRDT over DT across device counts"
DATA = "LLM-CRDT over the benchmarks across maximum data amounts"


def _collecting(algo_steps: dict[str, tuple[list[int], list[float]]]) -> dict:
    """Page 02's record of the checkpoints that collected each seed's datasets."""
    return {a: {"per_seed": [{"seed": s, "steps": st, "of_steps": 600, "validation": v, "validation_episodes": 5,
                              "efficiency": v, "keep_best": True} for s, (st, v) in enumerate(zip(steps, vals))],
                **seeds(*vals)} for a, (steps, vals) in algo_steps.items()}


def _page02(collecting: dict) -> dict:
    return {"methods": {}, "reference": {}, "upper_bound": 1.0, "datasets": {}, "heading": {}, "curves": {},
            "behaviour_wall_s": {}, "collecting": collecting, "profile_sections": SECTIONS}


# -- item 5: one per-seed rule, the ±5 % margin -------------------------------------------------------
def test_a_seed_within_the_margin_is_level_and_counts_for_neither_side(tmp_path, monkeypatch):
    crdt, bc = seeds(0.2543, 0.335407), seeds(0.3000, 0.335453)        # −15.2 %, −0.014 % (review 7's H = 150 m)
    assert rules.seed_sides(crdt, bc) == [-1, 0] and not rules.seeds_below(crdt, bc)
    words = rules.seeds_words({}, crdt, bc)
    assert words.endswith("−15.2 %, −0.0 %: below on 1 of 2 seeds (one seed level, its own gain inside ±5 %: −0.0 %)")
    assert rules.seeds_above(seeds(1.2, 1.04), seeds(1.0, 1.0)) == (1, 2)           # +4 %: level, not above
    e = {"0": seeds(0.28, 0.31), "4": seeds(0.20, 0.30), "full": seeds(0.1, 0.05)}  # r = 4: −28.6 %, −3.2 %
    assert rules.below_on_every_seed(e, ["4", "full"], "0") == "full fine-tuning lies below r = 0 on every seed (2 of 2)"
    assert rules.on_every_seed_words({"0": seeds(1.0, 1.0), "4": seeds(1.2, 1.3)}, ["4"], "0", "above") == \
        "r = 4 lies above r = 0 on every seed (2 of 2)"
    height = {"methods": {"llm_crdt": {"60.0": seeds(0.05, 0.10), "150.0": seeds(0.2543, 0.335407)},
                          "bc": {"60.0": seeds(0.20, 0.11), "150.0": seeds(0.3, 0.335453)},
                          "dt": {"60.0": seeds(0.04, 0.05), "150.0": seeds(0.1, 0.1)}},
              "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
              "budget_check": {m: {"at_plateau": True} for m in ("llm_crdt", "bc", "dt")}}
    assert rules.below_every_seed_points(height["methods"], "height") == [("H = 60 m", "bc")]
    ours = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                         "04_system_settings_height": height})[BEATS].ours
    assert "below the strongest other method on every seed at H = 60 m (BC)" in ours and "150 m (BC)" not in ours


def test_the_per_seed_words_say_every_seed_and_disagreement_by_that_rule():
    from uavdc_core.report.claim_words import own_dataset_words
    assert rules.sides_words(seeds(1.2, 1.3), seeds(1.0, 1.0)) == "above on every seed (2 of 2)"
    assert rules.sides_words(seeds(1.2, 0.7), seeds(1.0, 1.0)) == "the seeds disagree"
    assert rules.sides_words(seeds(1.01, 0.99), seeds(1.0, 1.0)) == "level on every seed (each seed's own gain inside ±5 %)"
    assert own_dataset_words(seeds(1.01, 0.5), seeds(1.0, 1.0)).endswith("below on 1 of 2 seeds (one seed level, "
                                                                          "its own gain inside ±5 %: +1.0 %)")
    assert "level" in rules.rules_rows()["“on every seed”, “level”"]["meaning"]


N = "(Theorem 1's behaviour policy, the SAC “which is used to collect the training dataset”: it decides)"
"""How the Theorem 1 row names the reference that decides (review 18, B18-5)."""


# -- item 3: Theorem 1 pairs DT with the checkpoint that collected its data, and that decides -------------
def test_theorem_1_is_judged_on_dt_against_the_collecting_checkpoint(tmp_path, monkeypatch):
    dt, sac, data = seeds(0.1057, 0.0788), seeds(0.3194, 0.2209), seeds(0.1000, 0.0800)
    main = main_page(dt=dt, sac=sac) | {"behaviour_dataset": data,
                                         "above_own_dataset": {"dt": mean_ci([0.0057, -0.0012])}}
    page02 = _page02(_collecting({"sac": ([400, 400], [0.3214, 0.3242]), "td3": ([0, 0], [0.2, 0.19])}))
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main, "02_behaviour_policies": page02})[THEOREM1]
    assert (f"DT − the collecting checkpoint {N} paired −0.231 ± 0.189 "
            "MB/J: below; per seed −0.216 (−67.1 %), −0.245 (−75.7 %): below on every seed (2 of 2)") in row.ours
    assert "DT − the SAC row of paper Fig. 4 (its last checkpoint, not the collector) paired" in row.ours
    assert row.lead.startswith(f"DT − the collecting checkpoint {N} paired −0.231 ± 0.189 MB/J: below")   # B18-5
    # DT matches its dataset within the margin, but not the policy that collected it: the latter decides
    assert row.verdict == NOT_HELD and row.note.startswith("judged on DT against the collecting checkpoint (deterministic)")
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main, "02_behaviour_policies": page02 | {
        "collecting": _collecting({"sac": ([400, 400], [0.1056, 0.0788])})}})[THEOREM1]
    assert row.verdict == HELD


def test_theorem_1_says_when_page_02_recorded_no_collecting_checkpoint(tmp_path, monkeypatch):
    dt, data = seeds(0.1057, 0.0788), seeds(0.1000, 0.0800)
    main = main_page(dt=dt) | {"behaviour_dataset": data, "above_own_dataset": {"dt": mean_ci([0.0057, -0.0012])}}
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main})[THEOREM1]
    assert row.note.startswith("page 02 recorded no collecting checkpoint, so judged on DT against its own dataset")
    assert "collecting checkpoint (the paper's comparison)" not in row.ours


# -- item 6: the quality row gives its failed premise beside the budget gap; an untrained collector fails it ---
def _quality(tmp_path, monkeypatch, td3_returns, at_plateau=True, td3_steps=None):
    sac = {"llm_crdt": seeds(1.0, 2.0), "llm_dt": seeds(0.5, 1.5), "dt": seeds(0.2, 1.2)}
    page = {"profile_sections": SECTIONS, "quality": {"sac": sac, "td3": {**sac, "llm_crdt": seeds(1.001, 2.001)}},
            "quantity": {"1.0": sac}, "fractions": [1.0],
            "dataset_returns": {"sac": {"0": 0.2, "1": 0.1}, "td3": dict(zip(("0", "1"), td3_returns))},
            "budget_check": {m: {"at_plateau": at_plateau} for m in sac}}
    pages = {"05_dataset_quality": page}
    if td3_steps is not None:
        pages["02_behaviour_policies"] = _page02(_collecting({"td3": (td3_steps, [0.2, 0.19])}))
    return claim_rows(tmp_path, monkeypatch, pages)[QUALITY]


def test_the_quality_row_gives_its_failed_premise_beside_the_budget_gap(tmp_path, monkeypatch):
    row = _quality(tmp_path, monkeypatch, (0.1, 0.3), at_plateau=False)              # stronger on average
    assert row.verdict == NOT_TESTED and row.note.startswith("not at plateau in the dataset study")
    assert "; the paper's premise fails at this profile: its TD3 datasets are not the weaker" in row.note
    assert row.note.endswith("would be tested at profile cpu (1 jobs, 1.0 core-hours), if its models reach their plateau and its data meet the premise there")   # B24-4
    assert "premise fails" not in _quality(tmp_path, monkeypatch, (0.1, 0.05), at_plateau=False).note


def test_an_untrained_td3_collector_is_said_and_fails_the_premise(tmp_path, monkeypatch):
    assert _quality(tmp_path, monkeypatch, (0.1, 0.05), td3_steps=[400, 600]).verdict == HELD   # trained, weaker
    row = _quality(tmp_path, monkeypatch, (0.1, 0.05), td3_steps=[0, 600])
    assert row.verdict == NOT_TESTED and "on seed 0 the untrained TD3 agent flew it (its collecting checkpoints: steps " \
                                          "0, 600 of 600; step 0 is its actor before any update" in row.ours
    assert "the paper's premise (a trained agent's weaker data) holds on that seed alone (1)" in row.ours
    assert row.ours.count("untrained TD3 agent") == 1             # said once (review 9, B9-9)
    assert row.note.startswith("the paper's premise fails at this profile: they come from the untrained TD3 agent on seed 0")


# -- item 8: larger backbones at every K ----------------------------------------------------------------
def _backbone(tmp_path, monkeypatch, grid):
    page = {"smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in grid],
            "budget_check": {"llm_crdt": {"at_plateau": True}}, "profile_sections": SECTIONS}
    return claim_rows(tmp_path, monkeypatch, {"08_context_and_backbone": page})[BACKBONE]


def test_larger_backbones_are_judged_and_reported_at_every_k(tmp_path, monkeypatch):
    grid = [(1, 3, [0.147, 0.188]), (2, 3, [0.233, 0.230]), (1, 5, [0.141, 0.358]), (2, 5, [0.212, 0.334])]
    row = _backbone(tmp_path, monkeypatch, grid)
    assert "K = 3: 0.167 ± 0.260 → 0.232 ± 0.019 MB/J, 2 layers − 1 layer paired +0.064" in row.ours   # review 14, B14-5
    assert "(+58.5 %), +0.042 (+22.3 %): above on every seed (2 of 2); K = 5:" in row.ours and "the seeds disagree" in row.ours
    assert row.verdict == INCONCLUSIVE and "per K: K = 3 undecided, K = 5 undecided" in row.note
    assert "held only if the deepest backbone lies above the shallowest at every K" in row.note
    clear = [(1, 3, [0.10, 0.11]), (2, 3, [0.20, 0.21]), (1, 5, [0.10, 0.11]), (2, 5, [0.30, 0.31])]
    row = _backbone(tmp_path, monkeypatch, clear)
    assert row.verdict == HELD and "per K: K = 3 above, K = 5 above" in row.note
    against = clear[:3] + [(2, 5, [0.05, 0.06])]
    assert _backbone(tmp_path, monkeypatch, against).verdict == NOT_HELD


# -- item 4: every (point, seed) pair over DT, and whose gain it is ----------------------------------------
def _sweep(crdt, lldt, dt, sac, at=("10", "20")):
    per = lambda vals: dict(zip(at, vals))  # noqa: E731
    return {"methods": {"llm_crdt": per(crdt), "llm_dt": per(lldt), "dt": per(dt), "sac": per(sac)},
            "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
            "budget_check": {m: {"at_plateau": False} for m in ("llm_crdt", "dt", "sac")}}


def test_the_over_dt_rows_count_every_point_and_seed_and_say_the_gain_is_the_backbones(tmp_path, monkeypatch):
    crdt = [seeds(0.119, 0.1414), seeds(0.1408, 0.3583)]
    lldt = [seeds(0.119, 0.1409), seeds(0.1406, 0.3583)]
    dt, sac = [seeds(0.04, 0.042), seeds(0.106, 0.079)], [seeds(0.2, 0.1), seeds(0.32, 0.22)]
    rows = claim_rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": _sweep(crdt, lldt, dt, sac),
                                         "04_system_settings_d_max": _sweep(crdt, lldt, dt, sac, ("20.0", "30.0"))})
    ours = rows[DEVICES].ours
    assert "LLM-CRDT lies above DT on every seed at every point (4 of 4)" in ours
    assert ("LLM-CRDT − LLM-DT, paired by seed, lies within ±5 % of LLM-DT's mean at every point (2 of 2), so a gain of "
            "LLM-CRDT over DT would be LLM-DT's (pre-trained weights, frozen and adapted with LoRA), not the critic's; "
            "but that gain is not shown at 2 of 2 points (LLM-CRDT − DT, paired by seed: undecided at N = 10 and "
            "N = 20)") in ours
    assert "LLM-DT lies above DT on every seed at every point (4 of 4)" in ours
    ours = rows[DATA].ours                                                  # item 13: one name for one concept
    assert "LLM-CRDT over the strongest other method at each point (SAC at D_max = 20 MB" in ours
    assert "LLM-CRDT against the strongest other method, per (point, seed) pair: above 2, level 0, below 2 (of 4)" in ours
    assert "benchmark at" not in ours and "LLM-DT's mean" not in ours
    crdt[0] = seeds(0.125, 0.1414)                                          # the critic +5.0 % on one seed: undecided
    ours = claim_rows(tmp_path, monkeypatch, {"04_system_settings_n_devices": _sweep(crdt, lldt, dt, sac)})[DEVICES].ours
    # the undecided point gives its seeds by the one per-seed rule (review 10, B10-2)
    # each point with its paired interval, outcome and seeds (review 14, B14-4)
    assert "LLM-CRDT − LLM-DT at N = 10 paired +0.003 ± 0.0" in ours
    assert "MB/J: undecided, per seed +5.0 %, +0.4 %: above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +0.4 %); " \
           "LLM-CRDT − LLM-DT at N = 20 paired +0.000 ± 0.0" in ours and "at every point (2 of 2)" not in ours


# -- item 13: one name for the strongest other method; the LoRA row's system said once ---------------------
def test_the_strongest_other_method_has_one_name_and_the_lora_row_says_its_system_once(tmp_path, monkeypatch):
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(sac=seeds(1.2, 1.3))})
    lora = {"efficiency": {"0": seeds(0.28, 0.31), "16": seeds(0.14, 0.36), "full": seeds(0.12, 0.04)},
            "budget_check": {"llm_crdt": {"at_plateau": False}}, "profile_sections": {"system": {"n_devices": 20}}}
    rows[LORA] = claim_rows(tmp_path / "lora", monkeypatch, {"07_lora_rank": lora})[LORA]
    assert "vs the strongest other method (SAC)" in rows[BEATS].ours and "best other" not in rows[BEATS].ours
    assert rows[LORA].ours.count("not the paper's Table I") == 1


# -- item 15: the rules table says how a reference policy is compared -------------------------------------
def test_the_rules_table_says_reference_policies_are_compared_by_disjoint_intervals():
    meaning = rules.rules_rows()["which interval decides"]["meaning"]
    assert "against a reference policy (random, the planner" in meaning and "“against the random policy”" in meaning
    assert "must be disjoint" in meaning

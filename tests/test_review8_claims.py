"""Review 8's findings on the claims rows (B-1, B-2, B-3, B-5, B-6, B-8, B-11, B-12 and B-13 (b)), each on
a small record built to break the rule it checks."""
from __future__ import annotations

from types import SimpleNamespace

from uavdc_core.report import audit, claim_words
from uavdc_core.report.verdicts import NO_EFFECT, NOT_TESTED

from claim_records import LORA, QUALITY, SECTIONS, THEOREM1, claim_rows, main_page, seeds
from test_review7_claims import _collecting, _page02


def _curves(sac_start, sac_end, td3_start, td3_end) -> dict:
    """Page 02's learning curves: step 0 (untrained) and the last checkpoint, per seed."""
    return {"curves": {"sac": [{"steps": [0, 600], "returns": [a, b]} for a, b in zip(sac_start, sac_end)],
                       "td3": [{"steps": [0, 600], "returns": [a, b]} for a, b in zip(td3_start, td3_end)]}}


# -- B-1 and B-8: the untrained-agent row reads each seed by the one rule, and random by the means -------
def test_the_untrained_row_groups_the_methods_by_their_per_seed_reading():
    r03 = SimpleNamespace(methods={"td3": seeds(0.15, 0.04), "dt": seeds(0.11, 0.08), "sac": seeds(0.32, 0.22),
                                   "bc": seeds(0.29, 0.32)},
                          reference={"random": seeds(0.18, 0.15)})
    # SAC falls 1 % on seed 0 (level, not "below"), 31 % on seed 1; TD3 falls on both
    r02 = _curves((0.2933, 0.3203), (0.2904, 0.2209), (0.198, 0.186), (0.146, 0.038))
    row = audit.untrained_row(r03, r02)
    assert "by each seed's own gain: below on every seed (2 of 2): TD3, DT; the seeds disagree: SAC; level on every " \
           "seed (each seed's own gain inside ±5 %): BC" in row.ours
    assert "paired by training seed: above: none; below: none; within ±5 %: none; undecided: TD3, DT, SAC, BC; by " \
           "each seed's own gain: " in row.ours and row.ours.endswith("by the means, above it: none")
    assert "lie below their own untrained start (beyond ±5 % of it): SAC on 1 of 2 seeds, TD3 on 2 of 2" in row.note
    # the untrained agent's interval overlaps random's: "above" is by the means only
    assert "by the means; their 95 % intervals overlap, so by the intervals it is not shown above random" in row.note


def test_the_random_row_says_the_untrained_agent_is_above_it_by_the_means(tmp_path, monkeypatch):
    page02 = _page02({}) | _curves((1.0, 1.1), (1.0, 1.1), (0.5, 0.5), (0.5, 0.5))
    rows = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(), "02_behaviour_policies": page02})
    assert "an untrained behaviour agent scores above it by the means (next row)" in \
        rows["Learned methods against the random policy"].note


# -- B-2: the gain over DT is not credited to pre-training alone -------------------------------------------
def test_the_gain_over_dt_is_credited_to_llm_dt_not_to_its_pretraining_alone():
    methods = {"llm_crdt": {"10": seeds(1.0, 2.0)}, "llm_dt": {"10": seeds(1.0, 2.0)}, "dt": {"10": seeds(0.5, 0.6)}}
    words = claim_words.critic_share_words(methods, "n_devices")
    assert "but that gain is not shown at 1 of 1 point (LLM-CRDT − DT, paired by seed: undecided at N = 10)" in words
    assert "backbone's" not in words


# -- B-3: Theorem 1 says how each behaviour reference was flown, and which decides ---------------------------
def test_theorem_1_says_how_each_reference_was_flown_and_which_decides(tmp_path, monkeypatch):
    main = main_page(dt=seeds(0.1057, 0.0788), sac=seeds(0.3194, 0.2209)) | {"behaviour_dataset": seeds(0.23, 0.13)}
    page02 = _page02(_collecting({"sac": ([400, 400], [0.3214, 0.3242])})) | {
        "datasets": {"SAC": {"collection mode": "sample"}}}
    ours = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main, "02_behaviour_policies": page02})[THEOREM1].ours
    assert "the SAC dataset's own episodes 0.180 ± 0.635 MB/J (other episodes, flown with actions sampled from its " \
           "policy)" in ours
    assert "steps 400, 400 of 600) 0.323 ± 0.018 MB/J, flown deterministically (its mean action)" in ours
    assert "(Theorem 1's behaviour policy, the SAC “which is used to collect the training dataset”: it decides)" in ours and "; it decides as the behaviour policy " \
        "Theorem 1 bounds DT by, on DT's own evaluation episodes and paired by seed" in ours


# -- B-5: the best small rank against freezing, by the one per-seed rule --------------------------------------
def test_the_lora_row_gives_the_best_small_rank_against_freezing(tmp_path, monkeypatch):
    page = {"efficiency": {"0": seeds(0.2756, 0.3128), "4": seeds(0.2505, 0.3004), "full": seeds(0.1157, 0.0393)},
            "budget_check": {"llm_crdt": {"at_plateau": False}}, "profile_sections": SECTIONS}
    ours = claim_rows(tmp_path, monkeypatch, {"07_lora_rank": page})[LORA].ours
    assert "r = 4: r = 4 − r = 0 (freezing) paired −0.019 ± 0.0" in ours   # the paired interval first (review 14, B14-6)
    assert "MB/J: undecided; per seed −0.025 (−9.1 %), −0.012 (−4.0 %): below on 1 of 2 seeds (one seed level, its own gain inside " \
           "±5 %: −4.0 %); r = 4 − full fine-tuning paired " in ours


# -- B-6: an untrained collector meets the premise on no seed ------------------------------------------------
def test_the_premise_holds_on_no_seed_whose_td3_data_an_untrained_actor_flew(tmp_path, monkeypatch):
    from uavdc_core.report.study_pages import premise_words
    returns = {"sac": {"0": 0.234, "1": 0.131}, "td3": {"0": 0.186, "1": 0.200}}
    assert "the paper's premise holds on that seed alone" in premise_words(returns)
    words = premise_words(returns, _collecting({"td3": ([0, 0], [0.2, 0.19])})["td3"])
    assert "alone" not in words and "on every seed the untrained TD3 agent flew it (its collecting checkpoints: steps 0, " \
                                   "0 of 600;" in words and "action noise), so the paper's premise (a trained " \
                                   "agent's weaker data) holds on no seed" in words
    # seed 0, the weaker, was flown by a trained actor: the premise holds there
    assert "holds on that seed alone" in premise_words(returns, _collecting({"td3": ([400, 0], [0.2, 0.19])})["td3"])
    page = {"profile_sections": SECTIONS, "quality": {"sac": {m: seeds(1.0, 2.0) for m in ("llm_crdt", "llm_dt", "dt")},
                                                      "td3": {m: seeds(1.0, 2.0) for m in ("llm_crdt", "llm_dt", "dt")}},
            "quantity": {}, "dataset_returns": returns, "budget_check": {}}
    rows = claim_rows(tmp_path, monkeypatch, {"05_dataset_quality": page,
                                             "02_behaviour_policies": _page02(_collecting({"td3": ([0, 0], [0.2, 0.19])}))})
    assert "holds on no seed" in rows[QUALITY].ours and "alone" not in rows[QUALITY].ours


# -- B-11: where our interval holds the paper's number, each seed's gain against it ----------------------------
def test_each_seeds_gain_is_set_against_a_paper_number_inside_our_interval():
    a, b = seeds(2.925, 3.377), seeds(1.0, 1.0)                    # +192.5 %, +237.7 %
    g = {"mean": 215.1, "ci95": 300.0, "low": -84.9, "high": 515.1}
    assert claim_words.paper_seeds_words(a, b, 29.5, g) == "; every seed's own gain lies above the paper's 29.5 %"
    assert claim_words.paper_seeds_words(seeds(1.1, 3.0), b, 29.5, g) == \
        "; the seeds' own gains lie on both sides of the paper's 29.5 %"
    assert claim_words.paper_seeds_words(a, b, 900.0, g) == ""          # the paper's number outside: said already
    r16 = claim_words.opposite_words(seeds(0.511, 1.145), b, 96.3, g)
    assert r16 == "every seed's own gain lies below the paper's (−48.9 %, +14.5 %), though "


# -- B-12: one per-seed list, the hover-aware bound once ----------------------------------------------------
def test_a_comparison_gives_one_per_seed_list_and_the_hover_bound_is_given_once():
    words = claim_words.comparison_words(seeds(0.1057, 0.0788), seeds(0.3214, 0.3242), "DT − X")
    assert words == "DT − X paired −0.231 ± 0.189 MB/J: below; per seed −0.216 (−67.1 %), −0.245 (−75.7 %): below " \
                    "on every seed (2 of 2)"
    e = {"hover": {1e6: {"mean": 2.377, "sd": 0.05, "values": [2.377]}, 8e6: {"mean": 2.352, "sd": 0.05, "values": [2.352]}}}
    explained = audit._hover_words(2.2975, e, explained=True)
    assert "2.377" not in explained and "96.7" not in explained and "read as 8·10⁶ bits it is 2.352 MB/J" in explained
    assert "2.377" in audit._hover_words(2.2975, e)


# -- B-13 (b): paper line 559, LLM-CRDT above LLM-DT and DT at every share ------------------------------------
def test_llm_crdt_is_judged_against_llm_dt_and_dt_at_every_dataset_share(tmp_path, monkeypatch):
    share = lambda crdt, lldt, dt: {"llm_crdt": seeds(*crdt), "llm_dt": seeds(*lldt), "dt": seeds(*dt)}  # noqa: E731
    full = share((0.1408, 0.3583), (0.1406, 0.3583), (0.1057, 0.0788))
    page = {"profile_sections": SECTIONS, "quality": {"sac": full, "td3": full}, "fractions": [0.2, 1.0],
            "quantity": {"0.2": share((0.109, 0.2075), (0.1087, 0.2069), (0.0925, 0.0589)), "1.0": full},
            "budget_check": {m: {"at_plateau": True} for m in ("llm_crdt", "llm_dt", "dt")}}
    row = claim_rows(tmp_path, monkeypatch, {"05_dataset_quality": page})[claim_words.ORDER_CLAIM]
    assert row.ours.startswith("20 %: LLM-CRDT − LLM-DT paired +0.000 ± 0.002 MB/J: within ±5 %, per seed +0.3 %, "
                               "+0.3 %: level on every seed (each seed's own gain inside ±5 %); LLM-CRDT − DT paired")
    assert "+17.8 %, +252.3 %: above on every seed (2 of 2); 100 %: " in row.ours
    assert row.verdict == NO_EFFECT and "per share, against LLM-DT and DT: undecided 2, within ±5 % 2 (of 4 comparisons)" in row.note
    page["budget_check"]["dt"] = {"at_plateau": False}
    assert claim_rows(tmp_path, monkeypatch, {"05_dataset_quality": page})[claim_words.ORDER_CLAIM].verdict == NOT_TESTED

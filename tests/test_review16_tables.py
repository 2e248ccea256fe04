"""Review 16: page 08's closing follows the paired outcomes (B16-9), Table 3.1 says what its training
time holds (B16-8), the audit rows carry their unit and page 03 gives the critic's pull once (B16-10)."""
from types import SimpleNamespace

import numpy as np
import pytest

from uavdc_core.profiles import load_profile
from uavdc_core.report import offline_comparison
from uavdc_core.sim.evaluation import mean_ci

# the smoke book's page 08: LLM-CRDT per training seed at SmolLM2 depth and context length K
SMOKE_08 = ((1, 3, [0.14768, 0.18577]), (1, 5, [0.14078, 0.35832]), (2, 3, [0.23403, 0.22736]), (2, 5, [0.21167, 0.33468]))


def _r08(points=SMOKE_08) -> dict:
    return {"smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in points]}


# -- B16-9: the closing concludes on the paired outcomes, the means only after them -----------------------
def test_page_08s_closing_concludes_on_the_paired_outcomes_not_the_means():
    from uavdc_core.report.backbone_pages import context_found
    words = context_found(_r08())
    # every paired interval contains zero: the summary says so first, the means only "by the means" after it
    assert "K = 5 against K = 3, paired by seed: undecided at every depth; by the means higher at every depth." in words
    assert "2 layers against 1 layer, paired by seed: undecided at every K; by the means higher at every K." in words
    assert "every depth improves" not in words and "the deeper is the higher" not in words


def test_page_08s_closing_names_each_depth_where_the_outcomes_differ():
    from uavdc_core.report.backbone_pages import context_found
    from uavdc_core.report.rules import outcome
    from uavdc_core.report.verdicts import WORD
    # one layer's K = 5 clearly above its K = 3 on both seeds, two layers' K = 5 clearly below
    points = ((1, 3, [0.15, 0.16]), (1, 5, [0.30, 0.32]), (2, 3, [0.30, 0.31]), (2, 5, [0.20, 0.205]))
    r08 = _r08(points)
    by = {(p["layers"], p["context_len"]): p for p in r08["smollm2"]}
    o1, o2 = outcome(by[(1, 5)], by[(1, 3)]), outcome(by[(2, 5)], by[(2, 3)])
    assert (WORD[o1], WORD[o2]) == ("above", "below")
    words = context_found(r08)
    assert "K = 5 against K = 3, paired by seed: above with 1 layer, below with 2 layers; by the means higher with 1 " \
           "layer, lower with 2 layers." in words


# -- B16-8: Table 3.1's caption says what a training time holds, from the profile ---------------------------
def _c03(profile):
    s = {"mean": 0.25, "ci95": 0.1, "n": 2, "wall_s": 1.0, "values": [0.2, 0.3]}
    return SimpleNamespace(profile=profile, summary={"llm_dt": {**s, "wall_s": 0.427}, "llm_crdt": {**s, "wall_s": 17.13}},
                           reference={"planner": s, "upper_bound": s}, behaviour=s, upper_bound=0.6)


@pytest.mark.parametrize("name", ["smoke", "cpu"])
def test_table_3_1_says_what_llm_crdts_training_time_holds_beyond_llm_dts(name):
    from uavdc_core.learn.crdt import DTConfig
    profile = load_profile(name)
    d = profile.section("dt", DTConfig)
    caption = offline_comparison.methods_table(_c03(profile)).caption
    assert "Train time (s): a model's wall-clock seconds, mean over training seeds" in caption
    assert "its learning-curve evaluations left out" in caption
    assert f"Beyond LLM-DT's {d.steps} steps, LLM-CRDT's holds its critics' warm-up before the first step " \
           f"(dt.critic_warmup: {d.critic_warmup})" in caption
    assert f"the update of its {d.n_critics} critics (dt.critic_updates: {d.critic_updates})" in caption
    assert "the soft update of the target critics and the target DT" in caption
    # a one-off cost is paid before the pool starts, so that no job's building holds the backbone's conversion
    assert "a build converts the pre-trained SmolLM2 once, before its pool of jobs starts, or inside the first job" in caption
    assert ("each graph compiled on its first call" if d.compile else "nothing compiled (dt.compile off)") in caption


def test_the_training_time_words_follow_the_profile():
    import dataclasses

    from uavdc_core.learn.crdt import DTConfig
    profile = load_profile("smoke")
    d = profile.section("dt", DTConfig)
    other = SimpleNamespace(section=lambda *a, **k: dataclasses.replace(d, critic_warmup=0, compile=True, backbone="gpt2"))
    words = offline_comparison.train_time_words(SimpleNamespace(profile=other))
    assert "warm-up" not in words and "SmolLM2" not in words and "each graph compiled on its first call" in words


# -- B16-10: the audit rows give every value its unit ----------------------------------------------------
def test_the_audit_rows_give_the_spread_the_hover_aware_ceiling_and_the_range_their_unit():
    from uavdc_core.report.audit import ceiling_rows, expected_ceiling
    from uavdc_core.report.results import OfflineComparisonResults, SystemModelResults
    r01 = SystemModelResults.from_dict({"table1_ceiling": {"mean": 2.354, "min": 2.348, "max": 2.361}})
    ci = mean_ci([0.2, 0.3])
    r03 = OfflineComparisonResults.from_dict({"methods": {"llm_crdt": ci}, "behaviour_dataset": ci, "upper_bound": 0.5,
                                              "paper": {"llm_crdt": 2.2975}, "reference": {"planner": ci, "random": ci}})
    e = expected_ceiling()
    row = next(r for r in ceiling_rows(r01, r03, None) if "r = 16" in r.claim)
    from uavdc_core.report.claims_page import rows_table   # said once, in the caption (review 18, B18-11)
    caption = rows_table(ceiling_rows(r01, r03, None), "audit").markdown.splitlines()[0]
    assert f"(per-episode SD {e['sd']:.3f} MB/J)" in caption and row.ours.endswith("of the hover-aware one")
    assert f"{e['hover_aware']:.3f} MB/J with 1 MB read as 10⁶ bits (this book's reading)" in caption
    assert "Table I's ceiling on this build's evaluation episodes is 2.348–2.361 MB/J." in caption


# -- B16-10: page 03 gives the critic's pull once, where it is measured, and refers to it after --------------
def test_page_03_gives_the_critic_terms_pull_once():
    log = {"step": list(range(20)), "grad/q_term": [0.5] * 10 + [0.0022] * 10, "grad/dt": [1.0] * 20}
    records = {"llm_crdt": [{"log": log}]}
    spreads = ["0.0", "0.05", "uniform"]
    d = lambda m, ci=0.5: {"mean": m, "ci95": ci, "low": m - ci, "high": m + ci}  # noqa: E731
    greedy = {"spreads": spreads, "minus_base": {"behaviour": {"0.05": d(0.0), "uniform": d(-1.0, 0.1)},
                                                 "dt": {"0.05": d(0.0), "uniform": d(-1.0, 0.1)}}}
    probe = offline_comparison.greedy_text(SimpleNamespace(greedy=greedy, records=records)).markdown
    assert "what the build does show is a weak pull" in probe and "given with the critic's effect above" in probe
    assert "0.22 %" not in probe and "MSE term's force over the last tenth" not in probe
    paired = {"mean": 0.0, "ci95": 0.001, "low": -0.001, "high": 0.001}
    c = SimpleNamespace(records=records, paired={"llm_crdt-llm_dt": paired}, summary={"llm_dt": {"mean": 0.25}},
                        evidence={"0": {"q_over_return": 1.4, "correlation": 0.5}}, critic_check={"status": "at plateau"})
    effect = offline_comparison.critic_effect_text(c).markdown
    assert f"critic term pulls the DT's actions with {100 * np.median([0.0022] * 2):.3g} % of the force" in effect

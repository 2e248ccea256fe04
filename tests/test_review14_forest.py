"""Review 14's findings on the closing sections' sentences that the forest rows write (B14-2, B14-8), each on a
small record built to break the rule it checks: the sentence says what the claims row says, by the same words."""
from __future__ import annotations

from uavdc_core.pipeline.studies import scheduler_gains
from uavdc_core.report import rules
from uavdc_core.sim.evaluation import mean_ci

from claim_records import SECTIONS, claim_rows, main_page, seeds

ABSTRACT = "LLM-CRDT up to 36.7 % more efficient than DT (the abstract)"
SCHEDULER = "The optimal scheduler beats the baselines (by up to 55 %)"


def _forest(claim: str):
    from uavdc_core.report.forest import forest_rows
    return next(f for f in forest_rows("syn") if f.claim == claim)


# -- B14-2: an "up to" row's sentence gives the range over every point, then the point set against the paper --
def test_an_up_to_sentence_gives_the_claims_rows_range_then_the_point_against_the_paper(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence, gain_words
    sweep = {"methods": {"llm_crdt": {"0.8": seeds(0.95, 1.0), "1.0": seeds(2.0, 2.4)},
                         "dt": {"0.8": seeds(1.0, 1.0), "1.0": seeds(1.0, 1.2)}},
             "gain_over_dt_pct": {}, "profile_sections": SECTIONS,
             "budget_check": {m: {"at_plateau": True, "not_at_plateau": []} for m in ("llm_crdt", "dt")}}
    row = claim_rows(tmp_path, monkeypatch, {"04_system_settings_omega_max": sweep})[ABSTRACT]
    _, gains = rules.sweep_gains(sweep["methods"], {}, "dt")
    spread = rules.range_words(gains, "omega_max")   # the claims row's own words for the range
    assert spread.startswith("from −2.5 % (ω_max = 0.8 rad) to +100.0 % (ω_max = 1.0 rad)") and spread in row.ours
    f = _forest(ABSTRACT)
    words = gain_sentence(f, ", against the paper's 36.7 %")
    # the point below the paper's number shows, and the best point keeps its interval beside the paper's number
    assert words.startswith(f"our paired gain runs {spread}; at ω_max = 1.0 rad"), words
    assert f"{gain_words(f.ours)}: " in words and words.endswith(", against the paper's 36.7 %"), words
    assert spread in " ".join(f.figure_label.split("\n"))   # the label gives the range too (review 15, B15-8)


def test_a_one_point_sweep_says_its_gain_once(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence
    sweep = {"methods": {"llm_crdt": {"1.0": seeds(2.0, 2.4)}, "dt": {"1.0": seeds(1.0, 1.2)}},
             "gain_over_dt_pct": {}, "profile_sections": SECTIONS}
    claim_rows(tmp_path, monkeypatch, {"04_system_settings_omega_max": sweep})
    assert gain_sentence(_forest(ABSTRACT)).startswith("our paired gain at ω_max = 1.0 rad is +100.0 %")


# -- B14-8: the other baselines' gains carry their interval, outcome and seeds, as the claims row says them --
def _schedulers(optimal, **baselines) -> dict:
    t1 = {"optimal": {"llm_crdt": mean_ci(optimal), "planner": mean_ci([2.0, 2.1])}}
    t1 |= {s: {"llm_crdt": mean_ci(v), "planner": mean_ci([1.9, 2.0])} for s, v in baselines.items()}
    return {"table_i": t1, "table_i_paired": {c: scheduler_gains(t1, c) for c in ("llm_crdt", "planner")},
            "table_i_gain_pct": {"llm_crdt": {s: 1.0 for s in baselines}}, "gain_pct": {}, "profile_sections": SECTIONS}


def test_the_schedulers_sentence_gives_each_other_baseline_as_the_claims_row_does(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence
    # random: far below; remaining-data-aware: seed 0's Algorithm 1 below it (−9.09 %), seed 1's above (+5.26 %)
    page = _schedulers([1.0, 2.0], random=[0.5, 1.0], data_aware=[1.1, 1.9], gain_aware=[0.9, 2.1])
    row = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                             "06_scheduler_comparison": page})[SCHEDULER]
    f = _forest(SCHEDULER)
    words = gain_sentence(f)
    assert words.startswith("our paired gain over random is ")
    for name in ("remaining-data-aware", "channel-gain-aware"):   # the claims row's clause, word for word
        clause = next(c for c in row.ours.split("; ") if f" %) over {name}:" in c)
        assert "per seed" in clause and " to " in clause, clause   # with its interval's ends (B21-1)
        assert clause in words, (clause, words)
    assert "per seed −9.09 %, +5.26 %" in words
    assert "per seed" not in f.figure_label   # the label stays a summary, with intervals (review 15, B15-6)


def test_baselines_with_the_same_words_are_named_together(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence
    page = _schedulers([1.0, 2.0], random=[0.5, 1.0], data_aware=[1.01, 1.98], gain_aware=[1.01, 1.98])
    claim_rows(tmp_path, monkeypatch, {"06_scheduler_comparison": page})
    f = _forest(SCHEDULER)
    words = gain_sentence(f)
    assert "over each of remaining-data-aware and channel-gain-aware: " in words and words.count("per seed") == 2, words  # and random's
    assert "−0.99 %, +1.01 %: level on every seed" in words, words
    assert f.others.startswith("over remaining-data-aware and channel-gain-aware +0.3 % (") and \
        f.others.endswith(" %) each, undecided"), f.others

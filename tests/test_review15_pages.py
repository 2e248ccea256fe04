"""Review 15 of the smoke build, the page sentences: a comparison by the means never in the rules table's
words, "level" (a per-seed status) and "within ±5 %" (a paired interval wholly inside the margin), and a
headline that follows the paired outcome (B15-3); every point's paired interval of LLM-CRDT − LLM-DT on
the sweep closings (B15-5); DT "reproduces" its collector only where the test of equality holds (B15-2);
page 06's largest gain with its interval, outcome and seeds (B15-7). The per-seed values are the smoke
build's (/tmp/gold1/results/smoke), rounded."""
from __future__ import annotations

import pytest

from uavdc_core import load_profile
from uavdc_core.report import behaviour_page as p02, pages, rules, scheduler_page as p06, study_pages
from uavdc_core.report.verdicts import WORD
from uavdc_core.report.claim_words import fmt_pct
from uavdc_core.sim.evaluation import mean_ci

RULE_WORDS = ("level with", "level (within", "by the means, within")
"""The rules table's words as a comparison by the means alone wrote them before review 15 (a seed's own
"level, within ±5 %" is the rules table's per-seed status, and stays)."""


# -- B15-3: a comparison by the means is not a verdict ------------------------------------------------
def test_a_gain_of_the_means_is_worded_apart_from_the_rules_table():
    for g in (-0.1, 0.3, 2.4, -7.6, 11.1):
        words = study_pages.mean_words(g)
        assert words.startswith("by the means ") and not any(w in words for w in ("level", "within", "above", "below"))
    assert study_pages.mean_words(2.4) == "by the means close, +2.4 % (less than 5 % apart)"
    assert study_pages.mean_words(-7.6) == "by the means 7.6 % lower"


def test_the_strongest_other_method_is_headed_by_the_paired_outcome():
    """Page 04 (devices), N = 10: the means 0.1 % apart, the seeds +16.5 % and −10.8 %: "undecided", not
    "level with SAC-N (by the means, within ±5 %: −0.1 %)"."""
    crdt, sac_n = mean_ci([0.1188, 0.1414]), mean_ci([0.1019, 0.1585])
    text = study_pages.standing_words({"sweep": "n_devices", "methods": {"llm_crdt": {"10": crdt}, "sac_n": {"10": sac_n}}})
    word = WORD[rules.outcome(crdt, sac_n)]
    assert word == "undecided" and f"at $N$ = 10, against SAC-N: {word} (95 % interval −100.0 to " in text
    assert "by the means close, −0.1 % (less than 5 % apart): 0.130 against 0.130 MB/J" in text
    assert "the seeds disagree" in text and not any(w in text for w in RULE_WORDS)


def _scheduler_point(optimal, random, other):
    per = {"optimal": optimal, "random": random, "data_aware": other, "gain_aware": other}
    return {s: {"llm_crdt": mean_ci(v), "planner": mean_ci([0.5, 0.6])} for s, v in per.items()}


@pytest.fixture
def study():
    """Page 06 at the smoke build: Algorithm 1 +2.4 % over random by the means, its interval −7.9 to +12.7 %."""
    s = p06.SchedulerStudy(load_profile("smoke"), [10, 20])
    main = _scheduler_point([0.14078, 0.35832], [0.13287, 0.35436], [0.14230, 0.35533])
    s.__dict__["table_i"] = main
    s.__dict__["res"] = {10: _scheduler_point([0.11879, 0.14139], [0.11823, 0.14156], [0.11713, 0.14151]), 20: main}
    return s


def test_table_i_bolds_the_paired_outcome_not_a_level_by_the_means(study):
    text = p06.table_i_text(study).markdown
    g = study.paired_table_i["llm_crdt"]["random"]["gain_pct"]
    assert g["low"] < -5 and g["high"] > 5    # an interval wider than the margin both ways: undecided
    assert "over random: **undecided** (+0.006 ± 0.025 MB/J; the paired gain's 95 % interval −7.9 to +12.7 %; by the means close, +2.4 % " \
           "(less than 5 % apart); per seed" in text
    assert not any(w in text for w in RULE_WORDS)


def test_the_sweep_and_page_02_read_the_means_in_words_of_their_own(study):
    side = p06.side_words(study, "random")
    assert side.startswith("by the means close to it (less than 5 % apart) at every value;")
    assert "level with it (within ±5 %) at every value" not in side
    ci = lambda m: {"mean": m, "ci95": 0.1, "n": 2}  # noqa: E731
    words = p02.random_words({"td3": ci(0.092), "td3_bc": ci(0.162), "sac": ci(0.270)}, ci(0.165))
    assert "close to it (less than 5 % apart): TD3+BC 0.162 ± 0.100 (−1.8 %)" in words
    assert not any(w in words for w in RULE_WORDS)
    untrained = p02.untrained_words({"sac": mean_ci([0.16, 0.17])}, {"sac": mean_ci([0.16, 0.17])}, ci(0.165))
    assert "by the means close (less than 5 % apart) to the random policy's 0.165" in untrained
    assert "level (within" not in untrained


# -- B15-7: the largest gain with its interval, outcome and seeds ---------------------------------------
def test_the_largest_gain_carries_its_interval_outcome_and_seeds(study):
    text = p06.best_gain_text(study).markdown
    a, b = study.res[20]["optimal"]["llm_crdt"], study.res[20]["random"]["llm_crdt"]
    g = rules.seed_gain(a, b)
    own = ", ".join(rules.signed(v, " %", 2) for v in rules.own_gains(a, b))
    assert (f"The largest gain of Algorithm 1 over a baseline scheduler: **{rules.signed(p06.best_gain(study))}**, at $N$ = 20 "
            f"(paired by training seed, with its 95 % interval: {fmt_pct(g)} over random: "
            f"undecided, per seed {own}: {rules.sides_words(a, b, 2)})") in text   # the list's precision (B19-4)
    assert " to +" in text.split("largest gain")[1] and "undecided" in text.split("largest gain")[1]


# -- B15-5: every point's paired interval on the sweep closing ------------------------------------------
def test_an_undecided_sweep_closing_gives_every_points_paired_interval():
    """Page 04 (azimuth): within ±5 % of LLM-DT at ω_max = 1.0 rad only, and no interval was printed."""
    m = {"llm_crdt": {"0.8": mean_ci([0.1224, 0.0691]), "1.0": mean_ci([0.1408, 0.3583])},
         "llm_dt": {"0.8": mean_ci([0.1278, 0.0691]), "1.0": mean_ci([0.1406, 0.3583])},
         "dt": {"0.8": mean_ci([0.0997, 0.0401]), "1.0": mean_ci([0.1057, 0.0788])}}
    text = study_pages.over_dt_words({"sweep": "omega_max", "methods": m})
    each = ", ".join(f"at ω_max = {v} rad {pages.fmt_ci(rules.paired_difference(m['llm_crdt'][v], m['llm_dt'][v]), 4, True)}"
                     for v in ("0.8", "1.0"))
    assert each.startswith("at ω_max = 0.8 rad −0.0027 ± 0.03")
    assert f"LLM-CRDT − LLM-DT, paired ({each} MB/J), lies within ±5 % of LLM-DT's mean at ω_max = 1.0 rad only" in text


# -- B15-2: DT reproduces its collector only where the paired interval shows it ------------------------
def test_dt_reproduces_its_collector_only_where_the_test_of_equality_holds():
    collector = mean_ci([0.1981, 0.1860])
    above = p02.collector_match_words(mean_ci([0.2269, 0.2010]), collector)   # +14.5 %, +8.0 %: +0.022 ± 0.088
    assert "reproduces" not in above and "seen on the TD3 data" not in above
    assert "Theorem 1's “DT ≈ its behaviour policy” is not shown on the TD3 data: the paired difference's interval " \
           "contains zero but reaches beyond ±5 % of the collector's mean" in above
    assert above.endswith("seed by seed, DT against that collector: above on every seed (2 of 2).")
    equal = p02.collector_match_words(mean_ci([0.1982, 0.1861]), collector)
    assert "reproduces that collector (the paired difference lies within ±5 % of the collector's mean: Theorem 1's" in equal

"""Review 11, B11-2: a gain of the means is read by the ±5 % margin that every per-seed count and the
claims' table use (:func:`~uavdc_core.report.study_pages.mean_side`): a mean within ±5 % of its
reference is "level with" it, never "above" or "below" by its raw sign; and a flier whose paired
intervals all lie inside the margin is said to be level with every baseline, an effect too small to
count (:func:`~uavdc_core.report.verdicts.paired_outcome`), not "not shown ahead"."""
from __future__ import annotations

import pytest

from uavdc_core import load_profile
from uavdc_core.report import behaviour_page as p02, scheduler_page as p06, study_pages
from uavdc_core.sim.evaluation import mean_ci


def test_a_mean_gain_counts_above_or_below_only_beyond_the_margin():
    assert [study_pages.mean_side(g) for g in (0.3, -2.2, 5.0, -5.0, 5.1, -7.6)] == [0, 0, 0, 0, 1, -1]
    assert study_pages.mean_words(-7.6) == "by the means 7.6 % lower"   # not the rules' words (review 15, B15-3)
    assert study_pages.mean_words(0.3) == "by the means close, +0.3 % (less than 5 % apart)"


def _point(optimal, baseline, planner_base):
    return {s: {"llm_crdt": mean_ci(optimal if s == "optimal" else baseline),
                "planner": mean_ci([0.5, 0.6] if s == "optimal" else planner_base)}
            for s in ("optimal", "random", "data_aware", "gain_aware")}


@pytest.fixture
def study():
    """LLM-CRDT flying: Algorithm 1 +0.3 % by the means over every baseline; the planner flying: −0.09 %
    by the means over each, paired interval well inside ±5 % (the smoke build's shape, review 11)."""
    s = p06.SchedulerStudy(load_profile("smoke"), [10, 20])
    s.__dict__["table_i"] = _point([0.20, 0.30], [0.199, 0.2995], [0.501, 0.6])
    s.__dict__["res"] = {10: _point([0.20, 0.30], [0.1998, 0.2997], [0.501, 0.6]),     # +0.1 % by the means
                         20: _point([0.20, 0.30], [0.199, 0.2995], [0.501, 0.6])}
    return s


def test_table_i_reads_a_small_mean_gain_as_level(study):
    text = p06.table_i_text(study).markdown
    assert "over remaining-data-aware: **within ±5 %** (+0.001 ± 0.003 MB/J; the paired gain's 95 % interval −1.0 to +1.6 %; by the means close, " \
        "+0.3 % (less than 5 % apart)" in text   # the headline is the paired outcome (review 15, B15-3)
    assert "% above**" not in text and "% below**" not in text


def test_a_flier_inside_the_margin_of_every_baseline_is_level_with_them(study):
    words = p06.myopia_words(study)
    assert "With the planner flying, Algorithm 1 lies within ±5 % of every baseline (an effect too small to count" in words
    assert "lies ahead" not in words and "ahead" not in words
    # a lead by the means beyond −5 % whose interval contains zero is still "not shown ahead"
    study.__dict__["table_i"] = _point([0.20, 0.30], [0.24, 0.31], [0.501, 0.6])
    study.__dict__.pop("paired_table_i", None)
    assert "does not show it ahead" in p06.myopia_words(study)


def test_the_sweep_reads_each_mean_by_the_margin(study):
    assert p06.side_words(study, "random").startswith("by the means close to it (less than 5 % apart) at every value;")
    study.__dict__["res"][20] = _point([0.20, 0.30], [0.21, 0.33], [0.501, 0.6])      # −9.1 % by the means
    assert p06.side_words(study, "random").startswith(
        "by the means close to it (less than 5 % apart) at $N$ = 10 and lower than it at $N$ = 20;")


def test_the_strongest_other_method_within_the_margin_is_level():
    res = {"sweep": "n_devices", "methods": {"llm_crdt": {"10": mean_ci([0.15, 0.11])},
                                             "sac_n": {"10": mean_ci([0.13, 0.1302])}}}
    text = study_pages.standing_words(res)
    assert "at $N$ = 10, against SAC-N: undecided (95 % interval −100.0 to +196.2 %, cut at −100 %; by the means close, " \
        "−0.1 % (less than 5 % apart): 0.130 against 0.130 MB/J" in text   # review 15, B15-3
    assert "below SAC-N" not in text


def test_page_02_reads_the_means_against_random_by_the_margin():
    ci = lambda m: {"mean": m, "ci95": 0.1, "n": 2}  # noqa: E731
    words = p02.random_words({"td3": ci(0.092), "td3_bc": ci(0.162), "sac": ci(0.270)}, ci(0.165))
    assert "close to it (less than 5 % apart): TD3+BC 0.162 ± 0.100 (−1.8 %); lower (beyond −5 %): TD3 0.092 ± 0.100." in words

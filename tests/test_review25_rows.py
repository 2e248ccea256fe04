"""Review 25's findings: §3.4 reads Table 3.4's largest contrast, the data's slow slots (B25-2), and §3.6 reads
Table 3.5's pull columns too; the gain's formula in one form is the browser check's (B25-1)."""
from __future__ import annotations

import numpy as np


def test_the_actions_reading_gives_the_share_of_slow_slots():
    from uavdc_core.report.policy_actions import actions_words
    data = np.array([[0.0, -0.9, 0.0], [0.0, 0.9, 0.0]])          # half the data's slots fly slowly
    fast = np.array([[0.0, 0.1, 0.0], [0.0, 0.0, 0.0]])
    words = actions_words({"SAC dataset": data, "BC, last checkpoint": fast})
    assert "The data fly slowly (speed a1 < −0.5) in 50.0 % of their actions, the policies in 0.0 to 0.0 %: none keeps " \
           "the data's slow slots." in words, words
    same = actions_words({"SAC dataset": data, "BC, last checkpoint": data})
    assert "the policies in 50.0 to 50.0 %. " in same and "none keeps" not in same


def test_the_critics_answer_reads_the_pull_columns():
    from uavdc_core.report.critic_trust_page import learned_words
    ev = {"0": {"q_over_return": 1.02, "correlation": 0.9, "pull": 0.002, "pull_positive_share": 0.52},
          "1": {"q_over_return": 0.99, "correlation": 0.8, "pull": -0.008, "pull_positive_share": 0.46}}
    words = learned_words(ev, "at plateau")
    assert "eq. (25)'s pull on the DT's action, held out, is +0.002 on seed 0 and −0.008 on seed 1, the critics " \
           "preferring the DT's action to the data's on 52 % of segments on seed 0 and 46 % of segments on seed 1: " \
           "within 10 points of an even split on every seed, so the critics barely tell the DT's action from the " \
           "data's" in words, words   # the split read, each share with its seed (review 26, B26-1)
    assert "So the critics have learned the returns' scale here" in words    # both within ±5 %, at plateau
    assert "not shown" in learned_words(ev, "undetermined")


def test_a_preference_far_from_an_even_split_is_read_as_a_ranking():
    from uavdc_core.report.critic_trust_page import learned_words
    ev = {"0": {"q_over_return": 1.0, "correlation": 0.9, "pull": 0.02, "pull_positive_share": 0.8}}
    assert "beyond 10 points of an even split on some seed" in learned_words(ev, "at plateau")

"""Review 27's findings: §3.6 reads the critics' preference itself, not sending the reader to the probe below, which
measures no pull (B27-1); Table 3.1's caption says a model trained first in its process holds one-off costs (B27-2)."""
from __future__ import annotations

from types import SimpleNamespace

from uavdc_core import load_profile
from uavdc_core.report import offline_comparison
from uavdc_core.report.critic_trust_page import learned_words


def test_the_critics_preference_is_read_in_place():
    ev = {"0": {"q_over_return": 1.0, "correlation": 0.9, "pull": 0.002, "pull_positive_share": 0.52}}
    words = learned_words(ev, "at plateau")
    assert "so the critics barely tell the DT's action from the data's" in words, words
    assert "probe" not in words


def test_the_train_time_caption_says_a_first_job_holds_one_off_costs():
    words = offline_comparison.train_time_words(SimpleNamespace(profile=load_profile("smoke")))
    assert words.endswith("A model trained first in its process also holds that process's one-off costs, such as the "
                          "backbone's conversion or first check, so a gap between two rows can be one-off, not per step.")

"""Page 06 says what it found (issue 32, item 6): Algorithm 1 below or above each baseline with the
sign and size from its tables, and why two baselines coincide for one flier only, as far as the
page's numbers show it."""
from __future__ import annotations

import numpy as np
import pytest

from uavdc_core import load_profile
from uavdc_core.report import rules, scheduler_page as p06
from uavdc_core.sim.evaluation import mean_ci
from uavdc_core.sim.policies import HoverPlanner


def _point(optimal, data_aware, gain_aware, planner_gap=0.01):
    per = {"optimal": optimal, "random": optimal, "data_aware": data_aware, "gain_aware": gain_aware}
    return {s: {"llm_crdt": mean_ci(v), "planner": mean_ci([0.5, 0.6] if s != "gain_aware" else [0.5 + planner_gap, 0.6])}
            for s, v in per.items()}


@pytest.fixture
def study():
    s = p06.SchedulerStudy(load_profile("smoke"), [10, 20])
    s.__dict__["table_i"] = _point([0.20, 0.30], [0.22, 0.33], [0.22, 0.33])   # filled as the page would compute them
    s.__dict__["res"] = {10: _point([0.10, 0.12], [0.11, 0.13], [0.11, 0.13]),
                         20: _point([0.20, 0.30], [0.22, 0.33], [0.22, 0.33])}
    s.__dict__["rb"] = {"n_rbs": 10, "slots": 40, "mean_covered": 3.0, "max_covered": 12, "share_contended": 0.05,
                        "share_idle": 0.1}
    s.__dict__["rb_llm_crdt"] = {"n_rbs": 10, "slots": 60, "mean_covered": 2.0, "max_covered": 9,
                                 "share_contended": 0.0, "share_idle": 0.2}
    return s


def test_table_i_text_gives_algorithm_1s_gap_with_its_sign(study):
    text = p06.table_i_text(study).markdown
    gain = p06.table_i_gain_pct(study)["llm_crdt"]["data_aware"]
    # the headline is the paired outcome, the ratio of the means only "by the means" (review 15, B15-3)
    assert gain < 0 and f"over remaining-data-aware: **undecided** (−0.025 ± 0.064 MB/J; the paired gain's 95 % interval −32.2 to +14.0 %; by " \
        f"the means {abs(gain):.1f} % lower;" in text
    assert "over random: **within ±5 %** (+0.000 ± 0.000 MB/J; the paired gain's 95 % interval 0.0 to 0.0 %; by the means close, 0.0 %" in text
    # each seed's own gain, its difference in % of that seed's baseline (0.22, 0.33): both below (review 5, item 3)
    assert "per seed, each seed's own gain over the same seed's model: −9.09 %, −9.09 %" in text
    assert "disagree" not in text and "-7.27 %" not in text   # not each seed's difference in % of the two-seed mean
    # one seed above, one below: the gain takes the mean difference's sign (+0.0025 MB/J, +0.6 %)
    study.__dict__["table_i"] = _point([0.20, 0.60], [0.22, 0.575], [0.22, 0.575])
    study.__dict__.pop("paired_table_i", None)
    text = p06.table_i_text(study).markdown
    # +0.6 % by the means lies inside the ±5 % margin: level, not "above" (review 11, B11-2)
    assert "over remaining-data-aware: **undecided** (+0.003 ± 0.286 MB/J; the paired gain's 95 % interval −71.3 to +72.6 %; by the means close, " \
        "+0.6 % (less than 5 % apart)" in text
    # review 8, B-7: per seed −9.09 %, +4.35 %: the second lies within ±5 %, level, no disagreement in sign
    assert "−9.09 %, +4.35 %: below on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +4.35 %)" in text
    assert "disagree" not in text


def test_the_sweeps_range_is_said_with_its_sign(study):
    text = p06.best_gain_text(study).markdown
    lo, hi = p06.gain_ranges(study)["data_aware"]
    # review 5, items 2 and 16: a side is read on each value's paired interval, not on the means alone
    assert hi < 0 and f"over remaining-data-aware {rules.signed(lo, '')} to {rules.signed(hi)} (by the means lower than it at every value; " \
        "paired by seed, its interval excludes zero at $N$ = 10 only)" in text
    assert "no interval" not in text
    study.__dict__["res"][10] = _point([0.10, 0.14], [0.11, 0.13], [0.11, 0.13])   # seeds -9.1 %, +7.7 %
    text = p06.best_gain_text(study).markdown
    # by the means 0.0 % at N = 10 (level, within ±5 %) and −9.1 % at N = 20 (review 11, B11-2)
    assert "(by the means close to it (less than 5 % apart) at $N$ = 10 and lower than it at $N$ = 20; paired by seed, its " \
        "interval excludes zero at no value, and the seeds disagree (beyond ±5 % both ways) at $N$ = 10)" in text
    study.__dict__["res"][10] = _point([0.10, 0.135], [0.099, 0.13], [0.099, 0.13])   # seeds +1.0 %, +3.8 %: level
    text = p06.best_gain_text(study).markdown
    assert "every seed lies level with it (each seed's own gain inside ±5 %) at $N$ = 10" in text and "disagree" not in text


def test_the_two_proxy_schedulers_agree_whenever_at_most_m_devices_are_covered():
    agree = p06.proxy_matchings_agree(10, instances=120)
    assert agree["few"] > 0 and agree["few_same"] == agree["few"]
    assert agree["many"] > 0 and agree["many_same"] < agree["many"]   # with more, they choose


def test_the_twin_baselines_text_claims_only_what_the_numbers_show(study):
    text = p06.twin_baselines_text(study).markdown
    assert "identical with LLM-CRDT flying" in text and "different (by up to 1.00e-02 MB/J) with the planner" in text
    assert "5.0 % of them" in text and "have no such slot, which is why" in text   # LLM-CRDT's own count: 0 %
    study.__dict__["rb_llm_crdt"] = dict(study.rb_llm_crdt, share_contended=0.02)
    assert "(2.0 %), yet its two efficiencies are identical" in p06.twin_baselines_text(study).markdown
    study.__dict__["table_i"] = _point([0.20, 0.30], [0.22, 0.33], [0.21, 0.33])
    assert "pick different devices" in p06.twin_baselines_text(study).markdown


def test_contention_is_counted_along_llm_crdts_own_flights(study):
    text = p06.contention_text(study).markdown
    assert "more than M compete in **5.0 %**" in text and "Along LLM-CRDT's own flights" in text
    assert "60 slots" in text and "more than M compete in **0.0 %** of them" in text


def test_contention_counts_the_slots_of_every_flight():
    """The planner's count: one entry per slot flown on the evaluation episodes, shares in [0, 1]."""
    from uavdc_core.pipeline import studies
    with pytest.raises(ValueError, match="flown_by"):
        studies.rb_contention("smoke", flown_by="dt")
    rb = studies.rb_contention("smoke")
    assert rb["slots"] > 0 and 0 <= rb["share_contended"] <= 1 and rb["max_covered"] >= rb["mean_covered"]


class _LockstepPlanner:
    """The planner as a batched controller (as the decision transformers are): one planner a copy of the env."""

    def begin_episodes(self, envs):
        self.planners = [HoverPlanner() for _ in envs]
        for planner, env in zip(self.planners, envs):
            planner.begin_episode(env)

    def act_batch(self, obs, active):
        return np.stack([planner.act(o) for planner, o in zip(self.planners, obs)])

    def observe_batch(self, rewards):
        pass


def test_contention_counts_every_lockstep_episodes_slots():
    """A batched controller flies its episodes on deep copies of the env: the count must hold every
    copy's slots, the same counts as the same flights one episode at a time."""
    from uavdc_core.pipeline import studies
    p = load_profile("smoke", {"evaluation.episodes": 3})
    alone = studies.covered_counts(p, [HoverPlanner()])
    assert alone["slots"] > p.system.horizon  # more than one episode's slots
    assert studies.covered_counts(p, iter([_LockstepPlanner()])) == alone


def test_a_baseline_ahead_of_algorithm_1_is_explained_only_where_one_is(study):
    """Algorithm 1 is each slot's optimum, not the episode's: the page says why a baseline can come
    out ahead where one does (here remaining-data-aware, 9 % above), and says nothing where none does."""
    text = p06.table_i_text(study).markdown
    paired = study.paired_table_i["llm_crdt"]["data_aware"]["gain_pct"]
    ahead = "A baseline comes out ahead of Algorithm 1 (LLM-CRDT flying, remaining-data-aware"
    maybe = "but within an interval that contains zero: this build does not show it ahead"
    # per seed -7.3 % and -10.9 %: below on both, yet two seeds' interval contains zero (review 4, item 9);
    # a lead not shown is not explained (review 5, item 16)
    assert paired["low"] < 0 < paired["high"] and maybe in text and "does not look ahead" not in text and ahead not in text
    assert "(LLM-CRDT flying, remaining-data-aware;" in p06.myopia_words(study).split("lies ahead of Algorithm 1")[1]
    g = study.paired_table_i["llm_crdt"]["data_aware"]["gain_pct"]
    g["high"], g["ci95"] = -1.0, -1.0 - g["mean"]     # an interval below zero (mean ± ci95, as paired_outcome reads it)
    assert ahead in p06.myopia_words(study) and "does not look ahead" in p06.myopia_words(study)
    study.__dict__["table_i"] = _point([0.22, 0.33], [0.20, 0.30], [0.20, 0.30], planner_gap=-0.01)
    study.__dict__.pop("paired_table_i", None)
    assert "ahead" not in p06.myopia_words(study) and "look ahead" not in p06.table_i_text(study).markdown
    # seeds that disagree (-40 % and +48 % of the baseline's mean): the paired difference, and so the
    # gain, above zero: no baseline is ahead, and the page explains nothing (review 3)
    study.__dict__["table_i"] = _point([0.10, 0.42], [0.20, 0.30], [0.20, 0.30], planner_gap=-0.01)
    study.__dict__.pop("paired_table_i", None)
    assert "ahead" not in p06.myopia_words(study)


def test_page_06_gives_the_systems_values_once(study):
    """The page's system caveat, with every value beside Table I's, is said once (it was repeated 9
    times); the other mentions use its short name."""
    from uavdc_core.report import pages
    long = pages.system_words(study.profile.system)
    assert long.startswith("this build's system, not Table I's (")
    assert long in p06.models_text(study).markdown
    for text in (p06.table_i_text(study), p06.contention_text(study), p06.twin_baselines_text(study),
                 p06.best_gain_text(study)):
        assert long not in text.markdown
    assert "at Table I," not in p06.gain_table(study).caption


def test_a_sweep_point_and_the_paired_table_that_disagree_in_sign_say_why(study):
    """Review 3 gave Algorithm 1 "above it at every value" on the sweep (ratio of the means) beside 0.1 %
    below in the paired table (then the mean of per-seed ratios). Both are now the ratio of the means, so
    on the same models they agree; a sweep with models of its own can still differ, and says why."""
    assert study.profile.system.n_devices == 20
    assert p06.sign_split_words(study) == ""                     # both say below: nothing to reconcile
    seeds_disagree = _point([0.20, 0.60], [0.22, 0.575], [0.22, 0.575])   # per seed -7.3 %, +9.1 %; means +0.6 %
    study.__dict__["table_i"], study.__dict__["res"][20] = seeds_disagree, seeds_disagree
    study.__dict__.pop("paired_table_i", None)
    assert p06.sign_split_words(study) == ""                     # the same models: the same ratio of the means
    study.__dict__["res"][20] = _point([0.20, 0.30], [0.22, 0.33], [0.22, 0.33])   # the sweep's own models
    words = p06.sign_split_words(study)
    assert "At $N$ = 20, the main comparison's setting, the side differs" in words
    assert "over remaining-data-aware −9.1 % (lower) here against +0.6 % (close: less than 5 % apart) there" in words
    assert "this sweep's models are its own" in words and words in p06.best_gain_text(study).markdown
    study.__dict__["res"][20] = _point([0.20, 0.30], [0.2005, 0.3005], [0.2005, 0.3005])   # −0.2 % here, +0.6 % there
    assert p06.sign_split_words(study) == ""                     # level on both sides of the margin: no split

"""Review 16 of the smoke build, the claims rows, the forest label, page 06's sentence and page 07's overview:
the critic's share within ±5 % says the gain over DT is LLM-DT's only where that gain is shown (B16-1); the
scheduler rows name the page of their sweep by its title, linked, and not "page 06" nor "its own models"
(B16-5); the forest's scheduler label gives the range over that sweep (B16-7); page 06's difference in MB/J
has its interval in MB/J (B16-10); page 07's overview does not say "full" trains every weight (B16-11). The
per-seed values are the smoke build's (/tmp/gold1/results/smoke), rounded."""
from __future__ import annotations

import json
from pathlib import Path

from uavdc_core import load_profile
from uavdc_core.pipeline.studies import scheduler_gains
from uavdc_core.report import claim_words, pages, rules, scheduler_page as p06
from uavdc_core.report.verdicts import WORD
from uavdc_core.sim.evaluation import mean_ci

from claim_records import SECTIONS, seeds

NAMES = {"random": "random", "data_aware": "remaining-data-aware", "gain_aware": "channel-gain-aware"}
SWEEP = {"10": {"random": 0.15, "data_aware": 0.6, "gain_aware": 0.6},
         "20": {"random": 2.44, "data_aware": 0.29, "gain_aware": 0.29}}
"""Page 06's gains over its sweep of N at the smoke build (its results' ``gain_pct``), rounded."""
RANGE = rules.range_words({v: ({"mean": g["random"]}, 0) for v, g in SWEEP.items()}, "n_devices")
"""Algorithm 1's range over random across that sweep, as the claims row gives it."""
SHARE = "LLM-CRDT − LLM-DT, paired by seed, lies within ±5 % of LLM-DT's mean at every point (2 of 2)"
WHOSE = "so LLM-CRDT's gain over DT is LLM-DT's (pre-trained weights, frozen and adapted with LoRA), not the critic's"
WOULD = "so a gain of LLM-CRDT over DT would be LLM-DT's (pre-trained weights, frozen and adapted with LoRA), not the critic's"


def _devices(dt10=(0.04061, 0.04187), dt20=(0.10566, 0.07879)) -> dict:
    """The device-count sweep at the smoke build: LLM-CRDT − LLM-DT within ±5 % at both points, LLM-CRDT's
    paired gain over DT +215.5 % (−100.0 to +544.1 %) and +170.6 % (−100.0 to +1854.3 %): undecided."""
    return {"llm_crdt": {"10": seeds(0.11879, 0.14139), "20": seeds(0.14078, 0.35832)},
            "llm_dt": {"10": seeds(0.11879, 0.14087), "20": seeds(0.14065, 0.35833)},
            "dt": {"10": seeds(*dt10), "20": seeds(*dt20)}}


# -- B16-1: the gain over DT is LLM-DT's only where it is shown --------------------------------------------------
def test_the_critics_share_does_not_credit_llm_dt_with_an_undecided_gain_over_dt():
    m = _devices()
    assert all(rules.outcome(m["llm_crdt"][v], m["dt"][v]) == 0 for v in ("10", "20"))   # the smoke build's
    words = claim_words.critic_share_words(m, "n_devices")
    assert WHOSE not in words and "LLM-DT's, not" not in words
    assert (f"{SHARE}, {WOULD}; but that gain is not shown at 2 of 2 points (LLM-CRDT − DT, paired by seed: "
            f"{WORD[0]} at N = 10 and N = 20)") in words, words
    assert words.endswith("; LLM-DT lies above DT on every seed at every point (4 of 4), and LLM-DT − DT paired by "
                          "seed at N = 10 +0.089 ± 0.132 MB/J: undecided, at N = 20 +0.157 ± 1.554 MB/J: undecided"), words


def test_the_critics_share_credits_llm_dt_where_the_gain_over_dt_is_shown_above():
    m = _devices(dt20=(0.09078, 0.30832))   # at N = 20 each seed 0.050 MB/J above DT: the gain shown above
    assert rules.outcome(m["llm_crdt"]["20"], m["dt"]["20"]) == 1
    words = claim_words.critic_share_words(m, "n_devices")
    assert (f"{SHARE}, {WOULD}; it is shown at N = 20 only, not at 1 of 2 points (LLM-CRDT − DT, paired by seed: "
            f"{WORD[0]} at N = 10)") in words, words
    m = _devices(dt10=(0.08879, 0.11139), dt20=(0.09078, 0.30832))   # shown above at every point: the old sentence, rightly
    assert f"{SHARE}, {WHOSE}" in claim_words.critic_share_words(m, "n_devices")


# -- B16-5: the sweep's page by its title, linked; one of its points is the main comparison's -------------------
def test_the_scheduler_rows_name_the_sweeps_page_by_its_title_and_not_its_own_models():
    words = claim_words.sweep_range_words(SWEEP, "random")
    link = pages.doc_link("06_scheduler_comparison")
    assert link.startswith(f"{{doc}}`{pages.TITLES['06_scheduler_comparison']} ")
    assert words == f"across paper Fig. 7's sweep of N (on the {link} page, not judged): {RANGE}"
    assert "page 06" not in words and "its own models" not in words
    assert RANGE == "from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points"


# -- B16-7: the forest's scheduler label gives the range over the sweep ------------------------------------------
def _scheduler_row(tmp_path, monkeypatch, sweep):
    from uavdc_core.report.forest import forest_rows
    from uavdc_core.report.results import save_results
    t1 = {s: {"llm_crdt": mean_ci(v), "planner": mean_ci([0.5, 0.6])} for s, v in (
        ("optimal", [0.14078, 0.35832]), ("random", [0.13287, 0.35436]), ("data_aware", [0.14230, 0.35533]),
        ("gain_aware", [0.14230, 0.35533]))}
    page = {"table_i": t1, "table_i_paired": {c: scheduler_gains(t1, c) for c in ("llm_crdt", "planner")},
            "gain_pct": sweep, "parameter": "n_devices", "profile_sections": SECTIONS}
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    save_results("06_scheduler_comparison", "syn", page)
    return next(f for f in forest_rows("syn") if f.label == "Algorithm 1 over a baseline scheduler")


def test_the_schedulers_label_gives_the_range_of_the_gain_it_draws(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence
    f = _scheduler_row(tmp_path, monkeypatch, SWEEP)
    label = " ".join(f.figure_label.split("\n"))
    assert f.where == "over random" and label.startswith(
        f"{f.label} (over random {rules.signed(f.ours['mean'])}; its sweep "
        f"{RANGE}; over remaining-data-aware and channel-gain-aware "), label
    # the sentence keeps its form: the range is in the seeds' words, beside each baseline's
    words = gain_sentence(f)
    assert words.startswith("our paired gain over random is ") and "runs from" not in words
    assert words.count("its sweep") == 0 and words.count("not judged): from") == 2   # random; the other two together
    one = _scheduler_row(tmp_path, monkeypatch, {"20": SWEEP["20"]})   # one point is no range
    assert "its sweep" not in one.figure_label


# -- B16-10: a difference in MB/J with its interval in MB/J, the gain's in % labelled apart --------------------
def test_page_06_gives_the_difference_and_the_gain_each_with_its_own_interval():
    s = p06.SchedulerStudy(load_profile("smoke"), [10, 20])
    main = {k: {"llm_crdt": mean_ci(v), "planner": mean_ci([0.5, 0.6])} for k, v in (
        ("optimal", [0.14078, 0.35832]), ("random", [0.13287, 0.35436]), ("data_aware", [0.14230, 0.35533]),
        ("gain_aware", [0.14230, 0.35533]))}
    s.__dict__["table_i"] = main
    s.__dict__["res"] = {20: main}
    text = p06.table_i_text(s).markdown
    d = s.paired_table_i["llm_crdt"]["random"]["difference"]
    assert f"{d['mean']:+.3f} ± {d['ci95']:.3f}" == "+0.006 ± 0.025"
    assert ("over random: **undecided** (+0.006 ± 0.025 MB/J; the paired gain's 95 % interval −7.9 to +12.7 %; "
            "by the means close, +2.4 %") in text, text
    assert "MB/J, 95 % interval" not in text


# -- B16-11: full fine-tuning trains every weight the model uses, not every weight ------------------------------
def test_page_07s_overview_says_what_full_fine_tuning_leaves_untrained():
    nb = json.loads((Path(__file__).parents[1] / "notebooks" / "07_lora_rank.ipynb").read_text())
    overview = "".join(nb["cells"][0]["source"])
    assert "fine-tunes every weight." not in overview and "fine-tunes every weight the model uses" in overview
    assert "token-embedding" in overview and "`inputs_embeds`" in overview   # as §10.1's count says it


# -- review 17, B17-1: a sweep row's LLM-DT-over-DT count has its paired reading beside it -------------------------
def test_a_sweep_rows_count_over_dt_has_its_paired_reading():
    from uavdc_core.sim.evaluation import mean_ci

    def s(*v):
        return {**mean_ci(list(v)), "values": list(v)}
    methods = {"llm_crdt": {"0.8": s(0.12, 0.13), "1.0": s(0.20, 0.31)},
               "llm_dt": {"0.8": s(0.12, 0.13), "1.0": s(0.20, 0.31)},
               "dt": {"0.8": s(0.09, 0.10), "1.0": s(0.10, 0.11)}}
    words = claim_words.critic_share_words(methods, "omega_max")
    assert "LLM-DT lies above DT on every seed at every point (4 of 4)" in words, words
    assert ", and LLM-DT − DT paired by seed at ω_max = 0.8 rad +0.030 ± 0.000 MB/J: above, at ω_max = 1.0 rad " \
           "+0.150 ± 0.635 MB/J: undecided" in words, words

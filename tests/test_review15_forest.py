"""Review 15's findings on the forest rows (B15-6, B15-7, B15-8): the landing figure's labels and the closing
sentences give each gain with its interval, outcome and seeds, and an "up to" its range, by the claims rows'
rules; each test on a small record built to break the rule it checks."""
from __future__ import annotations

from uavdc_core.pipeline.studies import scheduler_gains
from uavdc_core.report import rules
from uavdc_core.report.verdicts import WORD
from uavdc_core.sim.evaluation import mean_ci

from claim_records import SECTIONS, seeds

SCHEDULER = "The optimal scheduler beats the baselines (by up to 55 %)"
ABSTRACT = "LLM-CRDT up to 36.7 % more efficient than DT (the abstract)"
LORA = "A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16"
NAMES = {"random": "random", "data_aware": "remaining-data-aware", "gain_aware": "channel-gain-aware"}


def _save(tmp_path, monkeypatch, pages: dict) -> dict:
    """The forest rows ({label: row}) of ``pages`` ({page: results}), saved under profile "syn"."""
    from uavdc_core.report.forest import forest_rows
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    for page, data in pages.items():
        save_results(page, "syn", data)
    return {f.label: f for f in forest_rows("syn")}


def _schedulers(optimal, sweep=None, **baselines) -> dict:
    t1 = {"optimal": {"llm_crdt": mean_ci(optimal), "planner": mean_ci([2.0, 2.1])}}
    t1 |= {s: {"llm_crdt": mean_ci(v), "planner": mean_ci([1.9, 2.0])} for s, v in baselines.items()}
    return {"table_i": t1, "table_i_paired": {c: scheduler_gains(t1, c) for c in ("llm_crdt", "planner")},
            "gain_pct": sweep or {}, "parameter": "n_devices", "profile_sections": SECTIONS}


# random well below Algorithm 1 on seed 0, level on seed 1; the other two undecided, one seed below and one above
PAGE06 = dict(random=[0.8, 1.95], data_aware=[1.1, 1.9], gain_aware=[1.1, 1.9])
SWEEP = {"10": {"random": 0.15, "data_aware": 0.6, "gain_aware": 0.6},
         "20": {"random": 2.44, "data_aware": -0.29, "gain_aware": -0.29}}


def _sched_row(tmp_path, monkeypatch, sweep=None):
    page = _schedulers([1.0, 2.0], sweep, **PAGE06)
    return _save(tmp_path, monkeypatch, {"06_scheduler_comparison": page})["Algorithm 1 over a baseline scheduler"], page


# -- B15-6: the label gives the other baselines' gains with their interval and outcome, not a bare mean ---------
def test_the_schedulers_label_gives_each_other_baselines_interval_and_outcome(tmp_path, monkeypatch):
    from uavdc_core.report.claim_words import fmt_pct
    from uavdc_core.report.verdicts import paired_outcome
    f, page = _sched_row(tmp_path, monkeypatch)
    g = page["table_i_paired"]["llm_crdt"]["data_aware"]
    o = paired_outcome(g["difference"], page["table_i"]["data_aware"]["llm_crdt"]["mean"])
    label = " ".join(f.figure_label.split("\n"))
    want = f"over remaining-data-aware and channel-gain-aware {fmt_pct(g['gain_pct'])} each, {WORD[o]}"
    assert " to " in want and want in label, (want, label)
    assert f"{rules.signed(g['gain_pct']['mean'])} each" not in label   # the old bare mean


def test_a_label_keeps_to_its_width_and_breaks_between_names_and_numbers(tmp_path, monkeypatch):
    from uavdc_core.report.forest import LABEL_WIDTH
    f, _ = _sched_row(tmp_path, monkeypatch)
    lines = f.figure_label.split("\n")
    assert len(lines) <= 4 and all(len(x) <= LABEL_WIDTH for x in lines), lines
    assert all(not x.endswith(("=", "±", "from", "to")) for x in lines), lines   # a number stays whole


# -- B15-7: the main gain has its outcome and per-seed reading, by the rule of every other gain ------------------
def test_the_schedulers_main_gain_has_its_outcome_and_seeds(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence, gain_words
    f, page = _sched_row(tmp_path, monkeypatch)
    a, b = (page["table_i"][k]["llm_crdt"] for k in ("optimal", "random"))
    own = ", ".join(rules.signed(v, " %", 2) for v in rules.own_gains(a, b))
    words = gain_sentence(f, ", against the paper's 55 %")
    want = (f"our paired gain over random is {gain_words(f.ours)}: {WORD[rules.outcome(a, b)]}, per seed {own}: "
            f"{rules.sides_words(a, b, 2)}, against the paper's 55 %")   # the list's own precision (B19-4)
    assert want in words and "on 1 of 2 seeds" in want, (want, words)


def test_a_lora_rows_gain_has_its_outcome_and_seeds(tmp_path, monkeypatch):
    from uavdc_core.report.forest import claim_sentence, gain_words
    e = {"0": seeds(1.0, 1.0), "16": seeds(0.5, 1.2), "full": seeds(0.4, 0.2)}
    rows = _save(tmp_path, monkeypatch, {"07_lora_rank": {"efficiency": e}})
    r16, full = rows["LoRA r = 16 over r = 0 (frozen backbone)"], rows["Full fine-tuning over r = 0 (frozen backbone)"]
    words = claim_sentence([r16, full])
    for f, k in ((r16, "16"), (full, "full")):
        own = ", ".join(map(rules.signed, rules.own_gains(e[k], e["0"])))
        assert f"{gain_words(f.ours)}: {WORD[rules.outcome(e[k], e['0'])]}, per seed {own}: " \
               f"{rules.sides_words(e[k], e['0'])}, against the " in words, words
    assert "the seeds disagree" in words and "below on every seed (2 of 2)" in words


def test_a_sweep_rows_largest_point_has_its_outcome_and_seeds(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence, gain_words
    crdt, dt = {"0.8": seeds(0.95, 1.0), "1.0": seeds(2.0, 2.4)}, {"0.8": seeds(1.0, 1.0), "1.0": seeds(1.0, 1.2)}
    rows = _save(tmp_path, monkeypatch, {"04_system_settings_omega_max": {
        "methods": {"llm_crdt": crdt, "dt": dt}, "gain_over_dt_pct": {}, "profile_sections": SECTIONS}})
    f = rows["LLM-CRDT over DT, azimuth (abstract)"]
    own = ", ".join(map(rules.signed, rules.own_gains(crdt["1.0"], dt["1.0"])))
    assert f"{gain_words(f.ours)}: {WORD[rules.outcome(crdt['1.0'], dt['1.0'])]}, per seed {own}: above on every " \
           "seed (2 of 2)" in gain_sentence(f), gain_sentence(f)


# -- B15-8: an "up to" row and label give the range over every point of the sweep --------------------------------
def test_a_sweep_rows_label_gives_its_range_after_the_point_it_draws(tmp_path, monkeypatch):
    crdt, dt = {"0.8": seeds(0.5, 0.6), "1.0": seeds(1.0, 1.2)}, {"0.8": seeds(1.0, 1.0), "1.0": seeds(1.0, 1.2)}
    rows = _save(tmp_path, monkeypatch, {"04_system_settings_omega_max": {
        "methods": {"llm_crdt": crdt, "dt": dt}, "gain_over_dt_pct": {}, "profile_sections": SECTIONS}})
    f = rows["LLM-CRDT over the benchmarks, azimuth"]
    _, gains = rules.sweep_gains({"llm_crdt": crdt, "dt": dt}, {}, "benchmarks")
    spread = rules.range_words(gains, "omega_max")
    assert spread.startswith("from −45.0 % (ω_max = 0.8 rad)")   # the point the largest one hid
    assert " ".join(f.figure_label.split("\n")).startswith(f"{f.label} (ω_max = 1.0 rad; its sweep {spread}): ")


def test_the_scheduler_clause_gives_its_range_over_page_06s_sweep():
    from uavdc_core.report.claim_words import scheduler_words
    page = _schedulers([1.0, 2.0], SWEEP, **PAGE06)
    words, _ = scheduler_words(page["table_i_paired"]["llm_crdt"], page["table_i"], NAMES, SWEEP, "n_devices")
    for w, sch in zip(words, page["table_i_paired"]["llm_crdt"]):
        gains = {v: ({"mean": g[sch]}, 0) for v, g in SWEEP.items()}
        assert w.endswith("; across paper Fig. 7's sweep of N (on the {doc}`Device selection and RB allocation "
                          f"</generated/06_scheduler_comparison>` page, not judged): "
                          f"{rules.range_words(gains, 'n_devices')}"), w
    assert "from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points" in words[0]
    assert "from −0.3 % (N = 20) to +0.6 % (N = 10), 2 points" in words[1]
    # without the sweep the clause is as before
    plain, _ = scheduler_words(page["table_i_paired"]["llm_crdt"], page["table_i"], NAMES)
    assert all("sweep" not in w for w in plain) and [w.split("; across")[0] for w in words] == plain


def test_the_schedulers_sentence_gives_each_baselines_range_over_the_sweep(tmp_path, monkeypatch):
    from uavdc_core.report.forest import gain_sentence
    f, _ = _sched_row(tmp_path, monkeypatch, SWEEP)
    words = gain_sentence(f, ", against the paper's 55 %")
    main, rest = words.split(", against the paper's 55 %; ")
    assert main.endswith("above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +2.56 %)"), main
    # the range follows the paper's number, whose "our 95 % interval" is the main gain's (review 21, B21-5)
    across, rest = rest.split("; ", 1)
    assert across.startswith("across paper Fig. 7's sweep of N") and across.endswith(
        "06_scheduler_comparison>` page, not judged): from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points"), across
    assert rest.startswith("+") and " over each of remaining-data-aware and channel-gain-aware: " in rest, rest
    assert rest.endswith("from −0.3 % (N = 20) to +0.6 % (N = 10), 2 points"), rest

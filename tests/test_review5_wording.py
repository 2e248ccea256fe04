"""Reader review 5 of the smoke book: each wording rule its mend added, on synthetic records built to
break it (the item numbers are the review's)."""
from __future__ import annotations

import inspect
import json
from pathlib import Path
from types import SimpleNamespace

import matplotlib

matplotlib.use("agg")

import pytest  # noqa: E402

from uavdc_core import load_profile  # noqa: E402
from uavdc_core.report import rules  # noqa: E402
from uavdc_core.sim.evaluation import mean_ci  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def smoke():
    return load_profile("smoke")


# -- item 1: a caption names the statistic the claims page judges ------------------------------------
def test_the_sweep_gain_caption_says_its_ratio_is_the_claims_pages_paired_gain(smoke):
    from uavdc_core.report import study_pages as p04
    s = p04.SystemSettings(smoke, "d_max", [20.0, 30.0])
    s.__dict__["summary"] = {v: {"llm_crdt": {"mean": 0.25}, "dt": {"mean": 0.1}} for v in s.values}
    caption = p04.gains_table(s).caption
    assert "which is the mean of the paired gain" in caption   # D_max's claim is over the benchmarks (review 9)
    assert "against the gain over the strongest other method" in caption
    assert "differs where the seeds do" not in caption and "each seed's own gain" not in caption


# -- item 3: the per-seed figures are each seed's own gain ------------------------------------------------
def test_the_per_seed_figures_are_each_seeds_own_gain_and_never_below_minus_100():
    """At H = 60 m seed 0's difference in % of BC's two-seed mean was −110.9 %: below the floor the book
    says no gain crosses. Each seed's own gain is −71.9 %."""
    crdt, bc = mean_ci([0.0766, 0.30]), mean_ci([0.2724, 0.0796])
    g = rules.seed_gain(crdt, bc)
    assert min(g["values"]) < rules.GAIN_FLOOR                 # the paired gain's own terms can cross it
    words = rules.seeds_words(g, crdt, bc)
    assert words.startswith(f"; {rules.PER_SEED}: −71.9 %") and "−110.9" not in words
    assert "own gain" in rules.rules_rows()["which interval decides"]["meaning"]


# -- item 4: the dataset premise and the one clear result -------------------------------------------------
def test_page_05_says_the_premise_on_average_and_each_variants_paired_shift():
    from uavdc_core.report.study_pages import premise_words, shift_words
    returns = {"sac": {"0": 0.234, "1": 0.131}, "td3": {"0": 0.186, "1": 0.200}}
    assert "the TD3 datasets are the stronger on average" in premise_words(returns)
    q = {"sac": {"dt": mean_ci([0.05, 0.13]), "llm_dt": mean_ci([0.2, 0.3]), "llm_crdt": mean_ci([0.2, 0.3])},
         "td3": {"dt": mean_ci([0.171, 0.253]), "llm_dt": mean_ci([0.25, 0.15]), "llm_crdt": mean_ci([0.25, 0.15])}}
    words = shift_words(q, returns)
    assert "DT +0.122 ± 0.013 (per seed +0.121, +0.123), above" in words
    assert "DT's rise holds on seed 0 too, where the TD3 dataset is the weaker" in words
    assert "LLM-DT's rise" not in words


# -- item 5: the quality claim, paired across the datasets; overlap never shows equality --------------------
def _quality_pages(tmp_path, monkeypatch, fam_sac, fam_td3):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    sections = {"system": {"n_devices": 20}, "studies": {"overrides": {}}, "dt": {"steps": 20}}
    save_results("05_dataset_quality", "syn", {
        "profile_sections": sections, "quality": {"sac": fam_sac, "td3": fam_td3}, "quantity": {"1.0": fam_sac},
        "fractions": [1.0], "dataset_returns": {"sac": {"0": 0.2, "1": 0.1}, "td3": {"0": 0.1, "1": 0.15}},   # weaker on average
        "budget_check": {m: {"at_plateau": True} for m in fam_sac}})
    return next(r for r in claims_table("syn", cost=lambda p: (1, 1.0)) if r.claim.startswith("LLM-CRDT on TD3 data"))


def test_the_quality_claim_is_paired_across_the_datasets(tmp_path, monkeypatch):
    sac = {"llm_crdt": mean_ci([1.0, 2.0]), "llm_dt": mean_ci([0.5, 1.5]), "dt": mean_ci([0.2, 1.2])}
    row = _quality_pages(tmp_path, monkeypatch, sac, {**sac, "llm_crdt": mean_ci([1.001, 2.001])})
    assert row.verdict == "held", row                      # each seed +0.001: within 5 % of LLM-CRDT(SAC)'s mean
    assert row.ours.startswith("LLM-CRDT(TD3) − LLM-CRDT(SAC) paired +0.001 ± 0.000 MB/J")
    assert "LLM-CRDT(TD3) − DT(SAC) paired +0.801" in row.ours and "; the TD3 dataset is the weaker on 1 of the 2 seeds (0) only: the paper's premise holds on that seed alone" in row.ours
    # intervals that overlap (no per-seed values) no longer show that LLM-CRDT matches itself (review 5)
    one = {m: {"mean": s["mean"], "ci95": 0.3} for m, s in sac.items()}
    row = _quality_pages(tmp_path, monkeypatch, one, {**one, "llm_crdt": {"mean": 1.6, "ci95": 0.3}})
    assert row.verdict != "held" and "no per-seed values" in row.note


def test_the_paired_table_holds_the_quality_claims_differences_across_the_datasets(smoke):
    from uavdc_core.report import study_pages as p05
    d = p05.DatasetStudy(smoke, [1.0])
    fam = {"llm_crdt": mean_ci([0.2, 0.3]), "llm_dt": mean_ci([0.1, 0.2]), "dt": mean_ci([0.0, 0.1])}
    d.__dict__["q"] = {"sac": fam, "td3": fam}
    d.__dict__["paired"] = {"quality": {}, "quantity": {}}
    table = p05.paired_table(d)
    assert table.rows[p05.CROSS_ROW]["LLM-CRDT − DT (MB/J)"] == "0.200 ± 0.000"
    assert table.rows[p05.CROSS_ROW]["LLM-DT − DT (MB/J)"] == "–"


# -- item 6: a paired interval within the margin is said as the claims page says it ---------------------
def test_an_effect_within_the_margin_reads_no_effect_beyond_5_percent():
    d = mean_ci([0.00013, -0.00002])
    words = rules.effect_words(d, 0.249, "LLM-DT", "the critic")
    assert "within ±5 % of LLM-DT's mean (±0.0125 MB/J): no effect of the critic beyond 5 %" in words
    assert "contains zero" not in words
    assert "neither an effect of the critic nor its absence" in rules.effect_words(mean_ci([0.1, -0.1]), 0.249,
                                                                                     "LLM-DT", "the critic")
    source = inspect.getsource(__import__("uavdc_core.report.offline_comparison", fromlist=["x"]).critic_effect_text)
    assert "effect_words" in source and "no effect of the critic is shown" not in source


def test_the_critic_row_says_no_effect_beyond_5_percent_even_when_not_judged(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    methods = {m: mean_ci([0.2, 0.3]) for m in ("td3", "sac", "td3_bc", "sac_n", "bc", "dt", "llm_dt", "llm_crdt")}
    save_results("03_offline_comparison", "syn", {
        "methods": methods, "behaviour_dataset": mean_ci([0.2, 0.3]), "upper_bound": 2.0,
        "paired": {"llm_crdt-llm_dt": mean_ci([0.00013, -0.00002])},
        "budget_check": {m: {"at_plateau": False} for m in methods},
        "reference": {"planner": mean_ci([0.4, 0.41]), "random": mean_ci([0.1, 0.2])}})
    row = next(r for r in claims_table("syn", cost=lambda p: (1, 1.0)) if r.claim.startswith("Critic regularisation"))
    assert "no effect of the critic beyond 5 %" in row.ours
    # the interval and its outcome, then the seeds, as the dataset-share row gives them (review 14, B14-4)
    assert row.ours.startswith("LLM-CRDT − LLM-DT paired +0.000 ± 0.001 MB/J: within ±5 %, per seed 0.0 %, 0.0 %: "
                               "level on every seed (each seed's own gain inside ±5 %); an interval within ±5 % of LLM-DT's mean")


def test_an_order_of_means_not_shown_by_its_paired_steps_says_so():
    from uavdc_core.report.study_pages import order_words
    fam = {"llm_crdt": {"mean": 0.25006, "ci95": 1.4}, "llm_dt": {"mean": 0.25, "ci95": 1.4},
           "dt": {"mean": 0.09, "ci95": 0.2}}
    paired = {"llm_crdt-llm_dt": {"mean": 0.00006, "ci95": 0.001}, "llm_dt-dt": {"mean": 0.16, "ci95": 1.5}}
    words = order_words({"quality": {"sac": fam}, "paired": {"quality": {"sac": paired}}})
    assert "(the paper's order by the means alone, except LLM-CRDT against LLM-DT, close by the means (less than 5 % apart);" in words
    assert "LLM-CRDT 0.250 ≈ LLM-DT 0.250 > DT 0.090" in words        # a 0.02 % step is level (review 12, B12-1)


# -- item 7: what SAC's and TD3's parameter counts include ---------------------------------------------
def test_the_online_agents_counts_say_they_include_their_target_copies(smoke):
    from uavdc_core.report import behaviour_page
    parts = behaviour_page.online_parts(smoke)
    summary = {a: {"n_trainable": p["trained"] + p["targets"]} for a, p in parts.items()}
    words = behaviour_page.params_words(smoke, summary)
    assert parts["td3"]["targets"] == parts["td3"]["trained"] and 0 < parts["sac"]["targets"] < parts["sac"]["trained"]
    assert f"TD3 {summary['td3']['n_trainable']:,} = {parts['td3']['trained']:,} trained" in words
    assert f"+ {parts['td3']['targets']:,} in frozen target copies" in words and "the record counts otherwise" not in words
    assert "their frozen target copies included, which no gradient trains" in words
    summary["sac"]["n_trainable"] += 1
    assert "the record counts otherwise" in behaviour_page.params_words(smoke, summary)


# -- item 8: the reproducibility page says what the up-front pool did ------------------------------------
def test_the_reproducibility_page_says_who_computed_the_new_entries():
    from uavdc_core.report.reproducibility import BuildStats, _summary
    build = {"profile": "smoke", "commit": "abc", "machine": {"cpu_family": "AVX2", "dt_precision": "fp32"},
             "pages": [{"wall_s": 10.0}]}
    one = " ".join(_summary(build, BuildStats(built=415, reused=0, train_s=0.1, pages_s=900.0, workers=1)))
    assert "each page computed the jobs it found missing as it ran (this build's 415 new cache entries)" in one
    assert "mostly reading the cache" not in one and "read what it computed" not in one
    two = " ".join(_summary(build, BuildStats(built=415, reused=0, train_s=800.0, pages_s=90.0, workers=2)))
    assert "one pool of 2 worker processes: 800 s" in two


# -- item 9: the landing page's wall time does not hang on how the build was launched ----------------------
def test_the_landing_pages_cost_uses_the_machines_pool_and_counts_workers_right(monkeypatch):
    from uavdc_core.report import book
    monkeypatch.setattr(book, "profile_cost", lambda profile, workers: (153, 34.5, 3600.0 * 34.5 / workers))
    monkeypatch.setattr(book.os, "cpu_count", lambda: 2)
    root = ROOT
    facts = book.intro_facts("smoke", book.load_pages(root / "book" / "pages.yml"))
    assert "on 2 workers (a plain build's pool: one worker per core, at most 4; this machine has 2 cores)" in facts["cpu_cost"]
    facts = book.intro_facts("smoke", book.load_pages(root / "book" / "pages.yml"), workers=1)
    assert "on 1 worker (" in facts["cpu_cost"] and "1 workers" not in facts["cpu_cost"]


# -- item 10: a closing sentence does not say the rows read intervals they do not ------------------------
def test_the_height_and_context_remarks_say_they_read_the_means():
    from uavdc_core.report.backbone_pages import context_found
    from uavdc_core.report.found_pages import height_shapes
    ref = {v: {"planner": mean_ci([m - 0.05, m + 0.05])} for v, m in (("60", 0.405), ("100", 0.41), ("150", 0.398))}
    res = {"methods": {"llm_crdt": {v: {"mean": m} for v, m in (("60", 0.2), ("100", 0.25), ("150", 0.3))}},
           "reference": ref}
    words = height_shapes(res)
    assert "reads their intervals" not in words and words.startswith("By the means (LLM-CRDT's also seed by seed)")
    # review 8: steps of +1.2 % and −2.9 % lie inside the ±5 % margin, so the planner is level, not turning
    assert "the planner is level from H = 60 m to H = 150 m (each step within ±5 %" in words
    assert "the planner's is not judged" in words
    r08 = {"smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in
                       ((1, 3, [0.15, 0.19]), (1, 5, [0.143, 0.363]), (2, 3, [0.2, 0.26]), (2, 5, [0.22, 0.33]))]}
    words = context_found(r08)
    assert "the rows above read the intervals" not in words
    assert "K = 5 − K = 3 paired +0.083 ± 1." in words and "per seed −0.007, +0.173; above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: −4.7 %)" in words


# -- item 11: the context and backbone rows pair by seed ------------------------------------------------
def test_the_context_and_backbone_rows_give_their_paired_differences(tmp_path, monkeypatch):
    from uavdc_core.report.claims import claims_table
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    grid = ((1, 3, [0.15, 0.19]), (1, 5, [0.143, 0.363]), (2, 3, [0.2, 0.26]), (2, 5, [0.214, 0.339]))
    save_results("08_context_and_backbone", "syn", {
        "context_lens": [3, 5], "layers": [1, 2], "backbones": {}, "used": [], "efficiency": {},
        "smollm2": [{"layers": n, "context_len": k, **mean_ci(v)} for n, k, v in grid],
        "profile_sections": {"system": {}, "studies": {"overrides": {"dt.steps": 5}}}})
    rows = {r.claim: r for r in claims_table("syn", cost=lambda p: (1, 1.0))}
    assert "1 layer: K = 3 0.170 ± 0.254 → K = 5 0.253 ± 1.398 MB/J, K = 5 − K = 3 paired +0.083" in \
        rows["Longer contexts help, saturating near K = 20"].ours
    assert "2 layers − 1 layer paired +0.024 ± 0." in rows["Larger backbones help"].ours
    assert "per seed +0.071 (+49.7 %), −0.024 (−6.6 %)" in rows["Larger backbones help"].ours


# -- item 12: no progress bar in a page -------------------------------------------------------------
def test_a_pages_kernel_draws_no_progress_bar(capsys):
    from tqdm.auto import tqdm

    from uavdc_core.report import pages
    pages.quiet_progress_bars()
    with tqdm(total=5, desc="collect", disable=False) as bar:
        bar.update()
    captured = capsys.readouterr()
    assert "collect" not in captured.err + captured.out


# -- items 13 and 14: a caption names a point as the text does ----------------------------------------
def test_a_cut_bars_point_is_named_as_the_text_names_it():
    import matplotlib.pyplot as plt

    from uavdc_core.report.panel_scale import cap_error_bars, cut_words
    from uavdc_core.report.plotting import SWEEP_AXIS
    for sweep, x, name in (("d_max", [20, 30], "$D_{\\max}$ = 30 MB"), ("omega_max", [0.8, 1.0], "$\\omega_{\\max}$ = 1.0 rad")):
        fig, ax = plt.subplots()
        ax.errorbar(x, [0.1, 0.1], yerr=[[0.0, 0.0], [0.01, 5.0]], label="SAC")
        ax.set_xlabel(SWEEP_AXIS[sweep])
        ax.set_ylabel("energy efficiency (Mbit/J)")
        fig.canvas.draw()
        words = cut_words(cap_error_bars(ax))
        plt.close(fig)
        assert f"SAC, {name}:" in words and "Mbit" not in words, words


def test_the_lora_rows_name_every_setting_with_its_name():
    from uavdc_core.report import grids
    from uavdc_core.report.backbone_pages import rank_words
    from uavdc_core.report.claims import CLAIMS
    lora = next(c for c in CLAIMS if c.fn.__name__ == "lora")
    assert lora.paper.startswith("r = 0: 1.17, r = 16: 2.30, full fine-tuning: 1.78 MB/J")
    assert "(r = 0, r = 4, full fine-tuning)" in grids.lora({"lora_ranks": [0, 4, "full"]})
    assert [rank_words(r) for r in (0, "full")] == ["r = 0", "full fine-tuning"]
    e = {"0": mean_ci([0.3, 0.28]), "4": mean_ci([0.2, 0.22]), "full": mean_ci([0.1, 0.05])}
    assert rules.below_on_every_seed(e, ["4", "full"], "0") == \
        "r = 4 and full fine-tuning lie below r = 0 on every seed (2 of 2)"   # item 17, review 6 item 20
    e["4"] = mean_ci([0.2, 0.27])   # seed 1 at −3.6 %: level, within the ±5 % margin, so it counts for neither side
    assert rules.below_on_every_seed(e, ["4", "full"], "0") == "full fine-tuning lies below r = 0 on every seed (2 of 2)"


# -- item 15: the claims rows say the system and the shared models once -----------------------------------
def test_the_claims_rows_use_one_name_for_the_azimuth_sweep():
    from uavdc_core.report.claim_words import sweep_words
    from uavdc_core.report.claims import CLAIMS
    assert not [c.text for c in CLAIMS if "coverage-angle" in c.paper + c.text]
    res = SimpleNamespace(profile_sections={"system": {"n_devices": 20, "d_max": 20.0}},
                          methods={"llm_crdt": {"20.0": {}, "30.0": {}}})
    gains = {"20.0": ({"mean": -7.6}, 0), "30.0": ({"mean": -8.2}, 0)}
    words = sweep_words(res, "d_max", gains)
    assert "D_max = 20 MB is the main comparison's point" in words and "whose models every sweep shares" not in words


# -- item 18: the height row says it narrows the paper's claim ------------------------------------------
def test_the_height_row_says_it_judges_llm_crdt_alone_and_gives_every_methods_shape():
    methods = {"td3": {"60": {"mean": 0.12}, "100": {"mean": 0.092}, "150": {"mean": 0.109}},
               "sac": {"60": {"mean": 0.2}, "100": {"mean": 0.3}, "150": {"mean": 0.25}},
               "dt": {"60": {"mean": 0.1}, "100": {"mean": 0.2}, "150": {"mean": 0.3}}}
    assert rules.shapes_words(methods, str.upper) == "rises then falls: SAC; falls then rises: TD3; rises throughout: DT"
    assert rules.shape_kind([1, 2, 1, 2]) == "moves both ways"
    from uavdc_core.report import claims
    assert "curve alone, where the paper says all methods" in inspect.getsource(claims.height)


# -- item 19: the random-policy note is two-sided ------------------------------------------------------
def test_the_random_policy_note_is_said_both_ways():
    from uavdc_core.report.audit import context_rows
    from uavdc_core.report.results import OfflineComparisonResults
    methods = {m: mean_ci([0.1, 0.3]) for m in ("td3", "sac", "dt", "llm_dt", "llm_crdt")}
    r03 = OfflineComparisonResults.from_dict({"methods": methods, "upper_bound": 0.5, "budget_check": {},
                                              "behaviour_dataset": mean_ci([0.1, 0.3]),
                                              "reference": {"planner": mean_ci([0.4, 0.41]), "random": mean_ci([0.1, 0.2])}})
    row = next(r for r in context_rows(r03) if r.claim == "Learned methods against the random policy")
    assert row.note == "no method is shown to fly better than at random, nor worse"


# -- item 20: what pages 03, 06, 07 and the claims page found beyond their rows ---------------------------
def test_the_closing_sections_say_what_their_pages_measured():
    from uavdc_core.report.found_pages import lora_found, offline_found, scheduler_found
    r03 = {"methods": {"llm_dt": {"mean": 0.249}, "llm_crdt": {"mean": 0.25}, "bc": mean_ci([0.268, 0.190]),
                       "dt": mean_ci([0.106, 0.079])}, "behaviour_dataset": mean_ci([0.234, 0.131]),
           "paired": {"llm_crdt-llm_dt": mean_ci([0.00013, -0.00002])},
           "q_guided": {"minus_algorithm_3": mean_ci([-0.00003, -0.000006])},
           "above_own_dataset": {"bc": mean_ci([0.034, 0.059]), "dt": mean_ci([-0.1, 0.05])}}
    words = offline_found(r03)
    assert "no effect of Q-guided inference beyond 5 %" in words and "the critic" not in words   # its row says it
    assert "BC lies above its own seed's dataset's return on every seed (2 of 2)" in words and "DT lies" not in words
    r06 = {"rb_contention": {"n_rbs": 10}, "rb_contention_llm_crdt": {"max_covered": 3, "share_contended": 0.0}}
    assert "a slot covers at most 3 devices that still hold data, against M = 10 RBs" in scheduler_found(r06)
    r07 = {"efficiency": {"0": {"mean": 0.294}, "4": {"mean": 0.275}}, "gpt2_increments_match_paper": True,
           "gpt2_counts": {"0": {"total": 126251525}, "full": {"total": 126251525}}}
    assert "r = 0 is the highest" in lora_found(r07) and "212,066,996 more than its own r = 0 row" in lora_found(r07)
    from uavdc_core.report.found_pages import CLAIMS_PAGE, page_found
    rows = [{"claim": "Ceiling audit: LLM-CRDT, r = 32", "verdict": "measured", "page": "01_system_model",
             "above_ceiling": "a single episode"}, {"claim": "A", "verdict": "held", "page": "03_offline_comparison"}]
    from uavdc_core.report.audit import SINGLE_EPISODE
    rows[0]["above_ceiling"] = SINGLE_EPISODE
    text = page_found(CLAIMS_PAGE, "smoke", {"rows": rows}, forest=[])
    assert "1 of the efficiencies the paper reports lies above the efficiency ceiling of all but" in text
    assert "LLM-CRDT, r = 32" in text and "out of reach" not in text


# -- item 21: every axis of pages 02 and 03 has its unit ---------------------------------------------------
def test_the_q_and_entropy_axes_carry_their_units():
    from uavdc_core.report import offline_comparison
    assert "mean Q of predicted actions ({MB}/J)" in inspect.getsource(offline_comparison.critics_figure)
    cells = "".join("".join(c["source"]) for c in json.loads((ROOT / "notebooks" / "02_behaviour_policies.ipynb")
                                                             .read_text())["cells"] if c["cell_type"] == "code")
    assert '"policy entropy (nats)"' in cells and "min-ensemble Q of the policy's action (reward scale x {MB}/J)" in cells

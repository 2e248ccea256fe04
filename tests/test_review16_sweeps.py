"""Review 16's findings on the sweep pages: the closing gives the paired gain over DT beside the seeds' count and says
"the gain over DT is LLM-DT's" only where that gain is shown (B16-1); a point level on every seed gives its undecided
interval, never "the critic changing nothing" (B16-2); the point that is the main comparison's says so in its tables'
captions, and the overview no longer says every point has its own agents and data (B16-6)."""
import json
from pathlib import Path

import pytest

from uavdc_core.pipeline import studies
from uavdc_core.profiles import load_profile
from uavdc_core.report import backbone_pages, pages, rules, study_pages
from uavdc_core.sim.evaluation import mean_ci

ROOT = Path(__file__).resolve().parents[1]


def _s(values: list[float]) -> dict:
    return {**mean_ci(values), "values": values}


def _devices(dt_20: list[float], dt_10: tuple = (0.0378, 0.2364)) -> dict:
    """A device sweep as page 04 records it at smoke (rounded): LLM-CRDT level with LLM-DT at both points and DT below
    on every seed; ``dt_10``, ``dt_20``: DT at each point (at smoke's, a paired gain over DT undecided at both)."""
    llm = {"10": _s([0.1372, 0.3150]), "20": _s([0.1406, 0.3583])}
    crdt = {"10": _s([0.1374, 0.3154]), "20": _s([0.1407, 0.3583])}
    return {"sweep": "n_devices", "methods": {"dt": {"10": _s(list(dt_10)), "20": _s(dt_20)},
                                              "llm_dt": llm, "llm_crdt": crdt}}


def _paired(res: dict, a: str, v: str) -> str:
    m = res["methods"]
    return pages.fmt_ci(rules.paired_difference(m[a][v], m["dt"][v]), sign=True)


# -- B16-1: the paired gain over DT beside the count, and "LLM-DT's" only where that gain is shown ---------------
def test_the_sweep_closing_gives_the_paired_gain_over_dt_beside_the_seeds_count():
    res = _devices([0.1057, 0.0788])   # DT at N = 20 far from LLM-DT on one seed only: undecided there too
    words = study_pages.over_dt_words(res)
    assert "LLM-DT lies above DT on every seed at every point (4 of 4)" in words
    assert "(4 of 4) (the paper:" not in words          # the paper's claim no longer stands beside the count
    assert (f"LLM-DT − DT at N = 10 {_paired(res, 'llm_dt', '10')}: undecided, at N = 20 "
            f"{_paired(res, 'llm_dt', '20')}: undecided") in words
    assert f"LLM-CRDT − DT (MB/J) at N = 10 {_paired(res, 'llm_crdt', '10')}: undecided" in words
    assert "so by the paired intervals the paper's “LLM-DT achieves noticeable improvements over DT” is shown at no " \
           "point of this sweep" in words
    # the critic's share is within the margin, but the gain it is a share of is not shown: no "LLM-DT's"
    assert "lies within ±5 % of LLM-DT's mean at every point" in words
    # the claims rows' sentence, one function (gain_over_dt.whose_gain_words)
    assert "but that gain is not shown at 2 of 2 points (LLM-CRDT − DT, paired by seed: undecided at N = 10 and " \
           "N = 20)" in words
    assert "so LLM-CRDT's gain over DT is LLM-DT's" not in words


def test_the_gain_over_dt_is_llm_dts_only_at_the_points_where_it_is_shown():
    shown = _devices([0.0406, 0.2583])   # DT at N = 20 0.1 MB/J below LLM-DT on each seed: the gain over DT is above
    words = study_pages.over_dt_words(shown)
    assert f"at N = 20 {_paired(shown, 'llm_dt', '20')}: above" in words
    assert "is shown at N = 20 only" in words
    assert "so a gain of LLM-CRDT over DT would be LLM-DT's (pre-trained weights, frozen and adapted with LoRA), not " \
           "the critic's; it is shown at N = 20 only, not at 1 of 2 points (LLM-CRDT − DT, paired by seed: undecided " \
           "at N = 10)" in words
    words = study_pages.over_dt_words(_devices([0.0406, 0.2583], (0.0372, 0.2150)))   # and so at N = 10
    assert "is shown at every point" in words
    assert "so LLM-CRDT's gain over DT is LLM-DT's (pre-trained weights, frozen and adapted with LoRA), not the " \
           "critic's" in words


# -- B16-2: every seed level, though the interval is undecided ------------------------------------------------
def test_a_point_level_on_every_seed_gives_its_undecided_interval_not_the_critic_changing_nothing():
    # page 04 (azimuth) at ω_max = 0.8 rad, rounded: −4.2 % and −0.0 %, the interval ±0.034 MB/J
    m = {"llm_crdt": {"0.8": _s([0.1224, 0.0691]), "1.0": _s([0.1408, 0.3583])},
         "llm_dt": {"0.8": _s([0.1278, 0.0691]), "1.0": _s([0.1406, 0.3583])},
         "dt": {"0.8": _s([0.0997, 0.0401]), "1.0": _s([0.1057, 0.0788])}}
    text = study_pages.over_dt_words({"sweep": "omega_max", "methods": m})
    d, ref = rules.paired_difference(m["llm_crdt"]["0.8"], m["llm_dt"]["0.8"]), m["llm_dt"]["0.8"]["mean"]
    assert "changing nothing" not in text
    a, b = m["llm_crdt"]["0.8"], m["llm_dt"]["0.8"]
    own = ", ".join(map(rules.signed, rules.own_gains(a, b)))
    assert (f"at ω_max = 0.8 rad {own}: {rules.sides_words(a, b)}, though "
            f"paired by seed undecided ({pages.fmt_ci(d, digits=4, sign=True)} MB/J, against ±5 % of LLM-DT's mean, "
            f"±{0.05 * ref:.4f} MB/J)") in text
    assert pages.fmt_ci(d, digits=4, sign=True).startswith("−0.0027 ± 0.03")


# -- B16-6: the main comparison's point says it is the same models ----------------------------------------------
def _settings(prof, sweep: str, values: list):
    s = study_pages.SystemSettings(prof, sweep, values)
    methods = studies.study_config(prof).sweep_methods
    s.__dict__["summary"] = {v: {m: {"mean": 0.1} for m in methods} for v in values}
    s.__dict__["refs"] = {v: {"planner": {"mean": 0.3}, "upper_bound": {"mean": 0.4}} for v in values}
    b = {"half": 0.1, "full": 0.11, "change": 0.01, "change_ci95": 0.1, "margin": 0.005, "per_seed_change": [0.0, 0.02],
         "status": "undetermined"}
    s.__dict__["check"] = {"points": {s.check_label(v): {"dt": b} for v in values},
                           "methods": {"dt": {"at_plateau": False, "not_at_plateau": [s.check_label(values[0])]}}}
    return s


@pytest.mark.parametrize("sweep", studies.SWEEPS)
def test_the_sweep_tables_say_which_point_is_the_main_comparisons_models(sweep):
    prof = load_profile("smoke")
    values = list(getattr(studies.study_config(prof), sweep))
    s = _settings(prof, sweep, values)
    main = backbone_pages.main_point(prof, studies.sweep_points(prof, sweep, values), "sweeps")
    assert main is not None
    head = f"At {s.point(main)} this sweep's point is the main comparison's: its jobs are the main comparison's own, " \
           "shared by their keys seed by seed"
    caption = study_pages.means_table(s, "a").caption   # said whole once; the later tables point there (B24-5)
    assert head in caption and "so its means repeat the main comparison's ({numref}`tbl-p03-methods`): the same " \
                               "models under two labels." in caption
    short = f", the same models, as {{numref}}`tbl-p04-{sweep}-a` says."
    assert f"At {s.point(main)} its means repeat the main comparison's ({{numref}}`tbl-p03-methods`){short}" in \
        study_pages.means_table(s, "b").caption
    assert (f"At {s.point(main)} its rows repeat the main comparison's budget check ({{numref}}`tbl-p03-budget`) row "
            f"for row{short}") in study_pages.sweep_budget_table(s).caption
    assert s.main == main     # the shared helper's point, found by the job keys
    # a sweep without the main comparison's value says nothing of the kind
    other = _settings(prof, sweep, [v for v in values if v != main])
    assert "main comparison's" not in study_pages.means_table(other, "a").caption
    assert "main comparison's" not in study_pages.sweep_budget_table(other).caption and other.main is None


def test_a_point_whose_other_methods_part_from_the_main_comparison_says_nothing():
    # one baseline's budget overridden for the studies alone: LLM-CRDT's keys still agree, BC's do not
    prof = load_profile("smoke", {"studies.overrides": {"baselines.bc.steps": 7}})
    assert backbone_pages.main_point(prof, studies.sweep_points(prof, "n_devices", [10, 20]), "sweeps") == 20
    s = _settings(prof, "n_devices", [10, 20])
    assert "main comparison's" not in study_pages.means_table(s, "b").caption and s.main is None


def test_the_overview_says_a_point_equal_to_the_main_comparisons_is_its_job():
    nb = json.loads((ROOT / "notebooks/04_system_settings.ipynb").read_text())
    overview = "".join(nb["cells"][0]["source"])
    assert "Every point is an independent, pure job" not in overview
    assert "is the main comparison's job,\nshared by its key" in overview
    assert "the same models under two labels" in overview

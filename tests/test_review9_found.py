"""Review 9's findings on the closing sections ("What this page found") and page 03's static prose: the
test of "stitching" counted by the one per-seed rule and set against the data's collector (B9-1), a seed
below named as such (B9-5), the critic-greedy probe read seed by seed (B9-4), and no build setting stated
as fact in page 03's markdown (B9-9, class 4)."""
from __future__ import annotations

import json
from pathlib import Path

from uavdc_core.sim.evaluation import mean_ci

ROOT = Path(__file__).resolve().parents[1]


def _r03(bc: list[float], data: list[float], collector_at: list[float]) -> dict:
    """Page 03's results as the stitching words read them: BC and DT, the SAC datasets' returns, and the SAC
    curve, whose step-400 points are the collecting checkpoint's score on the evaluation episodes."""
    methods = {"bc": mean_ci(bc), "dt": mean_ci([0.106, 0.079]), "sac": mean_ci([0.319, 0.221])}
    diff = lambda m: mean_ci([a - b for a, b in zip(methods[m]["values"], data)])  # noqa: E731
    return {"methods": methods, "behaviour_dataset": mean_ci(data), "above_own_dataset": {m: diff(m) for m in ("bc", "dt")},
            "curves": {"sac": [{"steps": [0, 400, 600], "returns": [0.29, c, v]}
                               for c, v in zip(collector_at, methods["sac"]["values"])]},
            "profile_sections": {"evaluation": {"episodes": 2}}}


def _r02(collector: list[float], steps: int = 400) -> dict:
    per = [{"seed": s, "steps": steps, "of_steps": 600, "validation": 0.3, "validation_episodes": 5, "efficiency": v,
            "keep_best": True} for s, v in enumerate(collector)]
    return {"datasets": {"SAC": {"collection mode": "sample"}},
            "collecting": {"sac": {"per_seed": per, **mean_ci(collector)}}}


def test_stitching_is_counted_by_the_margin_and_set_against_the_datas_collector():
    from uavdc_core.report.found_pages import offline_found
    r03, r02 = _r03([0.268, 0.190], [0.234, 0.131], [0.3214, 0.3242]), _r02([0.3214, 0.3242])
    words = offline_found(r03, r02)
    assert "BC lies above its own seed's dataset's return on every seed (2 of 2)" in words
    # the confound, computed from page 02's collection mode, and BC as its measure
    assert "flown on the datasets' own episodes and with actions sampled from the collecting checkpoint's policy" in words
    assert "BC, which imitates its data and cannot stitch, shows how far that alone lifts a model" in words
    assert "The SAC agent's own last checkpoint lies above them on every seed too." in words
    # the comparison that keeps the policy and the episodes fixed
    assert ("Against the checkpoint that collected each seed's data (best on 5 validation episodes of its seed: steps "
            "400, 400 of 600; 0.323 MB/J), flown as the models are, with its mean action on the same 2 evaluation "
            "episodes: DT lies below it on every seed (2 of 2), and paired by seed below (DT −0.230 ± 0.189 MB/J); BC lies "
            "below it on every seed (2 of 2), but paired by seed undecided (BC −0.094 ± 0.513 MB/J).") in words
    # a seed 3 % above its data is level by the ±5 % rule, not "above" (a raw sign counted it)
    level = offline_found(_r03([0.241, 0.190], [0.234, 0.131], [0.3214, 0.3242]), r02)
    assert "BC lies above" not in level and "Against the checkpoint that collected" in level


def test_stitching_is_not_compared_with_a_collector_scored_on_other_episodes():
    from uavdc_core.report.found_pages import offline_found
    r03 = _r03([0.268, 0.190], [0.234, 0.131], [0.3214, 0.3242])
    # page 02's collector scores differ from page 03's curve at that step: not the same episodes
    words = offline_found(r03, _r02([0.30, 0.31]))
    assert "Against the checkpoint that collected" not in words
    assert "so the models are not set against it here" in words
    assert "Against the checkpoint that collected" not in offline_found(r03, _r02([0.3214, 0.3242], steps=200))
    assert "not set against it" not in offline_found(r03, None)   # no page 02: nothing to say of a collector


def test_a_seed_below_is_said_as_a_disagreement():
    from uavdc_core.report.found_pages import behaviour_found, rank_steps, seeds_above_words
    assert seeds_above_words({"0": 0.30, "1": 0.30}, {"0": 0.20, "1": 0.36}) == \
        "the seeds disagree (seed 0 above, seed 1 below)"
    e = {"4": mean_ci([0.25, 0.3004]), "16": mean_ci([0.14, 0.3583])}
    assert "r = 4 against r = 16: the seeds disagree (seed 0 above, seed 1 below)" in rank_steps(e, {})
    r02 = {"methods": {"sac": mean_ci([0.319, 0.221]), "td3": mean_ci([0.146, 0.038])},
           "seed_datasets": {"sac": {"0": {"mean return (MB/J)": 0.234}, "1": {"mean return (MB/J)": 0.131}},
                             "td3": {"0": {"mean return (MB/J)": 0.186}, "1": {"mean return (MB/J)": 0.200}}}}
    words = behaviour_found(r02)
    assert "SAC 0.131, TD3 0.200: SAC against TD3: the seeds disagree (seed 0 above, seed 1 below)." in words
    assert "on 1 of the 2 seeds (0)" not in words


def test_the_probes_closing_reads_its_seeds():
    from uavdc_core.report.found_pages import greedy_found
    words = greedy_found(_greedy(), None)
    # review 15, B15-14: the seeds are read beside §3.7's table, which the closing names; it gives their conclusion
    assert "{numref}`tbl-p03-greedy`" in words and "σ = 0.05 +2.1 %, −16.9 %" not in words
    assert "the seeds show it failing there" not in words   # §3.7's sentence is not said again (B16-10)
    assert "but the seeds show it failing on 1 of 2 seeds at every spread ({numref}`tbl-p03-greedy`)" in words   # B20-2


def _greedy() -> dict:
    """Page 03's critic-greedy probe at the smoke build (review 9's numbers)."""
    per = {"0": {"behaviour": {"0.0": 0.3209, "0.05": 0.3277, "0.1": 0.3292, "0.3": 0.2628, "uniform": 0.1129},
                 "dt": {"0.0": 0.1375, "0.05": 0.2089, "0.1": 0.2774, "0.3": 0.3213, "uniform": 0.1129}},
           "1": {"behaviour": {"0.0": 0.3128, "0.05": 0.2598, "0.1": 0.2809, "0.3": 0.3040, "uniform": 0.0994},
                 "dt": {"0.0": 0.3504, "0.05": 0.3450, "0.1": 0.3354, "0.3": 0.2673, "uniform": 0.0994}}}
    minus = {b: {sp: mean_ci([per[s][b][sp] - per[s][b]["0.0"] for s in per]) for sp in ("0.05", "0.1", "0.3", "uniform")}
             for b in ("behaviour", "dt")}
    return {"per_seed": per, "spreads": ["0.0", "0.05", "0.1", "0.3", "uniform"], "minus_base": minus}


def _markdown(name: str) -> str:
    nb = json.loads((ROOT / "notebooks" / name).read_text())
    return "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")


def test_page_03s_prose_names_the_stitching_confound_and_states_no_build_setting():
    text = _markdown("03_offline_comparison.ipynb")
    assert "BC, which\nimitates its data and cannot stitch" in text and "sampled from the collecting policy" in text
    for static in ("they run in bf16", "while the backbone stays bf16", "with the normalised\n$\\lambda$ the DT's loss"):
        assert static not in text

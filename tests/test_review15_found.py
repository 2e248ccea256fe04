"""Reader review 15 of the smoke book: the closings' mends B15-1, B15-10 and B15-14, each on synthetic results
built to break it. The numbers echo the smoke book's, where the review found them."""
from __future__ import annotations

from types import SimpleNamespace

from uavdc_core.pipeline.experiments import LABELS
from uavdc_core.report.pages import fmt_ci
from uavdc_core.report.rules import outcome, paired_difference
from uavdc_core.report.verdicts import CEILING_PREFIX
from uavdc_core.sim.evaluation import mean_ci

SAC_START = [0.2933, 0.3203]
"""The untrained SAC agent, step 0 of each seed's learning curve (the smoke book's 0.307 MB/J)."""
SMOKE = {"td3": [0.1461, 0.0383], "td3_bc": [0.2568, 0.0663], "sac_n": [0.2602, 0.2321], "bc": [0.2678, 0.1899],
         "dt": [0.1057, 0.0788]}
"""The smoke book's methods that lie below the untrained actor on both seeds, each interval undecided."""


def _curves(start: list[float]) -> dict[str, list[dict]]:
    return {"sac": [{"steps": [0, 200, 400], "returns": [v, v, 0.3]} for v in start]}


# -- B15-1: "they fly worse than an actor no gradient has touched" only where the paired interval lies below ----
def test_the_untrained_floor_gives_a_count_of_seeds_as_a_count_beside_its_undecided_intervals():
    from uavdc_core.report.found_pages import untrained_reference_words
    methods = {k: mean_ci(v) for k, v in SMOKE.items()}
    words = untrained_reference_words(methods, _curves(SAC_START))
    assert "trained at this budget" not in words   # no interval lies below: nothing is said to fly worse
    assert ("TD3, TD3+BC, SAC-N, BC and DT lie below it on every seed (2 of 2, each beyond ±5 %), but paired by seed "
            "undecided (TD3 ") in words
    for k, v in methods.items():   # each with its paired interval against the untrained actor's per-seed scores
        assert f"{LABELS[k]} {fmt_ci(paired_difference(v, mean_ci(SAC_START)), sign=True)}" in words
    assert "SAC-N −0.061 ± 0.350" in words   # the review's number
    assert words.endswith("MB/J): that they fly worse than an actor no gradient has touched is not shown.")


def test_the_untrained_floor_says_worse_only_of_a_method_whose_interval_lies_below_as_the_claims_row_reads_it():
    from uavdc_core.report import audit
    from uavdc_core.report.found_pages import untrained_reference_words
    start = [0.29, 0.32, 0.31]
    methods = {"dt": mean_ci([0.15, 0.17, 0.16]),       # paired −0.147 ± 0.014: below
               "bc": mean_ci([0.10, 0.30, 0.29]),       # below on every seed, paired undecided
               "sac": mean_ci([0.30, 0.33, 0.32])}     # level on every seed
    words = untrained_reference_words(methods, _curves(start))
    d = paired_difference(methods["dt"], mean_ci(start))
    assert (f"DT lies below it paired by seed (DT {fmt_ci(d, sign=True)} MB/J): trained at this budget, it flies worse "
            "than an actor no gradient has touched; BC lies below it on every seed (3 of 3, each beyond ±5 %), but "
            "paired by seed undecided (BC ") in words
    assert "SAC" not in words.split("above it;")[1]
    # the claims page's row of the untrained agents reads the same comparison alike
    row = audit.untrained_row(SimpleNamespace(methods=methods, reference={"random": mean_ci([0.1, 0.12, 0.11])}),
                              {"curves": _curves(start)})
    assert "paired by training seed: above: none; below: DT; " in row.ours and "undecided: BC" in row.ours
    assert {k: outcome(v, mean_ci(start)) for k, v in methods.items()}["dt"] == -1


# -- B15-10: the claims page's closing gives the landing page's two groups, by one function ----------------------
def _audit_rows() -> list[dict]:
    from uavdc_core.report.audit import MEAN_OF_EPISODES, SINGLE_EPISODE
    row = lambda r, v, above: {"claim": f"{CEILING_PREFIX}LLM-CRDT, LoRA rank r = {r} (Table II)",  # noqa: E731
                               "paper": f"{v} MB/J", "ours": f"{v / 2.381:.1%} of the expected ceiling",
                               "verdict": "measured", "page": "01_system_model", "above_ceiling": above}
    return [row(32, 2.4632, SINGLE_EPISODE), row(24, 2.3945, MEAN_OF_EPISODES), row(16, 2.2975, "")]


def test_the_claims_pages_closing_names_the_efficiency_ruled_out_only_as_a_mean():
    from uavdc_core.report.book import ceiling_finding
    from uavdc_core.report.found_pages import _audit_words
    rows = _audit_rows()
    page, landing = _audit_words(rows), " ".join(ceiling_finding(rows))
    mean = "LLM-CRDT, LoRA rank r = 24 (Table II) lies above the expected ceiling too, but "
    assert mean in page and mean in landing and "ruled out only as a mean over enough episodes" in page
    from uavdc_core.report.found_pages import ceiling_groups_words
    assert ceiling_groups_words(rows) in page and ceiling_groups_words(rows, landing=True) in landing   # one sentence
    assert "r = 16" not in page
    assert _audit_words([r for r in rows if "r = 24" not in r["claim"]]).count("r = 24") == 0


# -- B15-14 (b): the landing page's finding states the reading of the MB once ---------------------------------------
def test_the_landing_finding_states_the_reading_of_the_mb_once():
    from uavdc_core.report.book import ceiling_finding
    text = " ".join(ceiling_finding(_audit_rows()))
    assert text.count("1 MB read as") == 1 and "reads 1 MB as" not in text and "1,000,000 bits" not in text
    assert "(this book's reading)" in text and "is a choice: it sets how fast data can be uploaded, not the ceiling" in text


# -- B15-14 (a): page 03's closing names §3.7's table and gives its conclusion, not its per-seed sentences ----------
def test_page_03s_closing_refers_to_the_probes_table_and_gives_its_conclusion_only():
    from uavdc_core.report.found_pages import greedy_found
    from uavdc_core.report.greedy_seeds import greedy_seed_words, near_conclusion, near_data_words

    from test_review9_found import _greedy
    g = _greedy()
    words = greedy_found(g, 0.0022)
    assert "{numref}`tbl-p03-greedy`" in words and near_conclusion(g) not in words   # §3.7's sentence, named (B16-10)
    assert greedy_seed_words(g) not in words and near_data_words(g) not in words and "Per seed (" not in words
    # where an interval near the data lies below, "the intervals show no failure there" is not said
    g["minus_base"]["behaviour"]["0.05"] = {"mean": -0.05, "ci95": 0.01, "low": -0.06, "high": -0.04, "n": 2}
    words = greedy_found(g, 0.0022)
    assert "among candidates σ = 0.05 around the SAC agent's action (the data's policy), their choice lies below" in words
    assert "shows the ranking failing" not in words and "{numref}`tbl-p03-greedy`" in words

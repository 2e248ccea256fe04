"""Review 9's findings on the curves' shapes (B9-3, known item (c), B9-9's "falls throughout"): each step of
a curve is read by the ±5 % margin by the means and seed by seed (rules.seed_sides), on small records
built from this build's smoke numbers, each made to break the rule it checks."""
from __future__ import annotations

from uavdc_core.report import rules
from uavdc_core.sim.evaluation import mean_ci


def _curve(points: tuple, *seeds: tuple) -> dict:
    """{point: summary} of one method, one tuple of values per training seed."""
    return {v: mean_ci(list(vs)) for v, vs in zip(points, zip(*seeds))}


HEIGHTS = ("60.0", "100.0", "150.0")
CRDT = _curve(HEIGHTS, (0.0766, 0.1408, 0.3383), (0.0693, 0.3583, 0.3354))   # seed 1: −6.4 % on the last step


# -- B9-3: LLM-CRDT's height curve, by the means and seed by seed ---------------------------------------
def test_the_height_shape_says_the_seeds_disagree_where_one_seed_falls_beyond_the_margin():
    means = [CRDT[v]["mean"] for v in HEIGHTS]
    words = rules.shape_words(list(HEIGHTS), means, per=CRDT)
    assert words == ("LLM-CRDT's mean is highest at the greatest height, H = 150 m: it rises throughout by the means; "
                     "the seeds disagree at H = 100 m → H = 150 m (+140.3 %, −6.4 %): seed 0 rises throughout, "
                     "seed 1 rises then falls")
    # seed 1 falling 3 % on that step is level, no disagreement: the seeds' reading then differs from the means' alone
    level = _curve(HEIGHTS, (0.0766, 0.1408, 0.3383), (0.0693, 0.3583, 0.3476))
    assert rules.shape_words(list(HEIGHTS), [level[v]["mean"] for v in HEIGHTS], per=level).endswith(
        "by the means; seed by seed: seed 0 rises throughout, seed 1 rises then stays level")
    agree = _curve(HEIGHTS, (0.0766, 0.1408, 0.3383), (0.0693, 0.3583, 0.40))
    assert rules.shape_words(list(HEIGHTS), [agree[v]["mean"] for v in HEIGHTS], per=agree).endswith(
        "it rises throughout by the means; so does every seed")
    # without per-seed values (the planner's reference curve) the means' words stand alone
    assert rules.shape_words(list(HEIGHTS), means) == \
        "LLM-CRDT's mean is highest at the greatest height, H = 150 m: it rises throughout"


# -- item (c): "for every method" counts a method only where its seeds do not disagree ---------------------
def test_every_methods_shape_names_a_method_whose_seeds_disagree_apart():
    pts = ("10", "20")
    methods = {"td3": _curve(pts, (0.0492, 0.1461), (0.1260, 0.0383)),   # +5.3 % by the means; +197 %, −70 %
               "dt": _curve(pts, (0.0406, 0.1057), (0.0419, 0.0788)),
               "sac": _curve(pts, (0.1006, 0.1030), (0.1011, 0.1040))}   # +2.6 %, +2.9 %: level
    words = rules.shapes_words(methods, str.upper, "n_devices")
    assert "rises: DT;" in words and "stays level: SAC" in words
    assert "the seeds disagree on a step: TD3 (by the means rises; at N = 10 → N = 20 (+197.0 %, −69.6 %): " \
           "seed 0 rises, seed 1 falls)" in words
    assert rules.shape_reading(methods["dt"], "n_devices") == ("rises", "rises")
    assert rules.shape_reading(methods["td3"], "n_devices")[0] == ""   # not counted as rising
    # means-only records (no per-seed values) keep their shape groups
    flat = {"dt": {"60": {"mean": 0.1}, "100": {"mean": 0.2}, "150": {"mean": 0.3}}}
    assert rules.shapes_words(flat, str.upper) == "rises then falls: none; rises throughout: DT"


# -- B9-9: a single step is no "throughout", and a step inside the margin is level ------------------------
def test_a_two_point_sweep_rises_or_falls_and_reads_the_margin():
    assert rules.shape_kind([0.0922, 0.0831]) == "falls"
    assert rules.shape_kind([0.2702, 0.4043]) == "rises"
    assert rules.shape_kind([0.088, 0.092]) == "stays level"                      # +4.5 %
    assert rules.shape_kind([0.1, 0.2, 0.3]) == "rises throughout"
    assert rules.shape_kind([0.1, 0.2, 0.205]) == "rises then stays level"       # +2.5 % is no fall
    assert rules.shape_kind([0.1, 0.2, 0.1, 0.2]) == "moves both ways"
    td3 = _curve(("20.0", "30.0"), (0.1461, 0.1078), (0.0383, 0.0584))          # −26.2 %, +52.5 %
    assert rules.shape_reading(td3, "d_max") == (
        "", "by the means falls; the seeds disagree at D_max = 20 MB → D_max = 30 MB (−26.2 %, +52.5 %): seed 0 falls, seed 1 rises")

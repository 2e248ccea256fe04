"""Review 10's finding B10-5: a method counts under a curve's shape only where every seed shows it; a method
whose seeds merely differ from the means (a level step, no opposite signs) is listed apart with its seeds'
words, never filed under the means' shape. Records from this build's smoke numbers (page 04's height sweep)."""
from __future__ import annotations

from uavdc_core.report import rules, shapes
from uavdc_core.sim.evaluation import mean_ci


def _curve(points: tuple, *seeds: tuple) -> dict:
    """{point: summary} of one method, one tuple of values per training seed."""
    return {v: mean_ci(list(vs)) for v, vs in zip(points, zip(*seeds))}


HEIGHTS = ("60.0", "100.0", "150.0")
TD3 = _curve(HEIGHTS, (0.2016, 0.1461, 0.1527), (0.0383, 0.0383, 0.0645))   # −27.5 %, +4.5 %; +0.1 %, +68.3 %
BC = _curve(HEIGHTS, (0.2724, 0.2678, 0.3992), (0.0806, 0.1899, 0.3355))    # −1.7 %, +49.1 %; rises throughout
SAC = _curve(HEIGHTS, (0.2174, 0.3194, 0.3842), (0.1058, 0.2209, 0.3415))   # rises throughout on both seeds


def test_a_shape_no_seed_shows_is_not_filed_as_the_methods_shape():
    assert rules.shape_kind([TD3[v]["mean"] for v in HEIGHTS]) == "falls then rises"   # by the means
    assert rules.shape_reading(TD3, "height") == (
        "", "by the means falls then rises; seed by seed: seed 0 falls then stays level, seed 1 stays level then rises")
    assert rules.shape_reading(BC, "height") == (
        "", "by the means rises throughout; seed by seed: seed 0 stays level then rises, seed 1 rises throughout")
    assert rules.shape_reading(SAC, "height") == ("rises throughout", "rises throughout")


def test_the_height_row_groups_a_method_under_a_shape_only_where_every_seed_shows_it():
    words = rules.shapes_words({"td3": TD3, "bc": BC, "sac": SAC}, str.upper)
    assert words == ("rises then falls: none; rises throughout: SAC; not every seed shows the means' shape: "
                     "TD3 (by the means falls then rises; seed by seed: seed 0 falls then stays level, seed 1 stays "
                     "level then rises), BC (by the means rises throughout; seed by seed: seed 0 stays level then "
                     "rises, seed 1 rises throughout)")
    assert "falls then rises: TD3" not in words and "rises throughout: SAC, BC" not in words


def test_disagreeing_seeds_stay_in_their_own_group_before_the_differing_ones():
    crdt = _curve(HEIGHTS, (0.0766, 0.1408, 0.3383), (0.0693, 0.3583, 0.3354))   # seed 1: −6.4 % on the last step
    words = rules.shapes_words({"td3": TD3, "llm_crdt": crdt}, str.upper)
    assert words.index(shapes.DISAGREE) < words.index(shapes.DIFFER)
    assert f"{shapes.DISAGREE}: LLM_CRDT (by the means rises throughout; at H = 100 m → H = 150 m" in words


def test_the_rise_sentence_names_a_method_one_of_whose_seeds_stays_level():
    from uavdc_core.report.study_pages import rise_words
    pts = ("10", "20")
    m = {"dt": _curve(pts, (0.0406, 0.1057), (0.0419, 0.0788)),
         "td3": _curve(pts, (0.108, 0.1461), (0.0392, 0.0383))}   # +35.3 %; −2.3 %: seed 1 level
    words = rise_words({"sweep": "n_devices", "methods": m})
    assert "for every method but TD3 (by the means rises; seed by seed: seed 0 rises, seed 1 stays level)" in words


def test_the_rules_module_re_exports_the_shapes():
    assert rules.shapes_words is shapes.shapes_words and rules.shape_words is shapes.shape_words

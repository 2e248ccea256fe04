"""Page 03's words on why Q-guided inference flies as Algorithm 3 (uavdc_core.report.q_guided_page),
from synthetic probe records: computed from the numbers, seed by seed, and the explanation follows the spread."""
from uavdc_core.report.q_guided_page import HARDLY, candidate_found, candidate_words

FACTORS = [0.8, 0.9, 1.0, 1.1, 1.2]


def _seed(max_spread, other, shares):
    return {"slots": 400, "mean_spread": max_spread / 4, "max_spread": max_spread, "mean_q_spread": 1.4e-4,
            "other_pick_share": other, "pick_shares": list(shares), "episodes": 10}


def _record(max_spread, other=0.9975, shares=(0.8225, 0.0025, 0.0025, 0.0025, 0.17), second=None):
    """Two seeds (keyed as the results file keys them); the second's spread a fifth of the first's unless given."""
    one = _seed(max_spread, other, shares)
    two = second or _seed(max_spread / 5, 0.9925, (0.22, 0.0075, 0.0075, 0.01, 0.755))
    return {"per_seed": {"0": one, "1": two}, "factors": FACTORS, "episodes": 10,
            "largest": {k: max(one[k], two[k]) for k in ("mean_spread", "max_spread", "mean_q_spread", "other_pick_share")},
            "pick_shares": [(a + b) / 2 for a, b in zip(one["pick_shares"], two["pick_shares"])]}


def test_close_candidates_say_the_dt_ignores_the_return_asked():
    w = candidate_words(_record(0.0089))
    assert "at most 0.009 (seed 0) and 0.002 (seed 1) from Algorithm 3's own action" in w
    assert "on average over slots 0.0022 and 0.0004" in w and "0.014 % and 0.014 % of |Q|" in w
    assert "in 99.8 % and 99.2 % of slots, and an end of the range (0.8 or 1.2) in 99.2 % and 97.5 %" in w
    assert ("seed 0's critics take the lowest ask (0.8) in 82.2 % of slots and the highest (1.2) in 17.0 %; "
            "seed 1's critics take the highest ask (1.2) in 75.5 % of slots and the lowest (0.8) in 22.0 %") in w
    assert "52." not in w   # no share averaged over seeds
    assert "hardly depends on the return it is asked for" in w and "steps that small add up to" in w
    assert "cannot steer the UAV onto another policy" in w and "the critics do choose" in w
    assert "cannot move the flight" not in w    # at cpu (500 slots) such steps add up to ±3 % per seed (AVX2)
    found = candidate_found(_record(0.0089))
    assert "hardly depends" in found and "at most 0.009 from Algorithm 3's own action" in found
    assert "nothing to choose" not in found and "cannot steer the UAV onto another policy" in found


def test_spread_candidates_do_not_claim_the_dt_ignores_the_return():
    w = candidate_words(_record(3 * HARDLY, shares=(0.1, 0.1, 0.6, 0.1, 0.1), other=0.4))
    assert "hardly depends" not in w and "do differ" in w
    assert "seed 0's critics take the ask 1 most often (60.0 % of slots), an end of the range in 20.0 %" in w
    assert "can change the flight" in candidate_found(_record(3 * HARDLY))


def test_the_wider_seed_decides_whether_the_candidates_are_one_action():
    # seed 0 close, seed 1 spread: the words must not call the DT blind to the return asked
    w = candidate_words(_record(0.005, second=_seed(3 * HARDLY, 0.99, (0.5, 0, 0, 0, 0.5))))
    assert "hardly depends" not in w and "do differ" in w and "0.060 (seed 1)" in w


def test_no_probe_no_words():
    assert candidate_words(None) == "" and candidate_found({}) == ""

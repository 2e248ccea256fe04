"""Page 03's words on why Q-guided inference flies as Algorithm 3 (uavdc_core.report.q_guided_page),
from synthetic probe records: computed from the numbers, and the explanation follows the spread."""
from uavdc_core.report.q_guided_page import HARDLY, candidate_found, candidate_words


def _record(max_spread, other=0.9975, shares=(0.52, 0.005, 0.0025, 0.02, 0.4525)):
    return {"largest": {"max_spread": max_spread, "mean_spread": max_spread / 4, "mean_q_spread": 1.4e-4,
                        "other_pick_share": other},
            "pick_shares": list(shares), "factors": [0.8, 0.9, 1.0, 1.1, 1.2], "episodes": 10}


def test_close_candidates_say_the_dt_ignores_the_return_asked():
    w = candidate_words(_record(0.0089))
    assert "at most 0.009 from Algorithm 3's own action" in w and "0.0022 on average" in w
    assert "0.014 % of |Q|" in w and "in 99.8 % of slots (most often 0.8, in 52.0 %)" in w
    assert "hardly depends on the return it is asked for" in w and "as little as their candidates do" in w
    assert "hardly depends" in candidate_found(_record(0.0089)) and "0.009 apart" in candidate_found(_record(0.0089))


def test_spread_candidates_do_not_claim_the_dt_ignores_the_return():
    w = candidate_words(_record(3 * HARDLY, shares=(0.1, 0.1, 0.6, 0.1, 0.1), other=0.4))
    assert "hardly depends" not in w and "do differ" in w and "most often 1, in 60.0 %" in w
    assert "can change the flight" in candidate_found(_record(3 * HARDLY))


def test_no_probe_no_words():
    assert candidate_words(None) == "" and candidate_found({}) == ""

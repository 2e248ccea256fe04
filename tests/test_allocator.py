"""Algorithm 1: the LP route and the Hungarian algorithm give the same optimum; baselines are feasible."""
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from uavdc_core.sim.allocator import (SCHEDULERS, allocate, compare_methods, edge_weights, matching_value,
                                  random_weights, schedule)


def brute_force(w):
    """Best matching by enumerating every injective map from the smaller side to the larger."""
    n, m = w.shape
    best = 0.0
    if n <= m:
        for cols in itertools.permutations(range(m), n):
            best = max(best, sum(w[i, c] for i, c in enumerate(cols)))
    else:
        for rows in itertools.permutations(range(n), m):
            best = max(best, sum(w[r, j] for j, r in enumerate(rows)))
    return best


def assert_matching(w, rows, cols):
    assert len(set(rows.tolist())) == len(rows), "a device got two RBs"
    assert len(set(cols.tolist())) == len(cols), "an RB served two devices"
    assert np.all(w[rows, cols] > 0), "zero-weight pairs must be dropped"


weights = st.integers(1, 6).flatmap(lambda n: st.integers(1, 5).flatmap(
    lambda m: arrays(float, (n, m), elements=st.sampled_from([0.0, 0.5, 1.0, 1.5, 2.0, 3.7]))))


@settings(max_examples=150, deadline=None)
@given(weights)
def test_both_methods_reach_the_brute_force_optimum(w):
    best = brute_force(w)
    for method in ("hungarian", "lp"):
        rows, cols = allocate(w, method)
        assert_matching(w, rows, cols)
        assert matching_value(w, rows, cols) == pytest.approx(best, abs=1e-9)


def test_methods_agree_at_the_paper_size_with_ties():
    result = compare_methods(np.random.default_rng(1), instances=20, sizes=((100, 10), (4, 10)))
    assert all(r["max_gap"] < 1e-9 for r in result.values())


def test_lp_solution_is_integral_and_full():
    rng = np.random.default_rng(3)
    w = random_weights(rng, 12, 10, zero_fraction=0.0)
    rows, cols = allocate(w, "lp")
    assert len(rows) == 10  # all RBs used when every weight is positive


def test_edge_weights_cap_at_remaining_data():
    rates = np.array([[2e6, 1e6], [1e6, 4e6]])  # bit/s
    omega = edge_weights(rates, np.array([3.0, 100.0]), hover_s=2.0, data_unit_bits=1e6)
    np.testing.assert_allclose(omega, [[3.0, 2.0], [2.0, 8.0]])


def test_invalid_input_is_named():
    with pytest.raises(ValueError, match="method"):
        allocate(np.ones((2, 2)), method="greedy")
    with pytest.raises(ValueError, match="weights"):
        allocate(np.array([[-1.0]]))
    with pytest.raises(ValueError, match="scheduler"):
        schedule("best", np.ones((2, 2)), np.ones(2), np.ones(2), np.random.default_rng(0))


@settings(max_examples=60, deadline=None)
@given(arrays(float, (7, 3), elements=st.floats(0, 5)), st.integers(0, 1000))
def test_baseline_schedulers_are_feasible_and_never_beat_the_optimum(w, seed):
    rng = np.random.default_rng(seed)
    remaining, gains = rng.random(7), rng.random(7)
    opt = matching_value(w, *allocate(w))
    for name in SCHEDULERS:
        rows, cols = schedule(name, w, remaining, gains, rng)
        assert_matching(w, rows, cols)
        assert matching_value(w, rows, cols) <= opt + 1e-9


def test_data_and_gain_aware_pick_the_largest():
    w = np.full((5, 2), 1.0)
    remaining = np.array([1, 5, 2, 4, 3.0])
    gains = np.array([9, 1, 8, 2, 7.0])
    rows, _ = schedule("data_aware", w, remaining, gains, np.random.default_rng(0))
    assert set(rows.tolist()) == {1, 3}
    rows, _ = schedule("gain_aware", w, remaining, gains, np.random.default_rng(0))
    assert set(rows.tolist()) == {0, 2}

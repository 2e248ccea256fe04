"""The Gymnasium environment: API conformance and the invariants of the system model."""
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

from uavdc_core import SystemConfig, UAVDataCollectionEnv
from uavdc_core.sim.env import action_to_control, control_to_action
from uavdc_core.sim.physics import propulsion_power

SMALL = SystemConfig(n_devices=15, x_max=300.0, y_max=300.0, horizon=30)


def test_check_env_passes():
    check_env(UAVDataCollectionEnv(SMALL), skip_render_check=True)
    check_env(UAVDataCollectionEnv(), skip_render_check=True)


def test_spaces_and_observation_layout():
    env = UAVDataCollectionEnv(SMALL)
    obs, info = env.reset(seed=0)
    assert obs.shape == (2 + 2 * 15,) and env.action_space.shape == (3,)
    np.testing.assert_allclose(obs[2:17] * SMALL.d_max, env.remaining, rtol=1e-6)
    np.testing.assert_array_equal(obs[17:], env.covered().astype(np.float32))
    assert np.all((env.remaining >= 0.5 * SMALL.d_max) & (env.remaining <= SMALL.d_max))
    assert info["total_data"] == pytest.approx(env.remaining.sum())


def test_layout_is_fixed_and_data_follow_the_reset_seed():
    env = UAVDataCollectionEnv(SMALL, layout_seed=4)
    xy = env.device_xy.copy()
    env.reset(seed=1); d1 = env.remaining.copy()
    env.reset(seed=2); d2 = env.remaining.copy()
    env.reset(seed=1)
    np.testing.assert_array_equal(env.device_xy, xy)
    np.testing.assert_array_equal(env.remaining, d1)
    assert not np.allclose(d1, d2)
    assert not np.allclose(UAVDataCollectionEnv(SMALL, layout_seed=5).device_xy, xy)


def test_action_mapping_round_trip():
    a = np.array([-0.3, 0.2, 0.9], dtype=np.float32)
    theta, v, fly = action_to_control(a, SMALL)
    np.testing.assert_allclose(control_to_action(theta, v, fly, SMALL), a, atol=1e-6)
    assert action_to_control(np.array([1, 1, 1]), SMALL)[1:] == (SMALL.v_max, SMALL.slot_s)
    heading = lambda a0: action_to_control(np.array([a0, 0, 0]), SMALL)[0]  # noqa: E731
    assert heading(0.0) == 0.0 and np.isclose(heading(0.5), np.pi / 2)  # east at a_0 = 0, north at 0.5
    assert np.isclose(heading(-1.0), np.pi) and np.isclose(heading(1.0), np.pi)  # the seam is west


actions = st.lists(st.tuples(*[st.floats(-1, 1)] * 3), min_size=1, max_size=30)


@settings(max_examples=40, deadline=None)
@given(actions, st.integers(0, 10_000), st.sampled_from(["optimal", "random", "data_aware", "gain_aware"]))
def test_invariants_of_the_system_model(seq, seed, scheduler):
    env = UAVDataCollectionEnv(SMALL, scheduler=scheduler)
    env.reset(seed=seed)
    for a in seq:
        before = env.remaining.copy()
        obs, reward, terminated, truncated, info = env.step(np.array(a, dtype=np.float32))
        x, y = env.uav_xy
        assert 0 <= x <= SMALL.x_max and 0 <= y <= SMALL.y_max           # constraints (d), (e)
        assert np.all(env.remaining <= before) and np.all(env.remaining >= 0)
        collected = before - env.remaining
        assert info["collected"] == pytest.approx(collected.sum())
        assert np.all(collected <= before + 1e-12)
        rows, cols = info["assignment"].T if len(info["assignment"]) else (np.array([], int), np.array([], int))
        assert len(set(rows.tolist())) == len(rows) <= SMALL.n_rbs        # one RB per device
        assert len(set(cols.tolist())) == len(cols)                       # one device per RB
        assert np.all(env.covered()[rows])                                # only covered devices
        assert np.all(collected[np.setdiff1d(np.arange(SMALL.n_devices), rows)] == 0)
        theta, v, fly = action_to_control(a, SMALL)
        energy = fly * float(propulsion_power(v, SMALL)) + (SMALL.slot_s - fly) * SMALL.hover_power_w
        assert info["energy"] == pytest.approx(energy)                   # eq. (3)
        assert reward * info["energy"] == pytest.approx(info["collected"])  # eq. (13)
        assert env.observation_space.contains(obs)
        if terminated or truncated:
            break


def test_termination_when_every_device_is_empty():
    cfg = SystemConfig(n_devices=3, x_max=50.0, y_max=50.0, d_max=0.5, horizon=10)
    env = UAVDataCollectionEnv(cfg)
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(np.array([0, -1, -1], dtype=np.float32))  # hover 5 s
    assert terminated and not truncated and reward > 0
    assert np.all(env.remaining == 0)


def test_truncation_at_the_horizon():
    env = UAVDataCollectionEnv(SMALL.replace(horizon=3))
    env.reset(seed=0)
    flags = [env.step(np.array([0, 1, 1], dtype=np.float32))[3] for _ in range(3)]  # fly whole slots
    assert flags == [False, False, True]


def test_flying_the_whole_slot_collects_nothing():
    env = UAVDataCollectionEnv(SMALL)
    env.reset(seed=0)
    _, reward, *_ , info = env.step(np.array([0.2, 0.0, 1.0], dtype=np.float32))
    assert reward == 0.0 and info["hover_s"] == 0.0


def test_optimal_scheduler_collects_at_least_as_much_as_baselines():
    totals = {}
    for scheduler in ["optimal", "random", "data_aware", "gain_aware"]:
        env = UAVDataCollectionEnv(SystemConfig(n_devices=60, x_max=300.0, y_max=300.0, horizon=5, start_xy=(150.0, 150.0)),
                                  scheduler=scheduler)
        env.reset(seed=3)
        totals[scheduler] = env.step(np.array([0.0, -1.0, -1.0], dtype=np.float32))[4]["collected"]
    assert all(totals["optimal"] >= v - 1e-9 for v in totals.values())
    assert totals["optimal"] > totals["random"]


def test_render_and_bad_arguments():
    env = UAVDataCollectionEnv(SMALL, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    with pytest.raises(ValueError, match="scheduler"):
        UAVDataCollectionEnv(SMALL, scheduler="best")
    with pytest.raises(ValueError, match="render_mode"):
        UAVDataCollectionEnv(SMALL, render_mode="human")


def test_gymnasium_registration():
    import gymnasium as gym
    import uavdc_core
    env = gym.make(uavdc_core.ENV_ID, cfg=SMALL)
    assert env.reset(seed=0)[0].shape == (32,)


def test_step_rejects_bad_actions():
    """A NaN action would make the UAV's position NaN for the rest of the episode."""
    env = UAVDataCollectionEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0, 0.0]))
    for shape in [(2,), (1, 3)]:
        with pytest.raises(ValueError, match=r"shape \(3,\)"):
            env.step(np.zeros(shape))
    env.step(np.zeros(3))  # a good action still steps

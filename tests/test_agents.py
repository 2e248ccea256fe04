"""The online behaviour agents (uavdc_core.learn.agents) at the smoke profile, in a temporary cache."""
from __future__ import annotations

import json

import numpy as np
import pytest

from uavdc_core.learn import agents
from uavdc_core import evaluate, load_profile
from uavdc_core.sim.evaluation import as_controller
from uavdc_core.learn.agents import BehaviourConfig, ScaledReward, SeededResets, train_behaviour
from uavdc_core.learn.online_rl import OffPolicyAgent


# `profile` (smoke) and `cache` (a module-wide temporary cache) come from conftest.py.


def test_invalid_algo_raises(profile, cache):
    with pytest.raises(ValueError, match="algo"):
        train_behaviour(profile, "ppo")


def test_bad_config_names_field():
    with pytest.raises(ValueError, match="reward_scale"):
        BehaviourConfig(reward_scale=0.0)
    with pytest.raises(ValueError, match="gamma"):
        BehaviourConfig(gamma=1.0)
    with pytest.raises(ValueError, match="train_freq"):
        BehaviourConfig(train_freq=0)
    with pytest.raises(ValueError, match="features"):
        BehaviourConfig(features="images")


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_train_curve_and_evaluation(profile, cache, algo):
    agent = train_behaviour(profile, algo)
    cfg = profile.section("behaviour", BehaviourConfig)
    expected = list(range(0, cfg.total_timesteps + 1, cfg.eval_every))
    if expected[-1] != cfg.total_timesteps:
        expected.append(cfg.total_timesteps)
    assert agent.curve["steps"].tolist() == expected
    assert agent.curve["returns"].shape == (len(expected), cfg.eval_episodes)
    np.testing.assert_allclose(agent.curve["mean_return"], agent.curve["returns"].mean(axis=1))
    assert agent.algo == algo and agent.cache_key.startswith(f"behaviour-{algo}-")
    assert isinstance(agent.model, OffPolicyAgent)  # the default backend: lean
    # The stored final efficiency is the model's (true-reward) return on the evaluation seeds.
    env = agents.make_behaviour_env(profile)
    returns = evaluate(agent.model, env, profile.evaluation.seeds)
    np.testing.assert_allclose(returns, agent.final_returns)
    assert agent.wall_s > 0
    # The evaluation's controller acts as the model's own predict does.
    ctrl = as_controller(agent.model)
    obs, _ = env.reset(seed=3)
    ctrl.begin_episode(env)
    for _ in range(5):
        expected_action, _ = agent.model.predict(obs, deterministic=True)
        action = ctrl.act(obs)
        np.testing.assert_allclose(action, expected_action, rtol=1e-6)
        obs, *_ = env.step(action)


def test_cache_hit_does_not_retrain(profile, cache, monkeypatch):
    first = train_behaviour(profile, "sac")
    mtime = (first.path / "model.zip").stat().st_mtime_ns

    def boom(*args, **kwargs):
        raise AssertionError("retrained although the cache entry exists")

    monkeypatch.setattr(agents, "_train", boom)
    second = train_behaviour(profile, "sac")
    assert second.cache_key == first.cache_key and second.wall_s == first.wall_s
    assert (second.path / "model.zip").stat().st_mtime_ns == mtime


def test_corrupt_entry_is_retrained(profile, cache):
    first = train_behaviour(profile, "td3")
    (first.path / "curve.npz").write_bytes(b"garbage")
    again = train_behaviour(profile, "td3")
    assert again.cache_key == first.cache_key
    np.testing.assert_array_equal(again.curve["steps"], first.curve["steps"])
    # Same seed, same profile: training is deterministic on CPU.
    np.testing.assert_allclose(again.curve["returns"], first.curve["returns"])
    np.testing.assert_allclose(again.final_returns, first.final_returns)


def test_result_records_true_reward_and_seeds(profile, cache):
    agent = train_behaviour(profile, "sac")
    result = json.loads((agent.path / "result.json").read_text())
    assert result["eval_seeds"] == profile.evaluation.seeds
    assert result["training_episodes"] >= 1
    first_train = agents.training_seeds(0, result["training_episodes"])
    assert max(first_train) < profile.evaluation.seed_base


def test_reward_scaling_is_training_only(profile):
    env = agents.make_behaviour_env(profile)
    scaled = SeededResets(ScaledReward(agents.make_behaviour_env(profile), 7.0), first_seed=3)
    obs_a, _ = env.reset(seed=3)
    obs_b, info = scaled.reset(seed=999)     # the wrapper's own seed sequence wins
    np.testing.assert_array_equal(obs_a, obs_b)
    assert info["episode_seed"] == 3
    action = np.array([0.3, 0.1, -0.2], dtype=np.float32)
    _, r_true, *_ = env.step(action)
    _, r_scaled, *_ = scaled.step(action)
    assert r_scaled == pytest.approx(7.0 * r_true)
    assert scaled.reset()[1]["episode_seed"] == 4


def test_keep_best_selects_the_best_validation_checkpoint(profile, cache):
    agent = train_behaviour(profile, "sac", checkpoint="selected")
    last = train_behaviour(profile, "sac")
    assert last.selected_steps == int(last.curve["steps"][-1])  # the compared method: last checkpoint
    val = agent.curve["val_return"]
    assert agent.selected_steps in agent.curve["steps"].tolist()
    assert val[agent.curve["steps"].tolist().index(agent.selected_steps)] == np.max(val)
    result = json.loads((agent.path / "result.json").read_text())
    assert not set(result["validation_seeds"]) & set(profile.evaluation.seeds)


def test_covered_data_features():
    import torch

    from uavdc_core.learn.online_rl import covered_data
    env = agents.make_behaviour_env(load_profile("smoke"))
    obs, _ = env.reset(seed=0)
    for _ in range(3):
        obs, *_ = env.step(np.array([0.2, 0.0, 0.0], dtype=np.float32))
    n = env.cfg.n_devices
    out = covered_data(torch.as_tensor(obs[None]))
    assert out.shape == (1, 2 + 3 * n)
    expected = env.remaining / env.cfg.d_max * env.covered()
    np.testing.assert_allclose(out[0, 2 + 2 * n:].numpy(), expected, rtol=1e-6, atol=1e-7)


def test_other_algorithms_knobs_do_not_change_the_key(profile):
    base = profile.section("behaviour", BehaviourConfig)
    tuned = load_profile("smoke", {"behaviour.td3_sigma": 0.5, "behaviour.td3_gamma": 0.9})
    tuned_cfg = tuned.section("behaviour", BehaviourConfig)
    assert base.for_algo("sac") == tuned_cfg.for_algo("sac")
    assert base.for_algo("td3") != tuned_cfg.for_algo("td3")
    assert tuned_cfg.gamma_of("td3") == 0.9 and tuned_cfg.gamma_of("sac") == base.gamma


def test_sb3_backend_trains_loads_and_keys_apart(profile, cache):
    """``backend: sb3`` still trains SB3's agents; the backend is part of the agent's key."""
    from stable_baselines3 import SAC

    sb3 = load_profile("smoke", {"behaviour.backend": "sb3"})
    agent = train_behaviour(sb3, "sac")
    assert isinstance(agent.model, SAC)
    assert agent.cache_key != agents.behaviour_key(profile, "sac")
    again = agents.load_behaviour(agent.path, "selected")
    assert isinstance(again.model, SAC)
    returns = evaluate(again.model, agents.make_behaviour_env(sb3), sb3.evaluation.seeds)
    np.testing.assert_allclose(returns, again.final_returns)
    with pytest.raises(ValueError, match="backend"):
        BehaviourConfig(backend="ray")

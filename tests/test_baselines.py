"""The offline baselines (BC, TD3+BC, SAC-N) on a small dataset of the smoke system."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from uavdc_core import HoverPlanner, RandomPolicy, load_profile
from uavdc_core.learn.baseline_algos import clipped_td_target
from uavdc_core.learn.baselines import BASELINES, BaselineConfig, TrainedBaseline, train_baseline
from uavdc_core.pipeline.datasets import OfflineDataset
from uavdc_core.sim.evaluation import evaluate, make_env, run_episode


def _episode(env, policy, seed: int) -> dict[str, np.ndarray]:
    return run_episode(env, policy, seed, record=False, transitions=True).transitions


@pytest.fixture(scope="module", autouse=True)
def one_thread():
    # Small MLPs on a shared machine: intra-op threads only add contention.
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


@pytest.fixture(scope="module")
def env():
    profile = load_profile("smoke")
    return make_env(profile.system, profile.evaluation.layout_seed)


@pytest.fixture(scope="module")
def dataset(env) -> OfflineDataset:
    eps = [_episode(env, HoverPlanner(), s) for s in range(6)]
    eps += [_episode(env, RandomPolicy(env.action_space, seed=s), 100 + s) for s in range(4)]
    return OfflineDataset.from_episodes(eps)


@pytest.fixture(scope="module")
def cfg() -> BaselineConfig:
    return load_profile("smoke").section("baselines", BaselineConfig)


@pytest.fixture(scope="module")
def trained(dataset, cfg) -> dict[str, TrainedBaseline]:
    return {name: train_baseline(name, dataset, cfg, seed=0) for name in BASELINES}


def _early_late(x: np.ndarray, k: int = 20) -> tuple[float, float]:
    assert np.all(np.isfinite(x))
    return float(x[:k].mean()), float(x[-k:].mean())


def test_profiles_define_the_section():
    for name in ("smoke", "cpu", "paper"):
        c = load_profile(name).section("baselines", BaselineConfig)
        assert c.n_critics == 4 and c.td3_alpha == 2.5
    assert load_profile("smoke").section("baselines", BaselineConfig).steps <= 500


def test_bc_action_error_decreases(trained):
    early, late = _early_late(trained["bc"].log["losses/action_mse"])
    assert late < 0.8 * early


def test_td3_bc_critic_loss_decreases(trained):
    # Its actor loss is -alpha sign(Q) + MSE (lambda divides by mean |Q|): no trend to test.
    log = trained["td3_bc"].log
    early, late = _early_late(log["losses/critic"])
    assert late < 0.5 * early
    assert np.all(log["td3_bc/lambda"] > 0)


def test_td3_bc_with_alpha_zero_is_behaviour_cloning(dataset, cfg):
    # lambda = 0 leaves only the BC term, so the action error must fall as in BC.
    res = train_baseline("td3_bc", dataset, cfg.replace(td3_alpha=0.0), seed=0)
    early, late = _early_late(res.log["losses/action_mse"])
    assert late < 0.8 * early
    np.testing.assert_allclose(res.log["td3_bc/lambda"], 0.0)


def test_sac_n_critic_and_actor_losses_decrease(trained):
    log = trained["sac_n"].log
    early, late = _early_late(log["losses/critic"])
    assert late < 0.5 * early
    early, late = _early_late(log["losses/actor"])
    assert late < early
    # Automatic entropy tuning moves the temperature away from its initial value.
    assert log["sac_n/alpha"][-1] < log["sac_n/alpha"][0]


@pytest.mark.parametrize("name", BASELINES)
def test_logs_are_aligned_finite_arrays(trained, cfg, name):
    log = trained[name].log
    np.testing.assert_array_equal(log["step"], np.arange(1, cfg.steps + 1, cfg.log_every))
    assert {"losses/action_mse", "losses/actor"} <= log.keys()
    if name != "bc":
        assert {"losses/critic", "q/mean"} <= log.keys()
    for k, v in log.items():
        assert v.shape == log["step"].shape and np.all(np.isfinite(v)), k


@pytest.mark.parametrize("name", BASELINES)
def test_actions_shape_dtype_and_range(trained, dataset, name):
    policy = trained[name].policy
    obs = dataset.observations[:7]
    single, state = policy.predict(obs[0])
    assert single.shape == (3,) and single.dtype == np.float32 and state is None
    batch, _ = policy.predict(obs, deterministic=True)
    assert batch.shape == (7, 3) and batch.dtype == np.float32
    np.testing.assert_allclose(batch[0], single, rtol=1e-6, atol=1e-7)
    far = np.random.default_rng(0).uniform(-50, 50, size=(64, dataset.obs_dim))
    for deterministic in (True, False):
        a, _ = policy.predict(far, deterministic=deterministic)
        assert np.all(np.abs(a) <= 1.0)
    with pytest.raises(ValueError, match="obs"):
        policy.predict(obs[0][:-1])


def test_sac_n_samples_when_not_deterministic(trained, dataset):
    policy = trained["sac_n"].policy
    obs = dataset.observations[:32]
    mean_a, _ = policy.predict(obs, deterministic=True)
    sample_a, _ = policy.predict(obs, deterministic=False)
    assert not np.allclose(mean_a, sample_a)
    np.testing.assert_array_equal(mean_a, policy.predict(obs, deterministic=True)[0])


@pytest.mark.parametrize("name", BASELINES)
def test_same_seed_same_numbers(dataset, cfg, name):
    short = cfg.replace(steps=30)
    a = train_baseline(name, dataset, short, seed=3)
    b = train_baseline(name, dataset, short, seed=3)
    c = train_baseline(name, dataset, short, seed=4)
    assert a.log.keys() == b.log.keys()
    for k in a.log:
        np.testing.assert_array_equal(a.log[k], b.log[k])
    obs = dataset.observations[:16]
    np.testing.assert_array_equal(a.predict(obs)[0], b.predict(obs)[0])
    assert not np.array_equal(a.predict(obs)[0], c.predict(obs)[0])


@pytest.mark.parametrize("name", BASELINES)
def test_save_load_round_trip(trained, dataset, tmp_path, name):
    res = trained[name]
    path = tmp_path / f"{name}.pt"
    res.save(path)
    back = TrainedBaseline.load(path)
    obs = dataset.observations[:16]
    np.testing.assert_array_equal(res.predict(obs)[0], back.predict(obs)[0])
    assert back.name == name and back.config == res.config and back.n_trainable == res.n_trainable
    for k in res.log:
        np.testing.assert_array_equal(res.log[k], back.log[k])
    again = TrainedBaseline.load_state_dict(res.state_dict())
    np.testing.assert_array_equal(res.predict(obs)[0], again.predict(obs)[0])
    if res.critic is not None:
        x, a = torch.as_tensor(obs), torch.zeros(16, 3)
        torch.testing.assert_close(res.critic(x, a), back.critic(x, a), rtol=0, atol=0)


def test_td3_bc_normalises_states_at_inference(trained, dataset, cfg):
    policy = trained["td3_bc"].policy
    obs = dataset.observations
    np.testing.assert_allclose(policy.obs_mean.numpy(), obs.mean(0), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(policy.obs_std.numpy(), obs.std(0) + cfg.norm_eps, rtol=1e-4, atol=1e-6)
    x = obs[:16]
    with torch.no_grad():
        by_hand = policy.actor((torch.as_tensor(x) - policy.obs_mean) / policy.obs_std).numpy()
        raw = policy.actor(torch.as_tensor(x)).numpy()
    np.testing.assert_allclose(policy.predict(x)[0], by_hand, rtol=1e-6, atol=1e-6)
    assert not np.allclose(policy.predict(x)[0], raw, atol=1e-3)

    off = train_baseline("td3_bc", dataset, cfg.replace(steps=10, normalize_states=False), seed=0)
    np.testing.assert_array_equal(off.policy.obs_mean.numpy(), 0.0)
    np.testing.assert_array_equal(off.policy.obs_std.numpy(), 1.0)


def test_sac_n_has_four_critics_and_takes_the_minimum(trained, cfg):
    res = trained["sac_n"]
    assert cfg.n_critics == 4 and len(res.critic.critics) == 4
    assert len(trained["td3_bc"].critic.critics) == 2 and trained["bc"].critic is None
    q_next = torch.tensor([[1.0, 5.0], [0.5, 7.0], [2.0, 4.0], [3.0, 6.0]])  # (N=4, B=2)
    y = clipped_td_target(q_next, torch.tensor([1.0, 1.0]), torch.tensor([0.0, 1.0]), 0.9,
                           torch.tensor([0.1, 0.1]))
    torch.testing.assert_close(y, torch.tensor([1.0 + 0.9 * (0.5 - 0.1), 1.0]))
    # Every critic and the log temperature count as trained parameters.
    n_critic = sum(p.numel() for p in res.critic.parameters())
    n_actor = sum(p.numel() for p in res.policy.parameters())
    assert res.n_trainable == n_critic + n_actor + 1


def test_eval_fn_gives_the_learning_curve(dataset, cfg, env):
    seen = []

    def eval_fn(policy) -> float:
        seen.append(policy)
        return float(evaluate(policy, env, [1_000_000]).mean())

    res = train_baseline("bc", dataset, cfg.replace(steps=250, eval_every=100), seed=0, eval_fn=eval_fn)
    steps, returns = res.curve
    np.testing.assert_array_equal(steps, [100, 200, 250])
    assert returns.shape == (3,) and np.all(np.isfinite(returns)) and len(seen) == 3
    assert res.log["step"][0] == 1 and res.log["step"][-1] == 250 and res.wall_s > 0
    assert train_baseline("bc", dataset, cfg.replace(steps=5), seed=0).curve is None


def test_invalid_name_and_config_raise(dataset, cfg):
    with pytest.raises(ValueError, match=r"name must be one of .*'bc'.*got 'cql'"):
        train_baseline("cql", dataset, cfg)
    with pytest.raises(ValueError, match="cfg must be a BaselineConfig"):
        train_baseline("bc", dataset, {"steps": 10})
    bad = {"steps": 0, "batch_size": -1, "gamma": 1.0, "tau": 0.0, "actor_lr": 0.0, "n_critics": 0,
           "policy_freq": 1.5, "device": "tpu", "critic_activation": "tanh", "td3_alpha": -1.0, "normalize_states": "yes",
           "reward_scale": 0.0, "target_entropy": "auto"}
    for field, value in bad.items():
        with pytest.raises(ValueError, match=field):
            dataclasses.replace(cfg, **{field: value})
    with pytest.raises(ValueError, match="n_critic"):  # a typo fails when the profile loads
        load_profile("smoke", {"baselines.n_critic": 4})

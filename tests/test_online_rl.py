"""The lean SAC and TD3 of the behaviour agents (uavdc_core.learn.online_rl): the parts each
algorithm is made of, checked against what they must compute."""
from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

from uavdc_core import load_profile
from uavdc_core.learn import agents
from uavdc_core.learn.agents import BehaviourConfig
from uavdc_core.learn.online_rl import SAC, TD3, AgentNetworks, OffPolicyAgent, ReplayBuffer, TwinQ

OBS, ACT = 12, 3  # an observation of [x, y, d (5), c (5)]


def config(**kw) -> BehaviourConfig:
    base = dict(net_arch=(16, 16), batch_size=8, buffer_size=64, learning_starts=10, train_freq=2,
                gradient_steps=1, features="covered_data")
    return BehaviourConfig(**(base | kw))


def filled(agent: OffPolicyAgent, n: int = 40, seed: int = 0) -> OffPolicyAgent:
    rng = np.random.default_rng(seed)
    for _ in range(n):
        agent.buffer.add(rng.random(OBS), rng.uniform(-1, 1, ACT), rng.random(), rng.random(OBS), rng.random() < 0.1)
    return agent


def flat(module: torch.nn.Module) -> torch.Tensor:
    return torch.cat([p.detach().reshape(-1) for p in module.parameters()])


def test_replay_buffer_wraps_and_samples_what_was_added():
    buf = ReplayBuffer(4, 2, 1)
    for i in range(6):
        buf.add([i, i], [i], float(i), [i + 1, i + 1], i == 5)
    assert buf.size == 4 and buf.pos == 2
    assert sorted(buf.rew.tolist()) == [2.0, 3.0, 4.0, 5.0]  # the oldest two overwritten
    s, a, r, s2, d = buf.sample(np.random.default_rng(0), 50)
    assert s.shape == (50, 2) and a.shape == (50, 1) and r.shape == (50,)
    np.testing.assert_array_equal(s[:, 0].numpy(), r.numpy())
    np.testing.assert_array_equal(s2[:, 0].numpy(), r.numpy() + 1)
    np.testing.assert_array_equal(d.numpy(), (r.numpy() == 5).astype(np.float32))


def test_twin_q_is_an_mlp_on_state_and_action():
    """The split first layer computes W [f; a] + b: the same as each member's MLP on cat(f, a)."""
    torch.manual_seed(0)
    q = TwinQ(7, ACT, 16, 2)
    f, a = torch.randn(5, 7), torch.randn(5, ACT)
    out = q(f, a)
    assert out.shape == (2, 5)
    for i in range(2):
        x = torch.cat([f, a], dim=1)
        x = torch.relu(x @ torch.cat([q.w_state[i], q.w_act[i]]) + q.b_in[i])
        x = torch.relu(x @ q.w[0][i] + q.b[0][i])
        x = x @ q.w[1][i] + q.b[1][i]
        torch.testing.assert_close(out[i], x.squeeze(-1))
    # detached weights: the gradient reaches the action only
    a.requires_grad_(True)
    q.head(q.project(f).detach(), a, detach=True).sum().backward()
    assert a.grad is not None and all(p.grad is None for p in q.parameters())


def test_sac_update_trains_all_and_moves_targets_by_tau():
    agent = filled(SAC(config(tau=0.5), OBS, ACT, seed=0))  # a large tau: the move is visible
    p = agent.policy
    before = {name: flat(getattr(p, name)).clone() for name in ("actor", "critic", "critic_target")}
    alpha = agent.log_alpha.item()
    agent.update(*agent.buffer.sample(agent.rng, 8))
    assert not torch.equal(flat(p.actor), before["actor"])
    assert not torch.equal(flat(p.critic), before["critic"])
    expected = torch.lerp(before["critic_target"], flat(p.critic), agent.cfg.tau)
    torch.testing.assert_close(flat(p.critic_target), expected, rtol=0, atol=1e-7)
    assert agent.log_alpha.item() != alpha
    fixed = filled(SAC(config(ent_coef=0.2), OBS, ACT, seed=0))
    fixed.update(*fixed.buffer.sample(fixed.rng, 8))
    assert fixed.alpha.item() == pytest.approx(0.2) and fixed.log_alpha is None


def test_td3_delays_the_actor_and_the_targets():
    agent = filled(TD3(config(td3_policy_delay=2, tau=0.5), OBS, ACT, seed=0))
    p = agent.policy
    actor, target, critic_target = flat(p.actor).clone(), flat(p.actor_target).clone(), flat(p.critic_target).clone()
    agent.n_updates = 1
    agent.update(*agent.buffer.sample(agent.rng, 8))
    assert torch.equal(flat(p.actor), actor) and torch.equal(flat(p.actor_target), target)
    assert torch.equal(flat(p.critic_target), critic_target)
    agent.n_updates = 2
    agent.update(*agent.buffer.sample(agent.rng, 8))
    assert not torch.equal(flat(p.actor), actor)
    torch.testing.assert_close(flat(p.actor_target), torch.lerp(target, flat(p.actor), agent.cfg.tau), rtol=0, atol=1e-7)
    torch.testing.assert_close(flat(p.critic_target), torch.lerp(critic_target, flat(p.critic), agent.cfg.tau),
                               rtol=0, atol=1e-7)


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_learn_is_reproducible_and_keeps_terminated_only(algo):
    """Same seed, same steps: the same networks, and torch's own stream untouched. A horizon cut is
    not a terminal transition."""
    profile = load_profile("smoke", {"system.horizon": 30})
    cfg = profile.section("behaviour", BehaviourConfig, variant=algo)
    env_of = lambda: agents.SeededResets(agents.make_behaviour_env(profile), first_seed=0)  # noqa: E731
    first = {"sac": SAC, "td3": TD3}[algo](cfg, env_of().observation_space.shape[0], ACT, seed=3)
    second = {"sac": SAC, "td3": TD3}[algo](cfg, env_of().observation_space.shape[0], ACT, seed=3)
    seen = []
    state = torch.random.get_rng_state()
    first.learn(env_of(), 250, on_step=lambda m: seen.append(m.num_timesteps))
    assert torch.equal(torch.random.get_rng_state(), state)
    second.learn(env_of(), 250)
    assert seen == list(range(1, 251))
    torch.testing.assert_close(flat(first.policy), flat(second.policy), rtol=0, atol=0)
    assert first.n_updates == (250 - cfg.learning_starts) // cfg.train_freq * cfg.gradient_steps
    # 250 steps at a 30-slot horizon: 8 cut episodes, none of them stored as terminated
    assert first.buffer.done[:250].sum() == 0


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_save_load_acts_the_same(tmp_path, algo):
    agent = filled({"sac": SAC, "td3": TD3}[algo](config(), OBS, ACT, seed=1))
    for _ in range(3):
        agent.n_updates += 1
        agent.update(*agent.buffer.sample(agent.rng, 8))
    agent.save(tmp_path / "model.zip")
    state = torch.random.get_rng_state()
    loaded = OffPolicyAgent.load(tmp_path / "model.zip")
    assert torch.equal(torch.random.get_rng_state(), state)  # loading leaves torch's stream alone
    obs = np.random.default_rng(0).random((4, OBS)).astype(np.float32)
    np.testing.assert_array_equal(loaded.predict(obs)[0], agent.predict(obs)[0])
    assert loaded.predict(obs[0])[0].shape == (ACT,)
    assert np.all(np.abs(agent.predict(obs, deterministic=False)[0]) <= 1.0)
    with pytest.raises(ValueError, match=r"obs must have shape \(12,\)"):
        agent.predict(np.zeros(5))


def test_networks_need_one_width():
    with pytest.raises(ValueError, match="net_arch"):
        AgentNetworks("sac", OBS, ACT, (32, 16), "raw")
    with pytest.raises(ValueError, match="behaviour.net_arch"):
        config(net_arch=(32, 16))
    config(net_arch=(32, 16), backend="sb3")  # SB3's networks take any widths


def test_a_fixed_temperature_may_be_zero_and_a_tuned_one_must_start_above_it():
    agent = filled(SAC(config(ent_coef=0.0), OBS, ACT, seed=0))
    agent.update(*agent.buffer.sample(agent.rng, 8))
    assert agent.alpha.item() == 0.0 and torch.isfinite(flat(agent.policy)).all()
    assert SAC(config(ent_coef="auto_0.1"), OBS, ACT).alpha.item() == pytest.approx(0.1)
    for bad in ("auto_0", "auto_x", "fixed", -0.1):
        with pytest.raises(ValueError, match="ent_coef"):
            config(ent_coef=bad)


class Terminating(gym.Env):
    """Episodes that end on their own at slot 7 (every device emptied) or are cut at slot 20."""

    observation_space = gym.spaces.Box(0.0, 1.0, (OBS,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (ACT,), np.float32)

    def __init__(self, end: int):
        self.end, self.t = end, 0

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return np.full(OBS, 0.5, np.float32), {}

    def step(self, action):
        self.t += 1
        return np.full(OBS, self.t / 30, np.float32), 1.0, self.t == self.end, self.t == 20 and self.end > 20, {}


@pytest.mark.parametrize("end, terminal_rows", [(7, [6, 13, 20]), (99, [])])
def test_only_a_terminated_episode_stores_done(end, terminal_rows):
    agent = TD3(config(learning_starts=100), OBS, ACT)
    agent.learn(Terminating(end), 21)
    assert np.flatnonzero(agent.buffer.done[:21]).tolist() == terminal_rows
    if end == 7:  # the stored s' of the last slot is the episode's real last observation
        np.testing.assert_allclose(agent.buffer.next_obs[6], 7 / 30)
        np.testing.assert_allclose(agent.buffer.obs[7], 0.5)

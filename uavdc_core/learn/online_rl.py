"""SAC and TD3 written for the behaviour agents' small networks: each read top to bottom beside its
paper (Haarnoja et al., 2018, with the tuned temperature; Fujimoto et al., 2018), with
stable-baselines3's conventions (``learn``, ``predict``, ``save``/``load``, the same knobs).

Why not SB3 itself (``behaviour.backend: sb3`` still trains with it). A SAC gradient step of SB3
on the cpu profile's 64 x 64 networks costs about 7 ms on one AVX512+AMX core, where the matmuls
of a SAC step take 1.7 ms (``benchmarks/bench_agents.py``); this one costs 3.5 ms. The rest is work these networks do not need:
three per-tensor Adam loops, the actor's loss back-propagated into the critics' weights only to
be zeroed, the policy's train/eval mode switched on every call. Here the losses of a step share
one backward pass and one fused Adam step (a single kernel over all tensors), the actor's gradient
passes through critics whose weights take none, the twin critics share the state's share of their
first layer (:class:`TwinQ`), and acting is one forward.

The actors are the offline baselines' (:class:`~uavdc_core.learn.baseline_algos.GaussianActor`, SAC-N's;
:class:`~uavdc_core.learn.networks.TanhActor`, TD3+BC's); the twin critics are :class:`TwinQ`. The
training reward is the scaled one (``ScaledReward``); the buffer keeps the environment's
``terminated`` as the TD target's done flag, so an episode cut at the horizon still bootstraps
(SB3's ``handle_timeout_termination``).

Where this differs from SB3 with the same knobs, on purpose or by simplicity:

* a step's losses share one backward pass, so the actor's loss sees the critics of before the
  step's update (the original SAC's simultaneous updates; SB3 updates the critics first);
* SAC's log sigma is clamped to [-5, 2] (SB3: [-20, 2]) and the tanh's log-Jacobian is exact
  (SB3 adds 1e-6 inside the log);
* the random warm-up actions of TD3 carry no exploration noise (SB3 adds it to them too);
* ``on_step`` runs after the step's updates (SB3's callbacks before them): a curve point or the
  half-budget checkpoint at step t includes the updates of step t;
* ``predict`` is deterministic unless told otherwise (SB3's default is stochastic; every caller here
  says which it wants).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch
from torch import nn

from .baseline_algos import GaussianActor, clipped_td_target
from .networks import TanhActor, frozen_copy, soft_update

__all__ = ["covered_data", "ReplayBuffer", "TwinQ", "AgentNetworks", "OffPolicyAgent", "SAC", "TD3", "AGENT_CLASSES"]

TARGET_POLICY_NOISE, TARGET_NOISE_CLIP = 0.2, 0.5
"""TD3's target policy smoothing (its paper's and SB3's values, in action units of [-1, 1])."""
OU_THETA, OU_DT = 0.15, 1e-2
"""The Ornstein-Uhlenbeck exploration noise's mean reversion and time step (SB3's values)."""


def covered_data(obs: torch.Tensor) -> torch.Tensor:
    """[s, c * d] (B, 2 + 3N): the observation s = [x, y, d (N), c (N)] and the data left on each
    covered device, a product an MLP finds hard to learn (``behaviour.features: covered_data``)."""
    n = (obs.shape[-1] - 2) // 2
    return torch.cat([obs, obs[..., 2:2 + n] * obs[..., 2 + n:]], dim=-1)


def feature_dim(obs_dim: int, features: str) -> int:
    """The networks' input width for the observation width ``obs_dim``."""
    return obs_dim + (obs_dim - 2) // 2 if features == "covered_data" else obs_dim


class ReplayBuffer:
    """The last ``capacity`` transitions (s, a, r, s', terminated) in preallocated arrays."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int):
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.act = np.zeros((capacity, act_dim), np.float32)
        self.rew = np.zeros(capacity, np.float32)
        self.done = np.zeros(capacity, np.float32)
        self.capacity, self.size, self.pos = int(capacity), 0, 0

    def add(self, obs, act, rew: float, next_obs, terminated: bool) -> None:
        i = self.pos
        self.obs[i], self.act[i], self.rew[i], self.next_obs[i], self.done[i] = obs, act, rew, next_obs, terminated
        self.pos = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch: int) -> tuple[torch.Tensor, ...]:
        """A minibatch drawn uniformly with replacement: (s, a, r, s', done) as tensors."""
        idx = rng.integers(0, self.size, size=batch)
        return tuple(torch.from_numpy(x[idx]) for x in (self.obs, self.act, self.rew, self.next_obs, self.done))


class TwinQ(nn.Module):
    """Twin critics Q_1, Q_2 (s, a) as one batched MLP (weights (2, in, out)) whose first layer is
    split into a state part and an action part: the state's projection, most of a critic's
    arithmetic at 302 inputs and 3 actions, is computed once and shared by Q(s, a) of the TD loss
    and Q(s, pi(s)) of the actor's loss."""

    def __init__(self, state_dim: int, act_dim: int, hidden: int, layers: int, n: int = 2):
        super().__init__()
        sizes = [hidden] * layers + [1]

        def uniform(shape, fan_in):  # nn.Linear's initialisation, per member
            bound = 1.0 / math.sqrt(fan_in)
            return nn.Parameter(torch.empty(shape).uniform_(-bound, bound))

        fan_in = state_dim + act_dim
        self.w_state = uniform((n, state_dim, hidden), fan_in)
        self.w_act = uniform((n, act_dim, hidden), fan_in)
        self.b_in = uniform((n, 1, hidden), fan_in)
        self.w = nn.ParameterList(uniform((n, i, o), i) for i, o in zip(sizes[:-1], sizes[1:]))
        self.b = nn.ParameterList(uniform((n, 1, o), i) for i, o in zip(sizes[:-1], sizes[1:]))

    def project(self, f: torch.Tensor) -> torch.Tensor:
        """The state's part of the first layer: (B, F) -> (n, B, H)."""
        return torch.matmul(f, self.w_state)

    def head(self, proj: torch.Tensor, a: torch.Tensor, detach: bool = False) -> torch.Tensor:
        """Q (n, B) from a state projection and actions (B, A); with ``detach`` no weight takes a
        gradient (the actor's loss trains the actor through them)."""
        w_act, b_in, ws, bs = self.w_act, self.b_in, list(self.w), list(self.b)
        if detach:
            w_act, b_in, ws, bs = w_act.detach(), b_in.detach(), [w.detach() for w in ws], [b.detach() for b in bs]
        x = torch.relu(torch.baddbmm(b_in + proj, a.expand(proj.shape[0], -1, -1), w_act))
        for i, (w, b) in enumerate(zip(ws, bs)):
            x = torch.baddbmm(b, x, w)
            if i < len(ws) - 1:
                x = torch.relu(x)
        return x.squeeze(-1)

    def forward(self, f: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
        return self.head(self.project(f), a)


class AgentNetworks(nn.Module):
    """Everything an agent trains, as one module: its state dict is a checkpoint (as SB3's policy
    holds actor, critics and targets). ``act`` is the policy on raw observations."""

    def __init__(self, algo: str, obs_dim: int, act_dim: int, net_arch: tuple[int, ...], features: str):
        super().__init__()
        if len(set(net_arch)) != 1:
            raise ValueError(f"net_arch must repeat one width for these networks, got {tuple(net_arch)}")
        hidden, layers, d = int(net_arch[0]), len(net_arch), feature_dim(obs_dim, features)
        self.algo, self.features, self.obs_dim, self.act_dim = algo, features, obs_dim, act_dim
        self.actor = GaussianActor(d, act_dim, hidden, layers) if algo == "sac" else TanhActor(d, act_dim, hidden, layers)
        self.critic = TwinQ(d, act_dim, hidden, layers)
        self.critic_target = frozen_copy(self.critic)
        if algo == "td3":
            self.actor_target = frozen_copy(self.actor)

    def features_of(self, obs: torch.Tensor) -> torch.Tensor:
        return covered_data(obs) if self.features == "covered_data" else obs

    def act(self, obs: torch.Tensor, deterministic: bool = True,
            generator: torch.Generator | None = None) -> torch.Tensor:
        """Actions (B, A) in [-1, 1] for raw observations (B, obs_dim)."""
        f = self.features_of(obs)
        if self.algo == "td3":
            return self.actor(f)
        return self.actor.mean_action(f) if deterministic else self.actor.sample(f, generator)[0]


class OffPolicyAgent:
    """The loop both algorithms share (SB3's off-policy loop): uniform random actions for the first
    ``learning_starts`` steps, then the exploring policy; every ``train_freq`` steps,
    ``gradient_steps`` updates on minibatches of the replay buffer."""

    algo = ""

    def __init__(self, cfg, obs_dim: int, act_dim: int, seed: int = 0, buffer: bool = True):
        self.cfg, self.seed, self.num_timesteps, self.n_updates = cfg, int(seed), 0, 0
        self.gamma = cfg.gamma_of(self.algo)
        with torch.random.fork_rng(devices=[]):  # the seed's initial weights; torch's own stream untouched
            torch.manual_seed(seed)
            self.policy = AgentNetworks(self.algo, obs_dim, act_dim, tuple(cfg.net_arch), cfg.features_of(self.algo))
        self.rng = np.random.default_rng(seed)  # minibatches and the random warm-up actions
        self.g = torch.Generator().manual_seed(seed)  # the algorithm's own noise
        self.buffer = ReplayBuffer(cfg.buffer_size if buffer else 1, obs_dim, act_dim)  # none to act only

    def adam(self, params) -> torch.optim.Adam:
        # The fused step: one kernel over the network's tensors instead of a loop of small ones.
        return torch.optim.Adam(params, lr=self.cfg.learning_rate, fused=True)

    # -- acting ------------------------------------------------------------------------------------
    @torch.no_grad()
    def predict(self, obs, state: Any = None, episode_start: Any = None, deterministic: bool = True):
        """SB3's ``predict`` for one observation (obs_dim,) or a batch (B, obs_dim); a stochastic
        SAC action draws from torch's global generator (what a seeded rollout fixes)."""
        x = np.asarray(obs, dtype=np.float32)
        if x.ndim not in (1, 2) or x.shape[-1] != self.policy.obs_dim:
            raise ValueError(f"obs must have shape ({self.policy.obs_dim},) or (B, {self.policy.obs_dim}), "
                             f"got {x.shape}")
        a = self.policy.act(torch.from_numpy(x).reshape(-1, x.shape[-1]), deterministic).clamp(-1.0, 1.0).numpy()
        return (a[0] if x.ndim == 1 else a), state

    def explore(self, obs: np.ndarray) -> np.ndarray:
        """The action of a training step."""
        raise NotImplementedError

    def end_episode(self) -> None:
        """Called when an episode of training ends."""

    # -- training ----------------------------------------------------------------------------------
    def learn(self, env, total_timesteps: int, on_step: Callable[["OffPolicyAgent"], None] | None = None
              ) -> "OffPolicyAgent":
        """Train for ``total_timesteps`` environment steps; ``on_step(self)`` after each of them."""
        cfg = self.cfg
        obs, _ = env.reset()
        for _ in range(int(total_timesteps)):
            if self.num_timesteps < cfg.learning_starts:
                action = self.rng.uniform(-1.0, 1.0, self.policy.act_dim).astype(np.float32)
            else:
                action = self.explore(obs)
            next_obs, reward, terminated, truncated, _ = env.step(action)
            self.buffer.add(obs, action, reward, next_obs, terminated)
            self.num_timesteps += 1
            if terminated or truncated:
                obs, _ = env.reset()
                self.end_episode()
            else:
                obs = next_obs
            if self.num_timesteps % cfg.train_freq == 0 and self.num_timesteps > cfg.learning_starts:
                for _ in range(cfg.gradient_steps):
                    self.n_updates += 1
                    self.update(*self.buffer.sample(self.rng, cfg.batch_size))
            if on_step is not None:
                on_step(self)
        return self

    def update(self, s, a, r, s2, d) -> None:
        """One gradient step on a minibatch."""
        raise NotImplementedError

    # -- checkpoints -------------------------------------------------------------------------------
    def save(self, path: str | Path) -> None:
        """The networks and what rebuilds them (a torch zip archive; the buffer is not kept)."""
        p = self.policy
        torch.save({"algo": self.algo, "obs_dim": p.obs_dim, "act_dim": p.act_dim, "seed": self.seed,
                    "config": self.cfg.to_dict(), "num_timesteps": self.num_timesteps,
                    "state": p.state_dict()}, Path(path))

    @staticmethod
    def load(path: str | Path) -> "OffPolicyAgent":
        """An agent saved by :meth:`save`, ready to act (its buffer empty)."""
        from .agents import BehaviourConfig

        saved = torch.load(Path(path), map_location="cpu", weights_only=False)
        cfg_dict = dict(saved["config"], net_arch=tuple(saved["config"]["net_arch"]))
        agent = AGENT_CLASSES[saved["algo"]](BehaviourConfig(**cfg_dict), saved["obs_dim"], saved["act_dim"],
                                             saved["seed"], buffer=False)
        agent.policy.load_state_dict(saved["state"])
        agent.num_timesteps = int(saved["num_timesteps"])
        return agent


class SAC(OffPolicyAgent):
    """Soft actor-critic with twin critics and a tuned temperature alpha (target entropy -|A|).

    The critics' TD loss, the actor's loss and the temperature's loss are summed and take one
    backward pass and one Adam step: the actor's loss sees the critics of before this step's
    update (the original SAC's simultaneous updates; SB3 updates the critics first)."""

    algo = "sac"

    def __init__(self, cfg, obs_dim: int, act_dim: int, seed: int = 0, buffer: bool = True):
        super().__init__(cfg, obs_dim, act_dim, seed, buffer)
        ent = cfg.ent_coef
        self.tune_alpha = isinstance(ent, str)  # "auto" (alpha starts at 1) or "auto_<init>"
        init = float(ent.split("_")[1]) if self.tune_alpha and "_" in ent else (1.0 if self.tune_alpha else float(ent))
        # A fixed alpha may be 0 (no entropy bonus), so it is kept as itself; a tuned one as its log.
        self.log_alpha = nn.Parameter(torch.tensor(math.log(init)), requires_grad=True) if self.tune_alpha else None
        self.fixed_alpha = torch.tensor(init)
        self.target_entropy = -float(act_dim) if cfg.target_entropy == "auto" else float(cfg.target_entropy)
        extra = [self.log_alpha] if self.tune_alpha else []
        self.opt = self.adam([*self.policy.actor.parameters(), *self.policy.critic.parameters(), *extra])

    @property
    def alpha(self) -> torch.Tensor:
        """The temperature of this step (no gradient)."""
        return self.log_alpha.detach().exp() if self.tune_alpha else self.fixed_alpha

    def explore(self, obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            a = self.policy.act(torch.from_numpy(np.asarray(obs, np.float32))[None], False, self.g)
        return a[0].numpy()

    def update(self, s, a, r, s2, d) -> None:
        p = self.policy
        f, f2 = p.features_of(s), p.features_of(s2)
        alpha = self.alpha
        # Critics: the soft TD target with the smaller of the twin target critics.
        with torch.no_grad():
            a2, logp2 = p.actor.sample(f2, self.g)
            y = clipped_td_target(p.critic_target(f2, a2), r, d, self.gamma, alpha * logp2)
        proj = p.critic.project(f)  # (2, B, H): the states' share of both critic terms
        loss = 0.5 * (p.critic.head(proj, a) - y).pow(2).mean(dim=1).sum()
        # Actor: maximise min_i Q_i(s, a ~ pi) + alpha H(pi(.|s)), through critics that take no gradient.
        pi, logp = p.actor.sample(f, self.g)
        loss = loss + (alpha * logp - p.critic.head(proj.detach(), pi, detach=True).min(dim=0).values).mean()
        # Temperature: drive the policy's entropy towards the target.
        if self.tune_alpha:
            loss = loss - (self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        self.opt.step()
        soft_update(p.critic_target, p.critic, self.cfg.tau)


class TD3(OffPolicyAgent):
    """Twin delayed DDPG: clipped double Q, target policy smoothing, the actor and the targets
    updated every ``td3_policy_delay`` critic updates; exploration adds Gaussian (or OU) noise.
    On an actor step the critics' and the actor's losses share one backward pass and Adam step."""

    algo = "td3"

    def __init__(self, cfg, obs_dim: int, act_dim: int, seed: int = 0, buffer: bool = True):
        super().__init__(cfg, obs_dim, act_dim, seed, buffer)
        self.opt = self.adam([*self.policy.actor.parameters(), *self.policy.critic.parameters()])
        self.ou = np.zeros(act_dim)

    def end_episode(self) -> None:
        self.ou[:] = 0.0

    def noise(self) -> np.ndarray:
        sigma = self.cfg.td3_sigma
        if self.cfg.td3_noise == "normal":
            return sigma * self.rng.standard_normal(self.policy.act_dim)
        self.ou += -OU_THETA * self.ou * OU_DT + sigma * math.sqrt(OU_DT) * self.rng.standard_normal(self.ou.shape)
        return self.ou.copy()

    def explore(self, obs: np.ndarray) -> np.ndarray:
        action, _ = self.predict(obs)
        return np.clip(action + self.noise(), -1.0, 1.0).astype(np.float32)

    def update(self, s, a, r, s2, d) -> None:
        p, cfg = self.policy, self.cfg
        f, f2 = p.features_of(s), p.features_of(s2)
        with torch.no_grad():
            noise = (torch.randn(a.shape, generator=self.g) * TARGET_POLICY_NOISE).clamp(-TARGET_NOISE_CLIP,
                                                                                       TARGET_NOISE_CLIP)
            a2 = (p.actor_target(f2) + noise).clamp(-1.0, 1.0)
            y = clipped_td_target(p.critic_target(f2, a2), r, d, self.gamma)
        proj = p.critic.project(f)
        loss = (p.critic.head(proj, a) - y).pow(2).mean(dim=1).sum()
        actor_step = self.n_updates % cfg.td3_policy_delay == 0
        if actor_step:  # the first critic's value of the actor's action, as in the paper
            loss = loss - p.critic.head(proj.detach(), p.actor(f), detach=True)[0].mean()
        self.opt.zero_grad(set_to_none=True)
        loss.backward()
        self.opt.step()
        if actor_step:
            soft_update(p.critic_target, p.critic, cfg.tau)
            soft_update(p.actor_target, p.actor, cfg.tau)


AGENT_CLASSES: dict[str, type[OffPolicyAgent]] = {"sac": SAC, "td3": TD3}

"""The three offline baselines' policies and updates, each learner read top to bottom next to its
paper: BC, TD3+BC (Fujimoto & Gu, 2021) and SAC-N (An et al., 2021).

A learner is built from the policy it trains, the config, the dimensions, the device and the one
generator of the run (batches and noise), and ``update(batch, step, log)`` does one gradient step on
a batch of normalised states; :func:`uavdc_core.learn.baselines.train_baseline` runs them.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from .networks import CriticEnsemble, TanhActor, frozen_copy, mlp, soft_update
from .torch_support import frozen

if TYPE_CHECKING:
    from .baselines import BaselineConfig

__all__ = ["ACTIVATIONS", "GaussianActor", "BaselinePolicy", "action_mse", "clipped_td_target", "critic_ensemble",
           "BCLearner", "TD3BCLearner", "SACNLearner", "LEARNER_CLASSES"]

ACTIVATIONS = {"mish": nn.Mish, "relu": nn.ReLU}
"""The critics' activations by config name (``baselines.critic_activation``)."""


# ---------------------------------------------------------------------------------------------
# Policies
# ---------------------------------------------------------------------------------------------
class GaussianActor(nn.Module):
    """SAC's policy: a = tanh(u), u ~ N(mu(s), sigma(s)^2), mu and log sigma from one MLP."""

    log_std_min, log_std_max = -5.0, 2.0  # the usual SAC bounds keep sigma in [7e-3, 7.4]

    def __init__(self, obs_dim: int, act_dim: int, hidden: int = 256, layers: int = 2):
        super().__init__()
        self.net = mlp(obs_dim, 2 * act_dim, hidden, layers)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mu, log_std = self.net(obs).chunk(2, dim=-1)  # (B, A) each
        return mu, log_std.clamp(self.log_std_min, self.log_std_max)

    def mean_action(self, obs: torch.Tensor) -> torch.Tensor:
        """The deterministic action tanh(mu(s)), used at evaluation."""
        return torch.tanh(self(obs)[0])

    def sample(self, obs: torch.Tensor, generator: torch.Generator | None = None
               ) -> tuple[torch.Tensor, torch.Tensor]:
        """A reparameterised sample a and its log-density log pi(a|s) (tanh change of variables)."""
        mu, log_std = self(obs)
        eps = torch.randn(mu.shape, generator=generator, device=mu.device, dtype=mu.dtype)
        u = mu + log_std.exp() * eps
        log_normal = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        # log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|.
        log_jacobian = (2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))).sum(-1)
        return torch.tanh(u), log_normal - log_jacobian  # (B, A), (B,)


class BaselinePolicy(nn.Module):
    """A trained baseline's policy with the SB3 ``predict`` interface.

    It holds the actor and the state statistics it was trained with, so raw observations go in:
    a = actor((s - mean) / std). ``kind`` is "tanh" (BC, TD3+BC) or "gaussian" (SAC-N).
    """

    def __init__(self, kind: str, obs_dim: int, act_dim: int, hidden: int, layers: int):
        super().__init__()
        if kind not in ("tanh", "gaussian"):
            raise ValueError(f"kind must be 'tanh' or 'gaussian', got {kind!r}")
        self.kind, self.obs_dim, self.act_dim = kind, int(obs_dim), int(act_dim)
        actor_cls = TanhActor if kind == "tanh" else GaussianActor
        self.actor = actor_cls(obs_dim, act_dim, hidden, layers)
        self.register_buffer("obs_mean", torch.zeros(obs_dim))
        self.register_buffer("obs_std", torch.ones(obs_dim))
        self._generator: torch.Generator | None = None

    def set_normalization(self, mean: np.ndarray, std: np.ndarray) -> None:
        self.obs_mean.copy_(torch.as_tensor(mean, dtype=torch.float32))
        self.obs_std.copy_(torch.as_tensor(std, dtype=torch.float32))

    def normalize(self, obs: torch.Tensor) -> torch.Tensor:
        return (obs - self.obs_mean) / self.obs_std

    def act_normalized(self, obs_n: torch.Tensor) -> torch.Tensor:
        """Deterministic action from already normalised states (what training sees)."""
        return self.actor(obs_n) if self.kind == "tanh" else self.actor.mean_action(obs_n)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.act_normalized(self.normalize(obs))

    @torch.no_grad()
    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style action for one observation (obs_dim,) or a batch (B, obs_dim).

        :param obs: raw observation(s) from the environment.
        :param state: unused (the policies are memoryless); returned unchanged.
        :param episode_start: unused.
        :param deterministic: SAC-N samples from its Gaussian when False; the tanh policies
            are deterministic either way.
        :return: (float32 action(s) in [-1, 1], ``state``).
        """
        x = np.asarray(obs, dtype=np.float32)
        if x.ndim not in (1, 2) or x.shape[-1] != self.obs_dim:
            raise ValueError(f"obs must have shape ({self.obs_dim},) or (B, {self.obs_dim}), "
                             f"got {x.shape}")
        device = self.obs_mean.device
        t = torch.as_tensor(x, device=device).reshape(-1, self.obs_dim)
        if deterministic or self.kind == "tanh":
            a = self(t)
        else:
            if self._generator is None:
                self._generator = torch.Generator(device=device).manual_seed(0)
            a, _ = self.actor.sample(self.normalize(t), self._generator)
        a = a.clamp(-1.0, 1.0).cpu().numpy().astype(np.float32)
        return (a[0] if x.ndim == 1 else a), state


# ---------------------------------------------------------------------------------------------
# What the learners share
# ---------------------------------------------------------------------------------------------
def action_mse(policy: BaselinePolicy, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
    """The action prediction error of Fig. 4 (a): mean over batch and action dims."""
    return F.mse_loss(policy.act_normalized(obs), act)


def clipped_td_target(q_next: torch.Tensor, reward: torch.Tensor, done: torch.Tensor,
                      gamma: float, alpha_logp: torch.Tensor | float = 0.0) -> torch.Tensor:
    """y = r + gamma (1 - done) (min_i Q'_i(s', a') - alpha log pi(a'|s')), with q_next (N, B).

    The minimum over the ensemble is TD3's clipped double Q (N = 2) and SAC-N's pessimism (N = 4).
    """
    return reward + gamma * (1.0 - done) * (q_next.min(dim=0).values - alpha_logp)


def critic_ensemble(cfg: BaselineConfig, obs_dim: int, act_dim: int, n: int) -> CriticEnsemble:
    """``n`` critics of the config's shape (``critic_hidden``, ``critic_layers``, ``critic_activation``)."""
    return CriticEnsemble(obs_dim, act_dim, n, cfg.critic_hidden, cfg.critic_layers,
                          ACTIVATIONS[cfg.critic_activation])


def _adam(params, lr: float) -> torch.optim.Adam:
    """Adam with its multi-tensor step: the per-tensor loop's arithmetic in fewer kernel launches,
    which is most of a small MLP's step."""
    return torch.optim.Adam(params, lr=lr, foreach=True)


# ---------------------------------------------------------------------------------------------
# The three learners
# ---------------------------------------------------------------------------------------------
class BCLearner:
    """Behaviour cloning: minimise E (pi(s) - a)^2 over the dataset."""

    policy_kind = "tanh"

    @staticmethod
    def n_critics(cfg: BaselineConfig) -> int:
        return 0

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.policy = policy
        self.opt = _adam(policy.actor.parameters(), cfg.actor_lr)
        self.critic = None

    def parameters(self) -> list[nn.Parameter]:
        return list(self.policy.actor.parameters())

    def update(self, b: dict[str, torch.Tensor], step: int, log: bool) -> dict[str, torch.Tensor]:
        loss = action_mse(self.policy, b["obs"], b["act"])
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        return {"losses/actor": loss.detach(), "losses/action_mse": loss.detach()} if log else {}


class TD3BCLearner:
    """TD3+BC (Fujimoto & Gu, 2021), Algorithm 1 of that paper with its two-line change."""

    policy_kind = "tanh"

    @staticmethod
    def n_critics(cfg: BaselineConfig) -> int:
        return 2

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.cfg, self.policy, self.g = cfg, policy, generator
        self.actor_target = frozen_copy(policy.actor)
        self.critic = critic_ensemble(cfg, obs_dim, act_dim, self.n_critics(cfg)).to(device)
        self.critic_target = frozen_copy(self.critic)
        self.actor_opt = _adam(policy.actor.parameters(), cfg.actor_lr)
        self.critic_opt = _adam(self.critic.parameters(), cfg.critic_lr)
        self._last_actor: dict[str, torch.Tensor] = {}

    def parameters(self) -> list[nn.Parameter]:
        return list(self.policy.actor.parameters()) + list(self.critic.parameters())

    def update(self, b: dict[str, torch.Tensor], step: int, log: bool) -> dict[str, torch.Tensor]:
        cfg = self.cfg
        s, a, r, s2, d = b["obs"], b["act"], b["rew"], b["next_obs"], b["done"]
        # Critic: clipped double Q with target policy smoothing.
        with torch.no_grad():
            noise = (torch.randn(a.shape, generator=self.g, device=a.device) * cfg.policy_noise
                     ).clamp(-cfg.noise_clip, cfg.noise_clip)
            a2 = (self.actor_target(s2) + noise).clamp(-1.0, 1.0)
            y = clipped_td_target(self.critic_target(s2, a2), r, d, cfg.gamma)  # (B,)
        q = self.critic(s, a)  # (2, B)
        critic_loss = (q - y).pow(2).mean(dim=1).sum()
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        # Delayed actor: maximise lambda Q1(s, pi(s)) while staying close to the data.
        if (step - 1) % cfg.policy_freq == 0:  # steps 1, 1 + d, ...: every logged row has an actor
            pi = self.policy.actor(s)
            with frozen(self.critic):  # the actor's gradient flows through it; its own would be dropped
                q_pi = self.critic.critics[0](s, pi)
            lmbda = cfg.td3_alpha / q_pi.abs().mean().detach()
            bc = F.mse_loss(pi, a)
            actor_loss = -lmbda * q_pi.mean() + bc
            self.actor_opt.zero_grad()
            actor_loss.backward()
            self.actor_opt.step()
            soft_update(self.actor_target, self.policy.actor, cfg.tau)
            soft_update(self.critic_target, self.critic, cfg.tau)
            # Logged rows between actor updates repeat the latest one.
            self._last_actor = {"losses/actor": actor_loss.detach(), "q/policy": q_pi.mean().detach(),
                                "td3_bc/lambda": lmbda}
        if not log:
            return {}
        with torch.no_grad():
            out = {"losses/critic": critic_loss.detach(), "q/mean": q.mean(),
                   "losses/action_mse": action_mse(self.policy, s, a)}
        return out | self._last_actor


class SACNLearner:
    """SAC-N (An et al., 2021): SAC with N critics and the minimum over all of them."""

    policy_kind = "gaussian"

    @staticmethod
    def n_critics(cfg: BaselineConfig) -> int:
        return cfg.n_critics

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.cfg, self.policy, self.g = cfg, policy, generator
        self.critic = critic_ensemble(cfg, obs_dim, act_dim, self.n_critics(cfg)).to(device)
        self.critic_target = frozen_copy(self.critic)
        self.actor_opt = _adam(policy.actor.parameters(), cfg.actor_lr)
        self.critic_opt = _adam(self.critic.parameters(), cfg.critic_lr)
        self.log_alpha = torch.tensor(math.log(cfg.init_temperature), device=device,
                                      requires_grad=cfg.auto_entropy)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.alpha_lr) if cfg.auto_entropy else None
        self.target_entropy = -float(act_dim) if cfg.target_entropy is None else float(cfg.target_entropy)

    def parameters(self) -> list[nn.Parameter | torch.Tensor]:
        extra = [self.log_alpha] if self.cfg.auto_entropy else []
        return list(self.policy.actor.parameters()) + list(self.critic.parameters()) + extra

    def update(self, b: dict[str, torch.Tensor], step: int, log: bool) -> dict[str, torch.Tensor]:
        cfg, actor = self.cfg, self.policy.actor
        s, a, r, s2, d = b["obs"], b["act"], b["rew"], b["next_obs"], b["done"]
        alpha = self.log_alpha.detach().exp()
        # Critics: soft TD target with the minimum over the N target critics.
        with torch.no_grad():
            a2, logp2 = actor.sample(s2, self.g)
            y = clipped_td_target(self.critic_target(s2, a2), r, d, cfg.gamma, alpha * logp2)
        q = self.critic(s, a)  # (N, B)
        critic_loss = (q - y).pow(2).mean(dim=1).sum()
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        # Actor: maximise min_i Q_i(s, a~pi) + alpha H(pi(.|s)).
        pi, logp = actor.sample(s, self.g)
        with frozen(self.critic):  # the actor's gradient flows through it; its own would be dropped
            q_pi = self.critic(s, pi).min(dim=0).values
        actor_loss = (alpha * logp - q_pi).mean()
        self.actor_opt.zero_grad()
        actor_loss.backward()
        self.actor_opt.step()
        # Temperature: drive the policy entropy towards the target.
        alpha_loss = None
        if self.alpha_opt is not None:
            alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
            self.alpha_opt.zero_grad()
            alpha_loss.backward()
            self.alpha_opt.step()
        soft_update(self.critic_target, self.critic, cfg.tau)
        if not log:
            return {}
        with torch.no_grad():
            out = {"losses/critic": critic_loss.detach(), "losses/actor": actor_loss.detach(),
                   "q/mean": q.mean(), "q/std": q.std(dim=0).mean(), "q/policy": q_pi.mean().detach(),
                   "sac_n/alpha": alpha, "sac_n/entropy": -logp.mean().detach(),
                   "losses/action_mse": action_mse(self.policy, s, a)}
            if alpha_loss is not None:
                out["losses/alpha"] = alpha_loss.detach()
        return out


LEARNER_CLASSES = {"bc": BCLearner, "td3_bc": TD3BCLearner, "sac_n": SACNLearner}
"""Each baseline's learner, by method name; its ``policy_kind`` and ``n_critics(cfg)`` say what it trains."""

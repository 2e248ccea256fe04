"""The classical offline RL baselines of Section V: BC, TD3+BC and SAC-N.

Each is trained from an :class:`~uavdc_core.data.offline_data.OfflineDataset` alone (its
``transitions()``); the environment is touched only through an optional evaluation callback,
which gives the learning curve of the paper's Fig. 4 (b). Every method logs
``losses/action_mse``, the squared error between the policy's (deterministic) action and the
dataset action on the batch: the "action prediction error" of Fig. 4 (a).

* **BC** -- behaviour cloning: a tanh MLP policy regressed onto the dataset actions (MSE).
* **TD3+BC** (Fujimoto & Gu, 2021) -- TD3 with twin critics, target policy smoothing and delayed
  actor updates, whose actor minimises -lambda Q(s, pi(s)) + (pi(s) - a)^2 with
  lambda = alpha / mean |Q| (detached), alpha = 2.5, on states normalised by the dataset's
  mean and standard deviation.
* **SAC-N** (An et al., 2021) -- SAC with an ensemble of N critics (N = 4 in the paper) and the
  minimum over the ensemble in both the TD target and the actor objective, a tanh-squashed
  Gaussian actor and automatic entropy tuning; it acts with the mean action when evaluated.

One entry point, :func:`train_baseline`; the result, :class:`TrainedBaseline`, holds the last
checkpoint (never the best of training) and round-trips through ``state_dict`` / ``save``.
"""
from __future__ import annotations

import contextlib
import copy
import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from ..checks import Checked, choice, flag, integer, number, spec
from ..data.offline_data import OfflineDataset
from .networks import CriticEnsemble, TanhActor, frozen_copy, mlp, soft_update

__all__ = ["BASELINES", "BaselineConfig", "GaussianActor", "BaselinePolicy", "TrainedBaseline",
           "train_baseline"]

BASELINES = ("bc", "td3_bc", "sac_n")
_DEVICES = ("auto", "cpu", "cuda")
_ACTIVATIONS = {"mish": nn.Mish, "relu": nn.ReLU}


@dataclass(frozen=True)
class BaselineConfig(Checked):
    """Knobs of the three baselines. Defaults follow the original papers (TD3+BC, SAC-N) and the
    paper's critic (three layers of 512 Mish units); the ``baselines`` profile section scales them."""

    SECTION = "baselines"

    steps: int = spec(1_000_000, integer(1))
    """Gradient steps (one batch each)."""
    batch_size: int = spec(256, integer(1))
    """Transitions per batch, sampled uniformly with replacement."""
    actor_lr: float = spec(3e-4, number(0, low_open=True))
    """Adam learning rate of the policy."""
    critic_lr: float = spec(3e-4, number(0, low_open=True))
    """Adam learning rate of the critics (TD3+BC, SAC-N)."""
    gamma: float = spec(0.99, number(0, 1, high_open=True))
    """Discount factor of the TD targets."""
    tau: float = spec(0.005, number(0, 1, low_open=True))
    """Soft-update coefficient rho of the target networks, eq. (26)."""
    actor_hidden: int = spec(256, integer(1))
    """Width of the policy MLP's hidden layers."""
    actor_layers: int = spec(2, integer(1))
    """Hidden layers of the policy MLP."""
    critic_hidden: int = spec(512, integer(1))
    """Width of every critic's hidden layers (the paper's critics: 512)."""
    critic_layers: int = spec(3, integer(1))
    """Hidden layers of every critic (the paper's critics: 3)."""
    critic_activation: str = spec("mish", choice(*_ACTIVATIONS))
    """Activation of the critics: "mish" (the paper's) or "relu" (TD3+BC's original)."""
    normalize_states: bool = spec(True, flag())
    """Standardise states with the dataset's mean and std (TD3+BC does; the policy keeps the
    statistics and applies them at inference)."""
    norm_eps: float = spec(1e-3, number(0, low_open=True))
    """Added to the state std, as in TD3+BC, so constant features do not divide by zero."""
    reward_scale: float = spec(100.0, number(0, low_open=True))
    """Rewards are multiplied by this in the TD targets. Slot efficiencies are ~1e-2 MB/J, far
    below the ~1 per step that SAC's temperature (which starts at 1) and Adam's learning rates
    are tuned for; TD3+BC is invariant to it (lambda divides by mean |Q|), BC ignores rewards."""
    td3_alpha: float = spec(2.5, number(0))
    """TD3+BC's alpha: lambda = alpha / mean |Q| weighs the Q term against the BC term."""
    policy_noise: float = spec(0.2, number(0))
    """TD3 target policy smoothing: std of the Gaussian noise added to the target action."""
    noise_clip: float = spec(0.5, number(0))
    """TD3 target policy smoothing: the noise is clipped to [-noise_clip, noise_clip]."""
    policy_freq: int = spec(2, integer(1))
    """TD3 delayed updates: actor and targets are updated every ``policy_freq`` critic steps."""
    n_critics: int = spec(4, integer(1))
    """SAC-N's ensemble size N (the paper uses four critics)."""
    alpha_lr: float = spec(3e-4, number(0, low_open=True))
    """Adam learning rate of SAC-N's log entropy temperature."""
    init_temperature: float = spec(1.0, number(0, low_open=True))
    """SAC-N's initial entropy temperature alpha (the fixed one when ``auto_entropy`` is off)."""
    auto_entropy: bool = spec(True, flag())
    """Tune SAC-N's temperature towards ``target_entropy`` (Haarnoja et al., 2018)."""
    target_entropy: float | None = spec(None, number(optional=True))
    """SAC-N's target entropy; None means -dim(action) = -3."""
    eval_every: int = spec(5000, integer(1))
    """Steps between calls of the evaluation callback (also called after the last step)."""
    log_every: int = spec(1, integer(1))
    """Steps between logged rows of the training metrics."""
    device: str = spec("cpu", choice(*_DEVICES))
    """"cpu", "cuda" or "auto" (cuda when available)."""
    torch_threads: int = spec(1, integer(1))
    """torch threads of the job (part of its key: results depend on the thread count)."""

    # Fields only some methods read: the others' cache keys leave them out (changing SAC-N's
    # n_critics retrains SAC-N alone). A field not listed here counts for every method.
    ONLY = {"critic_lr": ("td3_bc", "sac_n"), "gamma": ("td3_bc", "sac_n"), "tau": ("td3_bc", "sac_n"),
            "critic_hidden": ("td3_bc", "sac_n"), "critic_layers": ("td3_bc", "sac_n"),
            "critic_activation": ("td3_bc", "sac_n"), "reward_scale": ("td3_bc", "sac_n"),
            "td3_alpha": ("td3_bc",), "policy_noise": ("td3_bc",), "noise_clip": ("td3_bc",),
            "policy_freq": ("td3_bc",), "n_critics": ("sac_n",), "alpha_lr": ("sac_n",),
            "init_temperature": ("sac_n",), "auto_entropy": ("sac_n",), "target_entropy": ("sac_n",)}

    def for_method(self, method: str) -> dict[str, Any]:
        """The fields that determine ``method``'s model (its part of a cache key)."""
        return {k: v for k, v in dataclasses.asdict(self).items() if method in self.ONLY.get(k, (method,))}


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
# The three learners: each reads top to bottom next to its paper.
# ---------------------------------------------------------------------------------------------
def _mse(policy: BaselinePolicy, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
    """The action prediction error of Fig. 4 (a): mean over batch and action dims."""
    return F.mse_loss(policy.act_normalized(obs), act)


def _clipped_td_target(q_next: torch.Tensor, reward: torch.Tensor, done: torch.Tensor,
                       gamma: float, alpha_logp: torch.Tensor | float = 0.0) -> torch.Tensor:
    """y = r + gamma (1 - done) (min_i Q'_i(s', a') - alpha log pi(a'|s')), with q_next (N, B).

    The minimum over the ensemble is TD3's clipped double Q (N = 2) and SAC-N's pessimism (N = 4).
    """
    return reward + gamma * (1.0 - done) * (q_next.min(dim=0).values - alpha_logp)


@contextlib.contextmanager
def _frozen(module: nn.Module):
    """The actor's gradient flows through the critic, but the critic's own weight gradients
    would be thrown away (its optimiser zeroes them): do not compute them."""
    module.requires_grad_(False)
    try:
        yield module
    finally:
        module.requires_grad_(True)


def _adam(params, lr: float) -> torch.optim.Adam:
    """Adam with its multi-tensor step: the per-tensor loop's arithmetic (bit-identical parameters
    after 600 steps of BC, TD3+BC and SAC-N), and TD3+BC trains ~15 % faster."""
    return torch.optim.Adam(params, lr=lr, foreach=True)


class _BC:
    """Behaviour cloning: minimise E (pi(s) - a)^2 over the dataset."""

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.policy = policy
        self.opt = _adam(policy.actor.parameters(), cfg.actor_lr)
        self.critic = None

    def parameters(self) -> list[nn.Parameter]:
        return list(self.policy.actor.parameters())

    def update(self, b: dict[str, torch.Tensor], step: int, log: bool) -> dict[str, torch.Tensor]:
        loss = _mse(self.policy, b["obs"], b["act"])
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        return {"losses/actor": loss.detach(), "losses/action_mse": loss.detach()} if log else {}


class _TD3BC:
    """TD3+BC (Fujimoto & Gu, 2021), Algorithm 1 of that paper with its two-line change."""

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.cfg, self.policy, self.g = cfg, policy, generator
        self.actor_target = frozen_copy(policy.actor)
        self.critic = CriticEnsemble(obs_dim, act_dim, 2, cfg.critic_hidden, cfg.critic_layers,
                                     _ACTIVATIONS[cfg.critic_activation]).to(device)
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
            y = _clipped_td_target(self.critic_target(s2, a2), r, d, cfg.gamma)  # (B,)
        q = self.critic(s, a)  # (2, B)
        critic_loss = (q - y).pow(2).mean(dim=1).sum()
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        # Delayed actor: maximise lambda Q1(s, pi(s)) while staying close to the data.
        if (step - 1) % cfg.policy_freq == 0:  # steps 1, 1 + d, ...: every logged row has an actor
            pi = self.policy.actor(s)
            with _frozen(self.critic):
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
                   "losses/action_mse": _mse(self.policy, s, a)}
        return out | self._last_actor


class _SACN:
    """SAC-N (An et al., 2021): SAC with N critics and the minimum over all of them."""

    def __init__(self, policy: BaselinePolicy, cfg: BaselineConfig, obs_dim: int, act_dim: int,
                 device: torch.device, generator: torch.Generator):
        self.cfg, self.policy, self.g = cfg, policy, generator
        self.critic = CriticEnsemble(obs_dim, act_dim, cfg.n_critics, cfg.critic_hidden,
                                     cfg.critic_layers, _ACTIVATIONS[cfg.critic_activation]).to(device)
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
            y = _clipped_td_target(self.critic_target(s2, a2), r, d, cfg.gamma, alpha * logp2)
        q = self.critic(s, a)  # (N, B)
        critic_loss = (q - y).pow(2).mean(dim=1).sum()
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        # Actor: maximise min_i Q_i(s, a~pi) + alpha H(pi(.|s)).
        pi, logp = actor.sample(s, self.g)
        with _frozen(self.critic):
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
                   "losses/action_mse": _mse(self.policy, s, a)}
            if alpha_loss is not None:
                out["losses/alpha"] = alpha_loss.detach()
        return out


_LEARNERS = {"bc": _BC, "td3_bc": _TD3BC, "sac_n": _SACN}
_POLICY_KIND = {"bc": "tanh", "td3_bc": "tanh", "sac_n": "gaussian"}


# ---------------------------------------------------------------------------------------------
# Result and entry point
# ---------------------------------------------------------------------------------------------
@dataclass
class TrainedBaseline:
    """A trained baseline: the last checkpoint's policy (and critics), its logs and its curve."""

    name: str
    config: BaselineConfig
    seed: int
    policy: BaselinePolicy
    log: dict[str, np.ndarray]
    """Training metrics, one row per ``log_every`` steps; ``log["step"]`` is the step index."""
    curve: tuple[np.ndarray, np.ndarray] | None
    """(steps, evaluation returns) from the evaluation callback, or None without one."""
    wall_s: float
    """Seconds spent training, evaluation callbacks excluded."""
    n_trainable: int
    """Parameters trained: actor, critics and (SAC-N) the log temperature."""
    critic: CriticEnsemble | None = None
    """The trained critics (TD3+BC: 2, SAC-N: N), for diagnostics; None for BC."""
    half_policy: dict[str, torch.Tensor] | None = None
    """The policy's tensors at half the steps (the budget check's checkpoint); not saved."""

    def at_half(self) -> "TrainedBaseline":
        """This baseline with the policy it had at half its steps (logs and curve unchanged)."""
        if self.half_policy is None:
            raise ValueError("no half-budget checkpoint was kept")
        policy = copy.deepcopy(self.policy)
        policy.load_state_dict(self.half_policy)
        return dataclasses.replace(self, policy=policy, critic=None, half_policy=None)

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Shortcut for ``self.policy.predict``."""
        return self.policy.predict(obs, state, episode_start, deterministic)

    def state_dict(self) -> dict[str, Any]:
        """Tensors, numbers and strings only, so ``torch.load(weights_only=True)`` reads it."""
        return {
            "name": self.name, "config": dataclasses.asdict(self.config), "seed": self.seed,
            "obs_dim": self.policy.obs_dim, "act_dim": self.policy.act_dim,
            "policy": self.policy.state_dict(),
            "critic": None if self.critic is None else self.critic.state_dict(),
            "log": {k: torch.from_numpy(np.ascontiguousarray(v)) for k, v in self.log.items()},
            "curve": None if self.curve is None else [torch.from_numpy(np.asarray(c)) for c in self.curve],
            "wall_s": float(self.wall_s), "n_trainable": int(self.n_trainable),
        }

    @classmethod
    def load_state_dict(cls, sd: dict[str, Any]) -> "TrainedBaseline":
        """Rebuild a TrainedBaseline (policy included) from :meth:`state_dict`, without training."""
        name = sd["name"]
        if name not in BASELINES:
            raise ValueError(f"name must be one of {BASELINES}, got {name!r}")
        cfg = BaselineConfig(**sd["config"])
        policy = BaselinePolicy(_POLICY_KIND[name], sd["obs_dim"], sd["act_dim"], cfg.actor_hidden,
                                cfg.actor_layers)
        policy.load_state_dict(sd["policy"])
        policy.eval()
        critic = None
        if sd.get("critic") is not None:
            n = 2 if name == "td3_bc" else cfg.n_critics
            critic = CriticEnsemble(sd["obs_dim"], sd["act_dim"], n, cfg.critic_hidden, cfg.critic_layers,
                                    _ACTIVATIONS[cfg.critic_activation])
            critic.load_state_dict(sd["critic"])
            critic.requires_grad_(False)
        log = {k: v.numpy() for k, v in sd["log"].items()}
        curve = None if sd["curve"] is None else tuple(c.numpy() for c in sd["curve"])
        return cls(name, cfg, int(sd["seed"]), policy, log, curve, float(sd["wall_s"]),
                   int(sd["n_trainable"]), critic)

    def save(self, path: str | Path) -> None:
        torch.save(self.state_dict(), Path(path))

    @classmethod
    def load(cls, path: str | Path) -> "TrainedBaseline":
        return cls.load_state_dict(torch.load(Path(path), map_location="cpu", weights_only=True))


def _resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ValueError("baselines.device is 'cuda' but no CUDA device is available; use 'cpu' or 'auto'")
    return torch.device(name)


def _checked_inputs(name: str, dataset: OfflineDataset, cfg: BaselineConfig | None
                    ) -> tuple[BaselineConfig, dict[str, np.ndarray]]:
    """The config (defaults for None) and the dataset's transitions, or an error naming the input."""
    if name not in BASELINES:
        raise ValueError(f"name must be one of {BASELINES}, got {name!r}")
    cfg = BaselineConfig() if cfg is None else cfg
    if not isinstance(cfg, BaselineConfig):
        raise ValueError(f"cfg must be a BaselineConfig, got {type(cfg).__name__}")
    if not isinstance(dataset, OfflineDataset):
        raise ValueError(f"dataset must be an OfflineDataset, got {type(dataset).__name__}")
    tr = dataset.transitions()
    if len(tr["rewards"]) == 0:
        raise ValueError("dataset must hold at least one transition")
    return cfg, tr


@torch.no_grad()
def _on_device(tr: dict[str, np.ndarray], policy: BaselinePolicy, reward_scale: float,
               device: torch.device) -> dict[str, torch.Tensor]:
    """The whole dataset on the device, states normalised once (s and s' alike), rewards scaled."""
    def tensor(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(np.asarray(x, dtype=np.float32), device=device)

    return {"obs": policy.normalize(tensor(tr["observations"])), "act": tensor(tr["actions"]),
            "rew": tensor(tr["rewards"]) * reward_scale,
            "next_obs": policy.normalize(tensor(tr["next_observations"])), "done": tensor(tr["dones"])}


def _log_arrays(rows: list[dict[str, torch.Tensor | float]]) -> dict[str, np.ndarray]:
    """Logged rows as one array per metric (NaN where a row lacks it)."""
    keys = sorted({k for row in rows for k in row})
    return {k: np.array([float(row.get(k, math.nan)) for row in rows], dtype=np.int64 if k == "step" else np.float64)
            for k in keys}


def train_baseline(name: str, dataset: OfflineDataset, cfg: BaselineConfig | None = None, seed: int = 0,
                   eval_fn: Callable[[BaselinePolicy], float] | None = None) -> TrainedBaseline:
    """Train one offline baseline from ``dataset`` alone and return its last checkpoint.

    :param name: "bc", "td3_bc" or "sac_n".
    :param dataset: the offline dataset (its ``transitions()`` are the training data).
    :param cfg: the knobs; None means :class:`BaselineConfig` defaults.
    :param seed: seeds torch (initialisation, batches, noise): the same seed gives the same
        numbers on the same device.
    :param eval_fn: optional ``eval_fn(policy) -> float`` (e.g. the mean of
        :func:`uavdc_core.sim.evaluation.evaluate`), called every ``cfg.eval_every`` steps and after
        the last one; its values form ``curve``.
    :return: the :class:`TrainedBaseline`. Its ``log`` holds ``step``, ``losses/action_mse``
        and ``losses/actor`` for every method; TD3+BC adds ``losses/critic``, ``q/mean``
        (Q of the dataset actions), ``q/policy`` and ``td3_bc/lambda`` (the actor entries
        repeat the latest delayed update); SAC-N adds ``losses/critic``, ``losses/alpha``,
        ``q/mean``, ``q/std`` (ensemble spread), ``q/policy`` (min over the ensemble),
        ``sac_n/alpha`` and ``sac_n/entropy``. Q values are in units of ``reward_scale`` x MB/J.
    """
    cfg, tr = _checked_inputs(name, dataset, cfg)
    device = _resolve_device(cfg.device)
    torch.manual_seed(seed)
    np.random.seed(seed)
    g = torch.Generator(device=device).manual_seed(int(seed))

    obs_dim, act_dim = dataset.obs_dim, dataset.act_dim
    policy = BaselinePolicy(_POLICY_KIND[name], obs_dim, act_dim, cfg.actor_hidden, cfg.actor_layers)
    if cfg.normalize_states:
        mean = tr["observations"].mean(0)
        std = tr["observations"].std(0) + cfg.norm_eps
        policy.set_normalization(mean, std)
    policy.to(device)
    learner = _LEARNERS[name](policy, cfg, obs_dim, act_dim, device, g)

    data = _on_device(tr, policy, cfg.reward_scale, device)
    n = len(tr["rewards"])

    rows: list[dict[str, torch.Tensor | float]] = []
    half_policy = None
    curve_steps: list[int] = []
    curve_returns: list[float] = []
    train_s = 0.0

    def evaluate_now(step: int) -> None:
        curve_steps.append(step)
        curve_returns.append(float(eval_fn(policy)))

    t0 = time.perf_counter()
    for step in range(1, cfg.steps + 1):
        idx = torch.randint(n, (cfg.batch_size,), generator=g, device=device)
        batch = {k: v[idx] for k, v in data.items()}
        log = step % cfg.log_every == 0 or step == 1 or step == cfg.steps
        out = learner.update(batch, step, log)
        if log:
            rows.append({"step": step, **out})
        if step == cfg.steps // 2:
            half_policy = {k: v.detach().cpu().clone() for k, v in policy.state_dict().items()}
        if eval_fn is not None and (step % cfg.eval_every == 0 or step == cfg.steps):
            train_s += time.perf_counter() - t0
            evaluate_now(step)
            t0 = time.perf_counter()
    train_s += time.perf_counter() - t0

    log_arrays = _log_arrays(rows)
    n_trainable = int(sum(p.numel() for p in learner.parameters()))
    policy = policy.cpu().eval()
    critic = None
    if learner.critic is not None:
        critic = learner.critic.cpu().eval()
        critic.requires_grad_(False)
    curve = None if eval_fn is None else (np.array(curve_steps, np.int64), np.array(curve_returns))
    return TrainedBaseline(name, cfg, int(seed), policy, log_arrays, curve, train_s, n_trainable, critic,
                           half_policy)


# -- the learner interface of the experiments (uavdc_core.pipeline.experiments.LEARNERS) ---------------------
def train_job(method: str, cfg: BaselineConfig, inputs, folder: Path) -> dict[str, Any]:
    """Train one baseline on ``inputs.dataset``; its last and half-budget policies go to ``folder``."""
    model = train_baseline(method, inputs.dataset, cfg, seed=inputs.seed, eval_fn=inputs.eval_fn)
    model.save(folder / "model.pt")
    if model.half_policy is not None:
        model.at_half().save(folder / "model_half.pt")
    steps, returns = model.curve if model.curve is not None else (np.zeros(0), np.zeros(0))
    return {"wall_s": model.wall_s, "n_trainable": model.n_trainable, "n_total": model.n_trainable,
            "curve": {"steps": steps.tolist(), "returns": returns.tolist()},
            "log": {k: v.tolist() for k, v in model.log.items()}, "info": {}}


def load_job(folder: Path, checkpoint: str = "last") -> TrainedBaseline:
    from ..checks import checkpoint_file
    return TrainedBaseline.load(checkpoint_file(folder, checkpoint, {"last": "model.pt", "half": "model_half.pt"}))

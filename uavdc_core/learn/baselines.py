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
checkpoint (never the best of training) and round-trips through ``state_dict`` / ``save``. The
policies and the three learners' updates are :mod:`uavdc_core.learn.baseline_algos`'.
"""
from __future__ import annotations

import copy
import dataclasses
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch

from ..checks import Checked, choice, flag, integer, number, spec
from ..data.offline_data import OfflineDataset
from .baseline_algos import ACTIVATIONS, LEARNER_CLASSES, BaselinePolicy, GaussianActor, critic_ensemble  # noqa: F401
from .networks import CriticEnsemble
from .torch_support import resolve_device

__all__ = ["BASELINES", "BaselineConfig", "GaussianActor", "BaselinePolicy", "TrainedBaseline",
           "train_baseline", "train_job", "load_job"]

BASELINES = ("bc", "td3_bc", "sac_n")
_DEVICES = ("auto", "cpu", "cuda")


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
    critic_activation: str = spec("mish", choice(*ACTIVATIONS))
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
    # n_critics retrains SAC-N alone; uavdc_core.pipeline.registry.Learner.own_config reads the
    # table). A field not listed here counts for every method.
    ONLY = {"critic_lr": ("td3_bc", "sac_n"), "gamma": ("td3_bc", "sac_n"), "tau": ("td3_bc", "sac_n"),
            "critic_hidden": ("td3_bc", "sac_n"), "critic_layers": ("td3_bc", "sac_n"),
            "critic_activation": ("td3_bc", "sac_n"), "reward_scale": ("td3_bc", "sac_n"),
            "td3_alpha": ("td3_bc",), "policy_noise": ("td3_bc",), "noise_clip": ("td3_bc",),
            "policy_freq": ("td3_bc",), "n_critics": ("sac_n",), "alpha_lr": ("sac_n",),
            "init_temperature": ("sac_n",), "auto_entropy": ("sac_n",), "target_entropy": ("sac_n",)}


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
        learner = LEARNER_CLASSES[name]
        policy = BaselinePolicy(learner.policy_kind, sd["obs_dim"], sd["act_dim"], cfg.actor_hidden,
                                cfg.actor_layers)
        policy.load_state_dict(sd["policy"])
        policy.eval()
        critic = None
        if sd.get("critic") is not None:
            critic = critic_ensemble(cfg, sd["obs_dim"], sd["act_dim"], learner.n_critics(cfg))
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
    device = resolve_device(cfg.device, BaselineConfig.field_name("device"))
    torch.manual_seed(seed)
    np.random.seed(seed)
    g = torch.Generator(device=device).manual_seed(int(seed))
    learner_class = LEARNER_CLASSES[name]
    policy = BaselinePolicy(learner_class.policy_kind, dataset.obs_dim, dataset.act_dim, cfg.actor_hidden,
                            cfg.actor_layers)
    if cfg.normalize_states:
        policy.set_normalization(tr["observations"].mean(0), tr["observations"].std(0) + cfg.norm_eps)
    policy.to(device)
    learner = learner_class(policy, cfg, dataset.obs_dim, dataset.act_dim, device, g)
    data = _on_device(tr, policy, cfg.reward_scale, device)
    run = _run_steps(learner, data, cfg, g, device, eval_fn)
    n_trainable = int(sum(p.numel() for p in learner.parameters()))
    critic = None
    if learner.critic is not None:
        critic = learner.critic.cpu().eval()
        critic.requires_grad_(False)
    return TrainedBaseline(name, cfg, int(seed), policy.cpu().eval(), _log_arrays(run.rows), run.curve(eval_fn),
                           run.train_s, n_trainable, critic, run.half_policy)


@dataclass
class _Run:
    """What the training steps leave: the logged rows, the policy at half the steps, the learning
    curve and the seconds spent training (evaluations excluded)."""

    rows: list[dict[str, torch.Tensor | float]] = field(default_factory=list)
    half_policy: dict[str, torch.Tensor] | None = None
    curve_steps: list[int] = field(default_factory=list)
    curve_returns: list[float] = field(default_factory=list)
    train_s: float = 0.0

    def curve(self, eval_fn) -> tuple[np.ndarray, np.ndarray] | None:
        return None if eval_fn is None else (np.array(self.curve_steps, np.int64), np.array(self.curve_returns))


def _run_steps(learner, data: dict[str, torch.Tensor], cfg: BaselineConfig, g: torch.Generator,
               device: torch.device, eval_fn: Callable[[BaselinePolicy], float] | None) -> _Run:
    """``cfg.steps`` updates on uniform batches drawn (with replacement) from ``g``; the clock stops
    while ``eval_fn`` scores the policy."""
    run, policy = _Run(), learner.policy
    n = len(data["rew"])
    t0 = time.perf_counter()
    for step in range(1, cfg.steps + 1):
        idx = torch.randint(n, (cfg.batch_size,), generator=g, device=device)
        batch = {k: v[idx] for k, v in data.items()}
        log = step % cfg.log_every == 0 or step == 1 or step == cfg.steps
        out = learner.update(batch, step, log)
        if log:
            run.rows.append({"step": step, **out})
        if step == cfg.steps // 2:
            run.half_policy = {k: v.detach().cpu().clone() for k, v in policy.state_dict().items()}
        if eval_fn is not None and (step % cfg.eval_every == 0 or step == cfg.steps):
            run.train_s += time.perf_counter() - t0
            run.curve_steps.append(step)
            run.curve_returns.append(float(eval_fn(policy)))
            t0 = time.perf_counter()
    run.train_s += time.perf_counter() - t0
    return run


# -- the learner interface of the experiments (uavdc_core.pipeline.registry.MLP_BASELINES) ------------------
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
    """The baseline of a :func:`train_job` entry at ``checkpoint`` ("last" or "half")."""
    from ..checks import checkpoint_file
    return TrainedBaseline.load(checkpoint_file(folder, checkpoint, {"last": "model.pt", "half": "model_half.pt"}))

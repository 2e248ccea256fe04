"""Training (Algorithm 2) and inference (Algorithm 3) of the three decision transformers.

* ``"dt"`` -- the decision transformer with a randomly initialised backbone of the same
  architecture, every parameter trained, DT loss only;
* ``"llm_dt"`` -- a pre-trained causal LM, frozen and adapted with LoRA, DT loss only;
* ``"llm_crdt"`` -- ``llm_dt`` plus critic regularisation: twin critics learn n-step TD targets
  inside the context window (eqs. 23-24) and the DT loss subtracts lambda Q_phi1(s_i, a^_i)
  (eq. 25); target critics and a target DT follow by soft updates (eq. 26).

Each training step samples B segments of K steps (Algorithm 2): a random episode, a random end
slot t_e, the K steps ending there, left-padded when t_e < K. Losses are means over the real
(unpadded) steps of the batch, so the paper's sums over one window keep their relative weight
lambda whatever B and K are.

One "epoch" of the paper (1000 of them) is read as one pass over the trajectories: E / B
batches (1000 / 128, i.e. 8), hence the paper profile's 8000 steps.
"""
from __future__ import annotations

import copy
import json
import time
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch
from torch import nn

from ..checks import Checked, choice, integer, number, spec, text
from ..provenance import PRECISIONS, resolve_precision, warn_if_emulated
from .backbones import BackboneInfo, apply_lora, backbone_family, load_backbone
from ..data.offline_data import OfflineDataset
from .dt import DecisionTransformer
from .networks import CriticEnsemble, soft_update

__all__ = ["METHODS", "LOG_KEYS", "WARMUP_KEY", "DTConfig", "TrainedDT", "DTController", "CRDTLearner", "WeightAverage", "train_dt",
           "build_dt", "sample_segments", "discounted_returns", "n_step_td_targets", "count_parameters"]

METHODS = ("dt", "llm_dt", "llm_crdt")
LAM_MODES = ("literal", "normalised")
_TOKEN_EMBEDDINGS = ("wte.weight", "embed_tokens.weight")  # never used: we feed inputs_embeds


@dataclass(frozen=True)
class DTConfig(Checked):
    """Knobs of the decision transformers; defaults are the paper's (Section V)."""

    SECTION = "dt"

    backbone: str = spec("smollm2", text())
    """'smollm2' (embedded), 'gpt2' ... 'gpt2-xl' (the paper uses gpt2; needs local weights),
    'random[:name]' or a folder. Method 'dt' always uses this architecture with random weights."""
    n_layers: int | None = spec(None, integer(1, optional=True))
    """Keep the first n_layers transformer blocks (None: all)."""
    lora_rank: int | str = spec(16, integer(0, also=("full",)))
    """LoRA rank r; 0 = frozen backbone, no adapters; 'full' = full fine-tuning. Ignored by 'dt'."""
    lora_alpha: float = spec(32.0, number(0, low_open=True))
    """LoRA scaling alpha (W + alpha / r B A)."""
    context_len: int = spec(20, integer(1))
    """Context length K (steps; the backbone sees 3K tokens)."""
    batch_size: int = spec(128, integer(1))
    """Segments per batch B."""
    steps: int = spec(8000, integer(1))
    """Gradient steps (1000 epochs x E / B = 1000 / 128 batches)."""
    lr: float = spec(1e-5, number(0, low_open=True))
    """AdamW learning rate of the DT (encoder, decoder and, unless lr_backbone, the backbone part)."""
    lr_backbone: float | None = spec(None, number(0, low_open=True, optional=True))
    """Separate learning rate of the trainable backbone part (LoRA adapters or all weights)."""
    critic_lr: float = spec(1e-5, number(0, low_open=True))
    """AdamW learning rate of the critics."""
    weight_decay: float = spec(1e-4, number(0))
    """AdamW weight decay of the DT (the critics use none)."""
    grad_clip: float = spec(0.25, number(0, low_open=True))
    """Clip the global gradient norm of each optimiser's parameters (the original DT's 0.25)."""
    warmup_steps: int = spec(0, integer(0))
    """Linear learning-rate warm-up of the DT."""
    gamma: float = spec(0.99, number(0, 1, high_open=True))
    """Discount of the n-step TD target, eq. (23)."""
    rho: float = spec(0.005, number(0, 1, low_open=True))
    """Soft-update coefficient, eq. (26)."""
    lam: float = spec(1.0, number(0))
    """Weight lambda of the critic term in eq. (25)."""
    lam_mode: str = spec("literal", choice(*LAM_MODES))
    """'literal': L_DT - lambda mean Q (eq. 25); 'normalised': the Q term divided by the detached
    mean |Q|, as TD3+BC and QT do, so lambda is scale free."""
    critic_hidden: int = spec(512, integer(1))
    critic_layers: int = spec(3, integer(1))
    critic_warmup: int = spec(0, integer(0))
    """Critic steps before the joint phase of Algorithm 2: Q_phi1 and Q_phi2 regress onto the data's
    discounted returns (a Monte-Carlo evaluation of the data's actions, no DT pass), and the target
    critics start from them. 0: the paper's critics start from their random initialisation."""
    critic_updates: int = spec(1, integer(1))
    """Critic gradient steps (eq. 24) per DT step, on the same window and its targets."""
    critic_precision: str = spec("same", choice("same", "fp32"))
    """'same': the critics run under the DT's precision; 'fp32': always in fp32 (they are small MLPs,
    and bf16 values near Q = 0.03 lie 1-2e-4 apart, the size of one action's effect on a slot)."""
    critic_reward_scale: float = spec(1.0, number(0, low_open=True))
    """The critics learn Q of the rewards times this factor; every Q reported is divided back. With
    ``lam_mode: normalised`` the DT's loss does not see the factor, only the critics' optimiser does."""
    ema: float = spec(0.0, number(0, 1, high_open=True))
    """Decay of a moving average of the trainable weights (Polyak averaging, as the target DT of
    eq. (26) averages the DT), ramped in as min(ema, (1 + t) / (10 + t)) at step t. The averaged
    weights are the ones evaluated on the curve, kept at half the budget and saved: a constant
    learning rate leaves the last iterate jumping between checkpoints. 0: the last iterate (the paper)."""
    rtg_scale: float | None = spec(None, number(0, low_open=True, optional=True))
    """R^ is divided by it before the encoder; None = the largest return in the dataset."""
    target_return: float | None = spec(None, number(optional=True))
    """R^_1 at inference; None = the largest return in the training dataset."""
    eval_every: int = spec(0, integer(0))
    """Call eval_fn every eval_every steps (0: only at the end)."""
    device: str = spec("auto", text())
    """'auto' (cuda when available), 'cpu', 'cuda', ..."""
    precision: str = spec("fp32", choice(*PRECISIONS))
    """'fp32', 'bf16' (forward and backward under torch.autocast: bfloat16 matmuls, fp32 master
    weights and optimiser state, in training and in the controller) or 'auto': bf16 where the
    device computes it natively, fp32 elsewhere (:func:`uavdc_core.provenance.resolve_precision`).
    'auto' is resolved when the config is made, so a job's key and record hold the precision
    that ran."""
    torch_threads: int = spec(1, integer(1))
    """torch threads of the job (part of its key: results depend on the thread count)."""

    # Fields only some methods read: the others' cache keys leave them out, so changing one
    # (say lam) retrains only the methods that use it. A field not listed here counts for all.
    ONLY = {"lam": ("llm_crdt",), "lam_mode": ("llm_crdt",), "critic_lr": ("llm_crdt",),
            "critic_hidden": ("llm_crdt",), "critic_layers": ("llm_crdt",), "gamma": ("llm_crdt",),
            "rho": ("llm_crdt",), "critic_warmup": ("llm_crdt",), "critic_updates": ("llm_crdt",),
            "critic_precision": ("llm_crdt",), "critic_reward_scale": ("llm_crdt",), "lora_rank": ("llm_dt", "llm_crdt"), "lora_alpha": ("llm_dt", "llm_crdt")}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.precision == "auto":
            object.__setattr__(self, "precision", resolve_precision("auto", self.device))

    def for_method(self, method: str) -> dict[str, Any]:
        """The fields that determine ``method``'s model (its part of a cache key)."""
        return {k: v for k, v in self.to_dict().items() if method in self.ONLY.get(k, (method,))}


def _check_method(method: str) -> None:
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")


def _device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


def _autocast(precision: str, device: torch.device):
    """bf16 autocast (AMX on this CPU, tensor cores on a GPU) or nothing."""
    return torch.autocast(device.type, dtype=torch.bfloat16, enabled=precision == "bf16")


def _critic_autocast(cfg: "DTConfig", device: torch.device):
    return _autocast("fp32" if cfg.critic_precision == "fp32" else cfg.precision, device)


def _q1(critics: CriticEnsemble, cfg: "DTConfig", device: torch.device, states: torch.Tensor,
        actions: torch.Tensor) -> torch.Tensor:
    """Q_phi1(s, a) in the rewards' units (MB/J): the critics' reward scale divided out."""
    with _critic_autocast(cfg, device):
        return critics.critics[0](states, actions).float() / cfg.critic_reward_scale


# -- model construction ----------------------------------------------------------------------------
def build_dt(method: str, cfg: DTConfig, obs_dim: int, act_dim: int, horizon: int,
             rtg_scale: float, seed: int = 0) -> DecisionTransformer:
    """The DT of a method: backbone (pre-trained or random), adaptation (LoRA / frozen / full),
    encoder and decoder. The seed fixes every freshly initialised weight."""
    _check_method(method)
    torch.manual_seed(seed)
    backbone, info = load_backbone(cfg.backbone, cfg.n_layers, pretrained=method != "dt")
    rank = "full" if method == "dt" else cfg.lora_rank
    backbone = apply_lora(backbone, rank, cfg.lora_alpha)
    return DecisionTransformer(backbone, info.hidden, obs_dim, act_dim, horizon, rtg_scale, info)


def _critics(cfg: DTConfig, obs_dim: int, act_dim: int, seed: int | None = None) -> CriticEnsemble:
    """The twin critics; with ``seed``, initialised from their own random stream, so that adding
    them leaves every other random draw of the run (the DT's) as it was."""
    if seed is None:
        return CriticEnsemble(obs_dim, act_dim, n=2, hidden=cfg.critic_hidden, layers=cfg.critic_layers)
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed + _CRITIC_SEED_OFFSET)
        return CriticEnsemble(obs_dim, act_dim, n=2, hidden=cfg.critic_hidden, layers=cfg.critic_layers)


_CRITIC_SEED_OFFSET = 7_777  # the critics' stream: their seed is the run's plus this


def count_parameters(backbone_config, n_devices: int, lora_rank: int | str, lora_alpha: float = 32.0,
                     *, horizon: int = 500, act_dim: int = 3, critics: bool = True,
                     critic_hidden: int = 512, critic_layers: int = 3) -> dict[str, Any]:
    """Parameters of LLM-CRDT (Table II), counted on the meta device (no memory, no weights).

    :param backbone_config: a transformers config, e.g. ``transformers.GPT2Config()`` (GPT-2 124M).
    :param n_devices: N; the state has 2 + 2N entries.
    :param lora_rank: r (0: frozen backbone, no adapters) or ``"full"``.
    :return: ``backbone`` (pre-trained weights, adapters excluded), ``lora``, ``encoder``,
        ``decoder``, ``critics`` (the two online critics; targets are copies, not parameters of
        the model), ``total``, ``trainable`` and ``trainable_fraction``.
    """
    from transformers import AutoModel
    obs_dim = 2 + 2 * int(n_devices)
    with torch.device("meta"):
        backbone = AutoModel.from_config(copy.deepcopy(backbone_config))
        backbone_family(backbone.config)
        backbone = apply_lora(backbone, lora_rank, lora_alpha)
        model = DecisionTransformer(backbone, int(backbone_config.hidden_size), obs_dim, act_dim, horizon)
        ens = CriticEnsemble(obs_dim, act_dim, 2, critic_hidden, critic_layers) if critics else nn.Identity()
    return _count(model, ens)


def _count(model: DecisionTransformer, critics: nn.Module | None) -> dict[str, Any]:
    n = {"lora": 0, "backbone": 0}
    for name, p in model.transformer.named_parameters():
        n["lora" if "lora_" in name else "backbone"] += p.numel()
    n["encoder"] = sum(p.numel() for p in model.encoder_parameters())
    n["decoder"] = sum(p.numel() for p in model.decoder_parameters())
    n["critics"] = sum(p.numel() for p in critics.parameters()) if critics is not None else 0
    n["total"] = sum(p.numel() for p in model.parameters()) + n["critics"]
    n["trainable"] = sum(p.numel() for p in model.parameters() if p.requires_grad) + n["critics"]
    n["trainable_fraction"] = n["trainable"] / n["total"]
    return n


# -- Algorithm 2: segments and targets -----------------------------------------------------------------
def _returns_to_go(data: OfflineDataset) -> np.ndarray:
    """R^_t = sum_{t' >= t} r_t' within each episode, for every row of the full arrays."""
    rtg = np.zeros(len(data.rewards), np.float64)
    offs = data.episode_offsets
    for k in range(len(offs) - 1):
        r = data.rewards[offs[k]:offs[k + 1]].astype(np.float64)
        rtg[offs[k]:offs[k + 1]] = np.cumsum(r[::-1])[::-1]
    return rtg.astype(np.float32)


def discounted_returns(data: OfflineDataset, gamma: float) -> np.ndarray:
    """G_t = sum_{j >= t} gamma^(j - t) r_j within each episode, for every row of the full arrays:
    the value of the data's own actions, which the n-step targets of eq. (23) estimate."""
    out = np.zeros(len(data.rewards), np.float64)
    offs = data.episode_offsets
    for k in range(len(offs) - 1):
        g = 0.0
        for i in range(offs[k + 1] - 1, offs[k] - 1, -1):
            g = float(data.rewards[i]) + gamma * g
            out[i] = g
    return out


def _view_rows(data: OfflineDataset) -> np.ndarray:
    """The rows of the episodes a view holds."""
    offs = data.episode_offsets
    return np.concatenate([np.arange(offs[e], offs[e + 1]) for e in data.episodes])


def sample_segments(data: OfflineDataset, rtg: np.ndarray, batch_size: int, context_len: int,
                    rng: np.random.Generator) -> dict[str, np.ndarray]:
    """B segments of K steps (Algorithm 2, lines 5-6): episode e uniform over the view, end slot
    t_e uniform in the episode, the K steps ending at t_e, left-padded when t_e < K - 1.

    :return: ``returns_to_go`` (B, K), ``states`` (B, K, obs), ``actions`` (B, K, act),
        ``rewards`` (B, K), ``terminals`` (B, K), ``timesteps`` (B, K) and ``mask`` (B, K);
        padded entries are zeros and mask False. The last column is always the real step t_e.
    """
    K = context_len
    episodes = data.episodes[rng.integers(0, data.n_episodes, batch_size)]
    start = data.episode_offsets[episodes]                                   # (B,)
    length = data.episode_offsets[episodes + 1] - start                      # (B,)
    t_end = (rng.random(batch_size) * length).astype(np.int64)               # (B,) in [0, T_e)
    steps = t_end[:, None] - (K - 1) + np.arange(K)[None, :]                 # (B, K) slot indices
    mask = steps >= 0
    rows = np.where(mask, start[:, None] + steps, start[:, None])            # (B, K) valid rows
    m3 = mask[..., None]
    return {
        "returns_to_go": np.where(mask, rtg[rows], 0.0).astype(np.float32),
        "states": np.where(m3, data.observations[rows], 0.0).astype(np.float32),
        "actions": np.where(m3, data.actions[rows], 0.0).astype(np.float32),
        "rewards": np.where(mask, data.rewards[rows], 0.0).astype(np.float32),
        "terminals": mask & data.terminations[rows],
        "timesteps": np.where(mask, steps, 0).astype(np.int64),
        "mask": mask,
    }


def n_step_td_targets(rewards: torch.Tensor, terminals: torch.Tensor, mask: torch.Tensor,
                      q_boot: torch.Tensor, gamma: float) -> tuple[torch.Tensor, torch.Tensor]:
    """The n-step TD targets of eq. (23) for the steps i = t-K+1 .. t-1 of a window ending at t:

        Q^_i = sum_{j=i}^{t-1} gamma^{j-i} r_j + gamma^{t-i} min_h Q_phi'_h(s_t, a^_t),

    computed backwards, G_{t} = q_boot and G_i = r_i + gamma (1 - term_i) G_{i+1}: a transition that
    ends the episode (term_i, s_{i+1} terminal) stops the sum there and nothing is bootstrapped
    beyond it.

    :param rewards: (B, K).
    :param terminals: (B, K) bool: transition i ended the episode.
    :param mask: (B, K) bool, real steps (left padding).
    :param q_boot: (B,) min of the target critics at (s_t, a^_t), a^_t from the target DT.
    :return: targets (B, K-1) for the first K-1 steps, and where they count (B, K-1) bool.
    """
    B, K = rewards.shape
    cont = 1.0 - terminals.to(rewards.dtype)
    g = q_boot
    out = []
    for i in range(K - 2, -1, -1):
        g = rewards[:, i] + gamma * cont[:, i] * g                            # (B,)
        out.append(g)
    targets = torch.stack(out[::-1], dim=1) if out else rewards[:, :0]      # (B, K-1)
    return targets, mask[:, :-1].bool()


def _masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean of x over the True entries of mask (a zero when none): padding never counts."""
    m = mask.to(x.dtype)
    return (x * m).sum() / m.sum().clamp(min=1.0)


# -- the learned model, its controller, save / load --------------------------------------------------
class DTController:
    """Algorithm 3: the autoregressive control loop of a trained DT (an evaluation controller).

    The context holds the K most recent (R^_i, s_i, a_i); the current step contributes (R^_t, s_t)
    and a placeholder action (the state token cannot see it: causal attention), so only a^_t is
    computed (:meth:`~.dt.DecisionTransformer.last_action`). While t < K the
    context is left-padded and masked. R^_1 = ``target_return``; R^_{t+1} = R^_t - r_t.

    It runs E episodes in lockstep (``begin_episodes`` / ``act_batch`` / ``observe_batch``, used by
    :func:`uavdc_core.sim.evaluation.evaluate`): one forward pass serves all E contexts, and on a CPU
    that costs about what one context does. ``begin_episode`` / ``act`` / ``observe`` are the
    single-episode case, E = 1.
    """

    def __init__(self, model: DecisionTransformer, context_len: int, target_return: float,
                 precision: str = "fp32"):
        self.model, self.K, self.target_return = model, int(context_len), float(target_return)
        self.device = next(model.parameters()).device
        self.precision = precision
        self.begin_episodes([None])

    def begin_episodes(self, envs: list) -> None:
        for env in envs:
            if env is None:
                continue
            obs_dim = int(np.prod(env.observation_space.shape))
            if obs_dim != self.model.obs_dim:
                raise ValueError(f"the environment's observations have {obs_dim} entries but the DT "
                                 f"was trained on {self.model.obs_dim} (another n_devices?)")
        E, K, dev, m = len(envs), self.K, self.device, self.model
        self.rtg = torch.zeros(E, K, device=dev)
        self.states = torch.zeros(E, K, m.obs_dim, device=dev)
        self.actions = torch.zeros(E, K, m.act_dim, device=dev)
        self.timesteps = torch.zeros(E, K, dtype=torch.long, device=dev)
        self.mask = torch.zeros(E, K, dtype=torch.bool, device=dev)
        self.t, self.R = 0, np.full(E, self.target_return)  # float64, as the rewards

    @torch.inference_mode()
    def act_batch(self, obs: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        """Actions (E, act_dim) for the current observations (E, obs_dim) of the E episodes (all
        E contexts advance together, so an ended episode's row, ``active`` False, is computed too)."""
        for buf in (self.rtg, self.states, self.actions, self.timesteps, self.mask):
            buf[:, :-1] = buf[:, 1:].clone()  # slide the window by one step
        self.rtg[:, -1] = torch.as_tensor(self.R, dtype=torch.float32, device=self.device)
        self.states[:, -1] = torch.as_tensor(np.asarray(obs, np.float32), device=self.device)
        self.actions[:, -1] = 0.0
        self.timesteps[:, -1] = self.t
        self.mask[:, -1] = True
        action = self.decide()
        self.actions[:, -1] = action
        return action.clamp(-1.0, 1.0).cpu().numpy().astype(np.float32)

    def decide(self) -> torch.Tensor:
        """a^_t (E, act_dim) from the current contexts (Algorithm 3, line 4)."""
        return self.actions_for(self.rtg)

    def actions_for(self, rtg: torch.Tensor) -> torch.Tensor:
        """a^_t for the current contexts with the returns-to-go track ``rtg`` (E', K); E' may be a
        multiple of E (the contexts repeated), as a controller that compares several asks needs."""
        reps = rtg.shape[0] // self.states.shape[0]
        ctx = [x.repeat_interleave(reps, 0) if reps > 1 else x
               for x in (self.states, self.actions, self.timesteps, self.mask)]
        was_training = self.model.training
        self.model.eval()
        with _autocast(self.precision, self.device):  # a^_t alone: the full pass's last row, fewer FLOPs
            action = self.model.last_action(rtg, *ctx)
        self.model.train(was_training)
        return action.float()

    def observe_batch(self, rewards: np.ndarray) -> None:
        self.R = self.R - np.asarray(rewards, dtype=np.float64)
        self.t += 1

    def begin_episode(self, env) -> None:
        self.begin_episodes([env])

    def act(self, obs: np.ndarray) -> np.ndarray:
        return self.act_batch(np.asarray(obs)[None])[0]

    def observe(self, reward: float) -> None:
        self.observe_batch(np.array([reward]))


@dataclass
class TrainedDT:
    """A trained decision transformer with its training record (SB3-like ``save`` / ``load``)."""

    method: str
    cfg: DTConfig
    model: DecisionTransformer
    critics: CriticEnsemble | None
    obs_dim: int
    act_dim: int
    horizon: int
    rtg_scale: float
    default_target_return: float
    seed: int
    log: dict[str, list[float]] = field(default_factory=dict)
    curve: list[tuple[int, float]] = field(default_factory=list)
    wall_s: float = 0.0
    """Seconds to build and train the model (the evaluations of eval_fn excluded)."""
    half_state: dict[str, torch.Tensor] | None = None
    """The trainable tensors at half the steps (the budget check's checkpoint), if kept."""

    @property
    def backbone_info(self) -> BackboneInfo:
        return self.model.backbone_info

    @property
    def parameter_counts(self) -> dict[str, Any]:
        return _count(self.model, self.critics)

    @property
    def n_trainable(self) -> int:
        return int(self.parameter_counts["trainable"])

    @property
    def n_total(self) -> int:
        return int(self.parameter_counts["total"])

    def q1(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Q_phi1(s, a) of the trained critics in the rewards' units (MB/J)."""
        if self.critics is None:
            raise ValueError(f"a {self.method} model has no critics: Q is for llm_crdt")
        return _q1(self.critics, self.cfg, next(self.critics.parameters()).device, states, actions)

    def controller(self, target_return: float | None = None) -> DTController:
        """An Algorithm-3 controller; R^_1 = target_return (default: cfg.target_return or the
        largest return in the training dataset)."""
        R1 = self.default_target_return if target_return is None else float(target_return)
        return DTController(self.model, self.cfg.context_len, R1, self.cfg.precision)

    def save(self, folder: str | Path) -> Path:
        """Write the trainable tensors (never the frozen pre-trained weights), the config and the
        training record into ``folder``."""
        from safetensors.torch import save_file
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        save_file(_trainable_state(self.model), str(folder / "dt.safetensors"))
        if self.half_state is not None:
            save_file(self.half_state, str(folder / "dt_half.safetensors"))
        if self.critics is not None:
            save_file({k: v.detach().cpu().contiguous() for k, v in self.critics.state_dict().items()},
                      str(folder / "critics.safetensors"))
        meta = {"method": self.method, "cfg": self.cfg.to_dict(), "obs_dim": self.obs_dim,
                "act_dim": self.act_dim, "horizon": self.horizon, "rtg_scale": self.rtg_scale,
                "default_target_return": self.default_target_return, "seed": self.seed,
                "wall_s": self.wall_s, "curve": self.curve, "log": self.log,
                "backbone_info": self.backbone_info.to_dict(), "parameters": self.parameter_counts}
        (folder / "trained_dt.json").write_text(json.dumps(meta))
        return folder

    @classmethod
    def load(cls, folder: str | Path, device: str | None = None, checkpoint: str = "last") -> "TrainedDT":
        """Rebuild from :meth:`save`: the backbone comes from the backbone loader again, the
        trainable tensors from the folder (``checkpoint="half"``: those at half the steps)."""
        from safetensors.torch import load_file
        from ..checks import checkpoint_file
        folder = Path(folder)
        weights = checkpoint_file(folder, checkpoint, {"last": "dt.safetensors", "half": "dt_half.safetensors"})
        meta = json.loads((folder / "trained_dt.json").read_text())
        cfg = DTConfig(**meta["cfg"])
        dev = _device(device or cfg.device)
        model = build_dt(meta["method"], cfg, meta["obs_dim"], meta["act_dim"], meta["horizon"],
                         meta["rtg_scale"], meta["seed"])
        state = load_file(str(weights))
        expected = set(_trainable_state(model))
        if set(state) != expected:
            raise ValueError(f"{folder}: stored tensors do not match the rebuilt model "
                             f"(missing {sorted(expected - set(state))[:5]}, "
                             f"unexpected {sorted(set(state) - expected)[:5]})")
        model.load_state_dict(state, strict=False)
        critics = None
        if (folder / "critics.safetensors").is_file():
            critics = _critics(cfg, meta["obs_dim"], meta["act_dim"])
            critics.load_state_dict(load_file(str(folder / "critics.safetensors")))
            critics.to(dev)
        return cls(meta["method"], cfg, model.to(dev).eval(), critics, meta["obs_dim"], meta["act_dim"],
                   meta["horizon"], meta["rtg_scale"], meta["default_target_return"], meta["seed"],
                   meta["log"], [tuple(c) for c in meta["curve"]], meta["wall_s"])


def _trainable_state(model: nn.Module) -> dict[str, torch.Tensor]:
    """Trainable tensors by name, without the token embedding (inputs_embeds bypasses it, so it
    never changes from its initial value)."""
    return {n: p.detach().cpu().contiguous() for n, p in model.named_parameters()
            if p.requires_grad and not n.endswith(_TOKEN_EMBEDDINGS)}


def _share_frozen(target: nn.Module, source: nn.Module) -> None:
    """Let the target DT use the online DT's frozen tensors (they never change): no second copy
    of the pre-trained backbone in memory, and eq. (26) only has the trainable part to mix."""
    for (_, t), (_, s) in zip(target.named_parameters(), source.named_parameters()):
        if not s.requires_grad:
            t.data = s.data


@torch.no_grad()
def _soft_update_trainable(target: nn.Module, source: nn.Module, rho: float) -> None:
    """Eq. (26) over the parameters that train (the frozen ones are shared, see _share_frozen)."""
    pairs = [(t, s) for t, s in zip(target.parameters(), source.parameters()) if s.requires_grad]
    if pairs:
        torch._foreach_lerp_([t for t, _ in pairs], [s for _, s in pairs], rho)


class WeightAverage:
    """The moving average of a model's trainable weights (:attr:`DTConfig.ema`).

    Training moves the model's own tensors; :meth:`swapped` puts the average in their place for as
    long as a checkpoint is evaluated or copied, and :meth:`install` leaves it there for good."""

    def __init__(self, model: nn.Module, decay: float):
        self.decay, self.t = float(decay), 0
        self.params = [p for p in model.parameters() if p.requires_grad]
        self.average = [p.detach().clone() for p in self.params]

    @torch.no_grad()
    def update(self) -> None:
        self.t += 1
        decay = min(self.decay, (1 + self.t) / (10 + self.t))  # early steps: the start is soon forgotten
        torch._foreach_lerp_(self.average, [p.detach() for p in self.params], 1.0 - decay)

    @contextmanager
    def swapped(self):
        with torch.no_grad():
            held = [p.detach().clone() for p in self.params]
            torch._foreach_copy_(self.params, self.average)
        try:
            yield
        finally:
            with torch.no_grad():
                torch._foreach_copy_(self.params, held)

    @torch.no_grad()
    def install(self) -> None:
        torch._foreach_copy_(self.params, self.average)


# -- Algorithm 2 ----------------------------------------------------------------------------------------
def _horizon(data: OfflineDataset, horizon: int | None) -> int:
    if horizon is not None:
        return int(horizon)
    system = data.metadata.get("system") or {}
    if isinstance(system, dict) and "horizon" in system:
        return int(system["horizon"])
    return int(data.lengths.max())


def _optimizer(model: DecisionTransformer, cfg: DTConfig) -> torch.optim.Optimizer:
    backbone = [p for p in model.transformer.parameters() if p.requires_grad]
    heads = [p for p in model.encoder_parameters() + model.decoder_parameters() if p.requires_grad]
    groups = [{"params": heads, "lr": cfg.lr}]
    if backbone:
        groups.append({"params": backbone, "lr": cfg.lr_backbone or cfg.lr})
    # foreach: the per-tensor loop's arithmetic in fewer kernel calls (bit-identical parameters
    # after 60 DT and LLM-CRDT steps)
    return torch.optim.AdamW(groups, weight_decay=cfg.weight_decay, foreach=True)


LOG_KEYS = ("losses/action_mse", "losses/dt", "losses/critic", "losses/q_term", "q/mean", "q/std")
WARMUP_KEY = "warmup/critic"
"""The log's entry of the critics' warm-up losses (MB/J squared), one per warm-up step."""


class CRDTLearner:
    """The networks of Algorithm 2 and one update (its lines 7-12).

    Holds the DT pi_theta and its optimiser; for ``"llm_crdt"`` also the twin critics, their
    targets, the target DT pi_theta' (sharing the frozen backbone tensors) and the critic optimiser.
    """

    def __init__(self, method: str, cfg: DTConfig, obs_dim: int, act_dim: int, horizon: int,
                 rtg_scale: float, seed: int = 0):
        _check_method(method)
        self.method, self.cfg, self.act_dim = method, cfg, act_dim
        self.device = _device(cfg.device)
        warn_if_emulated(cfg.precision, self.device.type)
        self.model = build_dt(method, cfg, obs_dim, act_dim, horizon, rtg_scale, seed)
        self.model.to(self.device).train()
        self.optim = _optimizer(self.model, cfg)
        self.warmup = torch.optim.lr_scheduler.LambdaLR(
            self.optim, lambda s: min(1.0, (s + 1) / max(1, cfg.warmup_steps)))
        self.actor_params = [p for g in self.optim.param_groups for p in g["params"]]
        self.regularised = method == "llm_crdt"
        self.critics = self.target_critics = self.target_dt = self.critic_optim = None
        if self.regularised:
            self.critics = _critics(cfg, obs_dim, act_dim, seed).to(self.device)
            self.target_critics = copy.deepcopy(self.critics).requires_grad_(False)
            self.critic_optim = torch.optim.AdamW(self.critics.parameters(), lr=cfg.critic_lr,
                                                  weight_decay=0.0, foreach=True)
            self.target_dt = copy.deepcopy(self.model).eval().requires_grad_(False)
            _share_frozen(self.target_dt, self.model)

    def batch(self, segments: dict[str, np.ndarray]) -> dict[str, torch.Tensor]:
        return {k: torch.as_tensor(v, device=self.device) for k, v in segments.items()}

    def _critic_amp(self):
        return _critic_autocast(self.cfg, self.device)

    def _critic_step(self, states: torch.Tensor, actions: torch.Tensor, targets: torch.Tensor,
                     where: torch.Tensor) -> float:
        """One step of eq. (24) for both critics on (s, a) against fixed targets (scaled units)."""
        with self._critic_amp():
            q = self.critics(states, actions).float()                                      # (2, ...)
        loss = sum(_masked_mean((q_h - targets) ** 2, where) for q_h in q)
        self.critic_optim.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(self.critics.parameters(), self.cfg.grad_clip)
        self.critic_optim.step()
        return loss.item()

    def warm_up_critics(self, data: OfflineDataset, rng: np.random.Generator) -> list[float]:
        """``cfg.critic_warmup`` steps of Monte-Carlo evaluation of the data's actions: both critics
        regress onto the discounted return G(s, a) of B x K rows of the data a step (as many
        transitions as a DT step sees); the target critics then start from them. Without it the
        bootstrap of eq. (23) carries value back at the pace of rho: after 800 steps the targets
        still hold 0.995^800 ~ 2 % of their random initialisation."""
        cfg = self.cfg
        rows = _view_rows(data)
        g = torch.as_tensor(discounted_returns(data, cfg.gamma) * cfg.critic_reward_scale,
                            dtype=torch.float32, device=self.device)
        obs = torch.as_tensor(data.observations, device=self.device)
        act = torch.as_tensor(data.actions, device=self.device)
        losses = []
        for _ in range(cfg.critic_warmup):
            idx = torch.as_tensor(rows[rng.integers(0, len(rows), cfg.batch_size * cfg.context_len)],
                                  device=self.device)
            losses.append(self._critic_step(obs[idx], act[idx], g[idx], torch.ones_like(g[idx], dtype=torch.bool))
                          / cfg.critic_reward_scale ** 2)
        self.target_critics.load_state_dict(self.critics.state_dict())
        return losses

    def q1(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        return _q1(self.critics, self.cfg, self.device, states, actions)

    def update(self, b: dict[str, torch.Tensor]) -> dict[str, float]:
        """One gradient step on a batch of segments (:func:`sample_segments`, as tensors)."""
        cfg, model, critics = self.cfg, self.model, self.critics
        inputs = (b["returns_to_go"], b["states"], b["actions"], b["timesteps"], b["mask"])
        mask = b["mask"]
        row = {k: float("nan") for k in LOG_KEYS}

        amp = _autocast(cfg.precision, self.device)
        if self.regularised:
            # Lines 7-9: a^_t from the target DT, n-step TD targets (eq. 23), critic loss (eq. 24).
            # The critics learn in scaled units (critic_reward_scale); the losses are logged in MB/J.
            c = cfg.critic_reward_scale
            with torch.no_grad():
                with amp:
                    a_t = self.target_dt.last_action(*inputs).float()                     # (B, act)
                with self._critic_amp():
                    q_boot = self.target_critics(b["states"][:, -1], a_t).min(dim=0).values.float()  # (B,)
            td, td_mask = n_step_td_targets(b["rewards"] * c, b["terminals"], mask, q_boot, cfg.gamma)
            for _ in range(cfg.critic_updates):
                critic_loss = self._critic_step(b["states"][:, :-1], b["actions"][:, :-1], td, td_mask)
            row["losses/critic"] = critic_loss / c ** 2

        # Lines 10-11: the DT's actions at every step of the window and its loss (eq. 25).
        with amp:
            a_hat = model(*inputs).float()                                                 # (B, K, act)
        dt_loss = _masked_mean(((a_hat - b["actions"]) ** 2).sum(-1), mask)                # L_DT
        loss = dt_loss
        if self.regularised:
            # lambda = 0 leaves the Q term out of the graph: the DT then trains exactly as LLM-DT's
            # (same seed, same segments), so LLM-CRDT - LLM-DT measures the critic and nothing else.
            critics.requires_grad_(False)  # the Q term trains the DT, not the critic
            with torch.set_grad_enabled(cfg.lam > 0):
                q_pi = self.q1(b["states"], a_hat if cfg.lam > 0 else a_hat.detach())     # (B, K), MB/J
            critics.requires_grad_(True)
            scale = 1.0  # literal eq. (25): -lambda Q, Q in the rewards' units
            if cfg.lam_mode == "normalised":
                scale = _masked_mean(q_pi.abs(), mask).detach().clamp(min=1e-6)
            q_term = -cfg.lam * _masked_mean(q_pi, mask) / scale
            if cfg.lam > 0:
                loss = dt_loss + q_term
            q_real = q_pi.detach()[mask]
            row.update({"losses/q_term": q_term.item(), "q/mean": q_real.mean().item(),
                        "q/std": q_real.std().item() if q_real.numel() > 1 else 0.0})
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(self.actor_params, cfg.grad_clip)
        self.optim.step()
        self.warmup.step()

        # Line 12: soft updates of the target critics and the target DT (eq. 26).
        if self.regularised:
            soft_update(self.target_critics, critics, cfg.rho)
            _soft_update_trainable(self.target_dt, model, cfg.rho)

        row["losses/dt"] = dt_loss.item()
        row["losses/action_mse"] = row["losses/dt"] / self.act_dim  # per action component
        return row


_STEP_REPORTED = False


def _report_step_time(method: str, cfg: DTConfig, seconds: float, estimate: float) -> None:
    """Say once per process how long a training step takes against what the plan assumed, so that a
    machine much slower than planned shows in the first minute, not after an hour."""
    global _STEP_REPORTED
    if _STEP_REPORTED:
        return
    _STEP_REPORTED = True
    from ..provenance import cpu_family
    ratio = seconds / max(estimate, 1e-9)
    verdict = f" -- {ratio:.1f}x slower than planned" if ratio > 1.5 else ""
    print(f"[{method}] a training step takes {seconds:.2f} s here ({cpu_family()}, {cfg.precision}); the plan "
          f"assumed {estimate:.2f} s{verdict}", flush=True)


def train_dt(method: str, dataset: OfflineDataset, cfg: DTConfig | None = None, seed: int = 0, *,
             horizon: int | None = None, eval_fn: Callable[[DTController], float] | None = None,
             progress: bool = False, step_estimate_s: float | None = None) -> TrainedDT:
    """Train one of the three decision transformers on an offline dataset (Algorithm 2).

    :param method: ``"dt"``, ``"llm_dt"`` or ``"llm_crdt"``.
    :param dataset: the offline trajectories D (a view: only its episodes are sampled).
    :param cfg: the ``dt`` section of a profile (default: the paper's values).
    :param seed: seeds every random initialisation and the segment sampler.
    :param horizon: the episode horizon T (time-embedding size); default: the dataset's system
        metadata, else its longest episode.
    :param eval_fn: ``eval_fn(controller) -> float`` is called every ``cfg.eval_every`` steps and
        after the last step; its values form ``TrainedDT.curve``. The last model is returned,
        never the best of the curve.
    :param step_estimate_s: the seconds a step was planned to take; the second step's time is
        printed against it (once per process).
    :return: the trained model (with ``cfg.ema``: its averaged weights); ``log`` holds one entry per step of ``step`` and
        :data:`LOG_KEYS` (NaN where a method has no critic).
    """
    _check_method(method)
    cfg = cfg or DTConfig()
    if not isinstance(dataset, OfflineDataset):
        raise ValueError(f"dataset must be an OfflineDataset, got {type(dataset).__name__}")
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    obs_dim, act_dim, T = dataset.obs_dim, dataset.act_dim, _horizon(dataset, horizon)
    returns = dataset.returns
    rtg_scale = float(cfg.rtg_scale or max(float(np.abs(returns).max()), 1e-6))
    target_return = float(cfg.target_return if cfg.target_return is not None else returns.max())
    rtg = _returns_to_go(dataset)
    learner = CRDTLearner(method, cfg, obs_dim, act_dim, T, rtg_scale, seed)
    model = learner.model
    trained = TrainedDT(method, cfg, model, learner.critics, obs_dim, act_dim, T, rtg_scale,
                        target_return, seed)
    log: dict[str, list[float]] = {"step": [], **{k: [] for k in LOG_KEYS}}
    if learner.regularised and cfg.critic_warmup:  # its own random stream: the segments stay LLM-DT's
        log[WARMUP_KEY] = learner.warm_up_critics(dataset, np.random.default_rng([seed, 1]))
    eval_s = 0.0

    average = WeightAverage(model, cfg.ema) if cfg.ema else None

    def averaged():
        return average.swapped() if average else nullcontext()

    def evaluate(step: int) -> None:
        nonlocal eval_s
        if eval_fn is not None:
            t_eval = time.perf_counter()
            model.eval()
            with averaged():
                trained.curve.append((step, float(eval_fn(trained.controller()))))
            model.train()
            eval_s += time.perf_counter() - t_eval

    it = range(1, cfg.steps + 1)
    if progress:
        from tqdm.auto import tqdm
        it = tqdm(it, desc=f"{method} seed {seed}", leave=False)
    for step in it:
        t_step = time.perf_counter()
        segments = sample_segments(dataset, rtg, cfg.batch_size, cfg.context_len, rng)
        row = learner.update(learner.batch(segments))
        if average:
            average.update()
        if step == 2 and step_estimate_s:  # the first step also pays for one-off set-up
            _report_step_time(method, cfg, time.perf_counter() - t_step, step_estimate_s)
        log["step"].append(step)
        for k in LOG_KEYS:
            log[k].append(row[k])
        if cfg.eval_every and step % cfg.eval_every == 0 and step != cfg.steps:
            evaluate(step)
        if step == cfg.steps // 2:  # the budget check compares this checkpoint with the last
            with averaged():
                trained.half_state = {k: v.clone() for k, v in _trainable_state(model).items()}
    if average:
        average.install()
    evaluate(cfg.steps)
    model.eval()
    trained.log = log
    trained.wall_s = time.perf_counter() - t0 - eval_s  # building + training, evaluation excluded
    return trained


# -- the learner interface of the experiments (uavdc_core.pipeline.experiments.LEARNERS) ---------------------
def train_job(method: str, cfg: DTConfig, inputs, folder: Path) -> dict[str, Any]:
    """Train one decision transformer on ``inputs.dataset`` (Algorithm 2); the trainable tensors
    of the last and the half-budget checkpoints go to ``folder``."""
    model = train_dt(method, inputs.dataset, cfg, seed=inputs.seed, horizon=inputs.horizon,
                     eval_fn=inputs.eval_fn, progress=True, step_estimate_s=getattr(inputs, "step_estimate_s", None))
    model.save(folder / "model")
    return {"wall_s": model.wall_s, "n_trainable": model.n_trainable, "n_total": model.n_total,
            "curve": {"steps": [c[0] for c in model.curve], "returns": [c[1] for c in model.curve]},
            "log": model.log, "info": {"backbone": model.backbone_info.to_dict(),
                                       "parameters": model.parameter_counts,
                                       "target_return": model.default_target_return}}


def load_job(folder: Path, checkpoint: str = "last") -> DTController:
    return TrainedDT.load(folder / "model", checkpoint=checkpoint).controller()

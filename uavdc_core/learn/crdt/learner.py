"""One gradient step of Algorithm 2 (lines 7-12), for DT, LLM-DT and LLM-CRDT.

:meth:`CRDTLearner.update` reads in the line order of the algorithm box, one named method per
equation, each defined below the one before it. DT and LLM-DT take lines 10-11 alone with the DT
loss; LLM-CRDT adds the critics (lines 7-9), the Q term of eq. (25) and the soft updates (line 12).

The departures from the paper are configuration fields, each one visible branch that the paper's
values skip: ``critic_reward_scale`` (:meth:`CRDTLearner.scaled`), ``critic_updates``
(:meth:`CRDTLearner.critic_update`), ``critic_precision`` (:func:`~.build.critic_autocast`),
``lam_mode: normalised`` (:meth:`CRDTLearner.critic_term`), ``critic_warmup``
(:meth:`CRDTLearner.warm_up_critics`, called before the first step), and the critics' trust
(issue 33): ``n_critics`` (:func:`~.build.build_critics`) and ``critic_cql``
(:meth:`CRDTLearner.conservative_penalty`).
"""
from __future__ import annotations

import copy
import math

import numpy as np
import torch
from torch import nn

from ...data.offline_data import OfflineDataset
from ...provenance import warn_if_emulated
from ..dt import DecisionTransformer
from ..networks import soft_update
from ..torch_support import autocast, compiled, compiled_function, frozen, resolve_device
from .build import CRITIC_SEED_OFFSET, build_critics, build_dt, critic_autocast, q1, share_frozen
from .config import DTConfig, dt_method
from .segments import discounted_returns, masked_mean, n_step_td_targets, view_rows

__all__ = ["LOG_KEYS", "WARMUP_KEY", "CRDTLearner", "lr_factor", "make_optimizer", "soft_update_trainable"]

LOG_KEYS = ("losses/action_mse", "losses/dt", "losses/critic", "losses/q_term", "q/mean", "q/std", "grad/dt",
            "grad/q_term")
"""What :meth:`CRDTLearner.update` logs each step (NaN where a method has no critic). ``grad/dt`` and
``grad/q_term``: the norms of eq. (25)'s two terms' gradients with respect to the DT's actions a^,
over the batch (LLM-CRDT with lambda > 0): how hard each pulls a^ (issue 33)."""
WARMUP_KEY = "warmup/critic"
"""The log's entry of the critics' warm-up losses (MB/J squared), one per warm-up step."""

Batch = dict[str, torch.Tensor]
"""A batch of segments (:func:`~.segments.sample_segments`) as tensors on the learner's device."""


class CRDTLearner:
    """The networks of Algorithm 2 and one update.

    Holds the DT pi_theta and its optimiser; a regularised method (LLM-CRDT) also holds the twin
    critics, their targets, the target DT pi_theta' (sharing the frozen backbone tensors) and the
    critics' optimiser.
    """

    def __init__(self, method: str, cfg: DTConfig, obs_dim: int, act_dim: int, horizon: int,
                 rtg_scale: float, seed: int = 0):
        self.spec = dt_method(method)
        self.method, self.cfg, self.act_dim = method, cfg, act_dim
        self.device = resolve_device(cfg.device, "dt.device")
        warn_if_emulated(cfg.precision, self.device.type)
        self.model = build_dt(method, cfg, obs_dim, act_dim, horizon, rtg_scale, seed)
        self.model.to(self.device).train()
        self.optim = make_optimizer(self.model, cfg)
        self.schedule = torch.optim.lr_scheduler.LambdaLR(self.optim, lambda s: lr_factor(cfg, s))
        self.actor_params = [p for g in self.optim.param_groups for p in g["params"]]
        self.critics = self.target_critics = self.target_dt = self.critic_optim = None
        if self.regularised:
            self.critics = build_critics(cfg, obs_dim, act_dim, seed).to(self.device)
            self.target_critics = copy.deepcopy(self.critics).requires_grad_(False)
            self.critic_optim = torch.optim.AdamW(self.critics.parameters(), lr=cfg.critic_lr,
                                                  weight_decay=0.0, fused=True)
            # the penalty's draws come from their own stream: the DT's (dropout) stays as without it
            self.cql_draws = torch.Generator(self.device).manual_seed(seed + CRITIC_SEED_OFFSET + 1)
            self.target_dt = copy.deepcopy(self.model).eval().requires_grad_(False)
            share_frozen(self.target_dt, self.model)
            for critic in (*self.critics.critics, *self.target_critics.critics):
                compiled(critic, cfg.compile)
        compiled(self.model, cfg.compile)  # after the copies: the target DT flies last_action only
        if self.regularised:  # line 7's pass, 40 -> 23 ms a step at cpu (AVX512+AMX, bf16)
            self.target_dt.last_action = compiled_function(self.target_dt.last_action, cfg.compile)

    @property
    def regularised(self) -> bool:
        """LLM-CRDT: the critics, the Q term of eq. (25) and the target networks take part."""
        return self.spec.regularised

    def update(self, b: Batch) -> dict[str, float]:
        """One step of Algorithm 2 on a batch of segments; returns :data:`LOG_KEYS`."""
        row = dict.fromkeys(LOG_KEYS, float("nan"))
        if self.regularised:
            td, td_mask = self.td_targets(b)                              # lines 7-8, eq. (23)
            row["losses/critic"] = self.critic_update(b, td, td_mask)     # line 9, eq. (24)
        a_hat = self.dt_actions(b)                                        # line 10
        row |= self.dt_update(b, a_hat)                                   # line 11, eq. (25)
        if self.regularised:
            self.soft_update()                                            # line 12, eq. (26)
        return row

    def td_targets(self, b: Batch) -> tuple[torch.Tensor, torch.Tensor]:
        """Lines 7-8: a^_t of the target DT at the window's last step, then the n-step TD targets of
        eq. (23) bootstrapped from min_h Q_phi'_h(s_t, a^_t), in the critics' (scaled) units."""
        with torch.no_grad():
            with autocast(self.cfg.precision, self.device):
                a_t = self.target_dt.last_action(*self.inputs(b)).float()                  # (B, act)
            with critic_autocast(self.cfg, self.device):
                q_boot = self.target_critics(b["states"][:, -1], a_t).min(dim=0).values.float()  # (B,)
        return n_step_td_targets(self.scaled(b["rewards"]), b["terminals"], b["mask"], q_boot, self.cfg.gamma)

    def critic_update(self, b: Batch, td: torch.Tensor, td_mask: torch.Tensor) -> float:
        """Line 9, eq. (24): both critics regress onto the targets at the window's first K - 1 steps.
        Departure ``critic_updates`` > 1: the step repeats on the same window. Returns the loss in
        MB/J squared."""
        for _ in range(self.cfg.critic_updates):
            loss = self.critic_step(b["states"][:, :-1], b["actions"][:, :-1], td, td_mask)
        return loss / self.cfg.critic_reward_scale ** 2

    def critic_step(self, states: torch.Tensor, actions: torch.Tensor, targets: torch.Tensor,
                    where: torch.Tensor) -> float:
        """One gradient step of eq. (24) for every critic on (s, a) against fixed targets, with the
        departure ``critic_cql``'s penalty (:meth:`conservative_penalty`) where it is on."""
        with critic_autocast(self.cfg, self.device):
            q = self.critics(states, actions).float()                                      # (N, ...)
        td_loss = sum(masked_mean((q_h - targets) ** 2, where) for q_h in q)
        loss = td_loss
        if self.cfg.critic_cql > 0:
            loss = td_loss + self.cfg.critic_cql * self.conservative_penalty(states, q, where)
        self.critic_optim.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(self.critics.parameters(), self.cfg.grad_clip)
        self.critic_optim.step()
        return td_loss.item()  # eq. (24)'s own loss: the log's losses/critic, in its units, penalty or not

    def conservative_penalty(self, states: torch.Tensor, q_data: torch.Tensor,
                             where: torch.Tensor) -> torch.Tensor:
        """Departure ``critic_cql`` (CQL(H)): summed over the critics, the masked mean of
        logsumexp_j Q(s, a_j) - Q(s, a) over ``cql_samples`` actions a_j uniform in the box. Its
        gradient lowers Q most where it is highest away from the data, and raises it at the data's
        actions, so a critic cannot rank an action it never saw above the ones it did."""
        m = self.cfg.cql_samples
        drawn = torch.rand((m, *states.shape[:-1], self.act_dim), device=self.device,
                           generator=self.cql_draws) * 2.0 - 1.0                              # (M, ..., act)
        with critic_autocast(self.cfg, self.device):
            q_far = self.critics(states.expand(m, *states.shape), drawn).float()              # (N, M, ...)
        push = torch.logsumexp(q_far, dim=1) - q_data                                             # (N, ...)
        return sum(masked_mean(p_h, where) for p_h in push)

    def dt_actions(self, b: Batch) -> torch.Tensor:
        """Line 10: the DT's actions a^ at every step of the window, (B, K, act)."""
        with autocast(self.cfg.precision, self.device):
            return self.model(*self.inputs(b)).float()

    def dt_update(self, b: Batch, a_hat: torch.Tensor) -> dict[str, float]:
        """Line 11: the DT loss, L_DT (the action MSE) for DT and LLM-DT, L_DT plus the critic term of
        eq. (25) for LLM-CRDT, and one optimiser step."""
        mask, row = b["mask"], {}
        dt_loss = masked_mean(((a_hat - b["actions"]) ** 2).sum(-1), mask)                # L_DT
        loss = dt_loss
        pulled = self.regularised and self.cfg.lam > 0
        if self.regularised:
            q_term, q_pi = self.critic_term(b, a_hat)
            if pulled:
                loss = dt_loss + q_term
                a_hat.retain_grad()  # for the two terms' pulls on a^, read after the backward pass
            q_real = q_pi.detach()[mask]
            row.update({"losses/q_term": q_term.item(), "q/mean": q_real.mean().item(),
                        "q/std": q_real.std().item() if q_real.numel() > 1 else 0.0})
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        if pulled:  # dL_DT/da^ in closed form (the masked mean of squares); the Q term's is the rest
            m = mask.to(a_hat.dtype)[..., None]
            g_dt = 2.0 * (a_hat.detach() - b["actions"]) * m / m.sum().clamp(min=1.0)
            row.update({"grad/dt": g_dt.norm().item(), "grad/q_term": (a_hat.grad - g_dt).norm().item()})
        nn.utils.clip_grad_norm_(self.actor_params, self.cfg.grad_clip)
        self.optim.step()
        self.schedule.step()
        row["losses/dt"] = dt_loss.item()
        row["losses/action_mse"] = row["losses/dt"] / self.act_dim  # per action component
        return row

    def critic_term(self, b: Batch, a_hat: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Eq. (25)'s critic term -lambda mean Q_phi1(s_i, a^_i), Q in the rewards' units, and Q itself
        (B, K). The gradient reaches the DT through a^, never the critic's weights. lambda = 0 keeps
        the term out of the graph, so the DT trains exactly as LLM-DT's (same seed, same segments)
        and LLM-CRDT - LLM-DT measures the critic and nothing else."""
        cfg, mask = self.cfg, b["mask"]
        with frozen(self.critics), torch.set_grad_enabled(cfg.lam > 0):
            q_pi = self.q1(b["states"], a_hat if cfg.lam > 0 else a_hat.detach())           # (B, K)
        scale = 1.0
        if cfg.lam_mode == "normalised":  # departure: TD3+BC's and QT's division by the mean |Q|
            scale = masked_mean(q_pi.abs(), mask).detach().clamp(min=1e-6)
        return -cfg.lam * masked_mean(q_pi, mask) / scale, q_pi

    def soft_update(self) -> None:
        """Line 12, eq. (26): the target critics and the target DT follow by rho."""
        soft_update(self.target_critics, self.critics, self.cfg.rho)
        soft_update_trainable(self.target_dt, self.model, self.cfg.rho)

    # -- departures and plumbing ---------------------------------------------------------------
    def scaled(self, rewards: torch.Tensor) -> torch.Tensor:
        """The rewards in the critics' units. Departure ``critic_reward_scale``: the critics learn Q
        of the rewards times a factor (every Q reported is divided back, :func:`~.build.q1`)."""
        if self.cfg.critic_reward_scale == 1.0:
            return rewards
        return rewards * self.cfg.critic_reward_scale

    def warm_up_critics(self, data: OfflineDataset, rng: np.random.Generator) -> list[float]:
        """Departure ``critic_warmup``: before the first step, Monte-Carlo evaluation of the data's
        actions. Both critics regress onto the discounted return G(s, a) of B x K rows of the data a
        step (as many transitions as a DT step sees); the target critics then start from them.
        Without it the bootstrap of eq. (23) carries value back at the pace of rho: after 800 steps
        the targets still hold 0.995^800 ~ 2 % of their random initialisation. Returns the losses
        in MB/J squared."""
        cfg = self.cfg
        rows = view_rows(data)
        g = torch.as_tensor(discounted_returns(data, cfg.gamma) * cfg.critic_reward_scale,
                            dtype=torch.float32, device=self.device)
        obs = torch.as_tensor(data.observations, device=self.device)
        act = torch.as_tensor(data.actions, device=self.device)
        losses = []
        for _ in range(cfg.critic_warmup):
            idx = torch.as_tensor(rows[rng.integers(0, len(rows), cfg.batch_size * cfg.context_len)],
                                  device=self.device)
            every = torch.ones_like(g[idx], dtype=torch.bool)
            losses.append(self.critic_step(obs[idx], act[idx], g[idx], every) / cfg.critic_reward_scale ** 2)
        self.target_critics.load_state_dict(self.critics.state_dict())
        return losses

    def q1(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Q_phi1(s, a) of the online critic in the rewards' units (MB/J)."""
        return q1(self.critics, self.cfg, self.device, states, actions)

    def batch(self, segments: dict[str, np.ndarray]) -> Batch:
        """Sampled segments as tensors on the learner's device."""
        return {k: torch.as_tensor(v, device=self.device) for k, v in segments.items()}

    @staticmethod
    def inputs(b: Batch) -> tuple[torch.Tensor, ...]:
        """The DT's inputs of a batch, in :meth:`~..dt.DecisionTransformer.forward`'s order."""
        return b["returns_to_go"], b["states"], b["actions"], b["timesteps"], b["mask"]


def lr_factor(cfg: DTConfig, step: int) -> float:
    """The DT's learning rate at ``step`` as a fraction of its configured one: a linear warm-up over
    ``warmup_steps``, then constant (``lr_schedule: constant``) or a cosine from 1 down to
    ``lr_final`` at the last step (``cosine``, as most DT trainers decay, so that the last iterate
    settles instead of jumping)."""
    warm = min(1.0, (step + 1) / max(1, cfg.warmup_steps))
    if cfg.lr_schedule == "constant":
        return warm
    progress = min(1.0, max(0.0, (step - cfg.warmup_steps) / max(1, cfg.steps - 1 - cfg.warmup_steps)))
    return warm * (cfg.lr_final + (1.0 - cfg.lr_final) * 0.5 * (1.0 + math.cos(math.pi * progress)))


def make_optimizer(model: DecisionTransformer, cfg: DTConfig) -> torch.optim.Optimizer:
    """AdamW over the DT's trainable parameters: the encoder and decoder at ``lr``, the trainable
    backbone part (LoRA adapters, or every weight of the plain DT) at ``lr_backbone`` or ``lr``.
    fused: the whole update in one kernel a parameter group (a DT step at ``cpu``, AVX512+AMX:
    0.186 -> 0.176 s against the per-tensor loops of ``foreach``)."""
    backbone = [p for p in model.transformer.parameters() if p.requires_grad]
    heads = [p for p in model.encoder_parameters() + model.decoder_parameters() if p.requires_grad]
    groups = [{"params": heads, "lr": cfg.lr}]
    if backbone:
        groups.append({"params": backbone, "lr": cfg.lr_backbone or cfg.lr})
    return torch.optim.AdamW(groups, weight_decay=cfg.weight_decay, fused=True)


@torch.no_grad()
def soft_update_trainable(target: nn.Module, source: nn.Module, rho: float) -> None:
    """Eq. (26) over the parameters that train (the frozen ones are shared, :func:`~.build.share_frozen`)."""
    pairs = [(t, s) for t, s in zip(target.parameters(), source.parameters()) if s.requires_grad]
    if pairs:
        torch._foreach_lerp_([t for t, _ in pairs], [s for _, s in pairs], rho)

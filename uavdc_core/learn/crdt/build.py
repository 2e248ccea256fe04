"""The networks of a decision transformer (Fig. 3) and of LLM-CRDT's twin critics, built from a
config, and Q read in the rewards' units."""
from __future__ import annotations

import torch
from torch import nn

from ..backbones import apply_lora, load_backbone
from ..dt import DecisionTransformer
from ..networks import CriticEnsemble
from ..torch_support import autocast
from .config import DTConfig, dt_method

__all__ = ["build_dt", "build_critics", "CRITIC_SEED_OFFSET", "TOKEN_EMBEDDINGS", "critic_autocast", "q1",
           "share_frozen"]

TOKEN_EMBEDDINGS = ("wte.weight", "embed_tokens.weight")
"""The backbone's token embeddings: never used (the DT feeds ``inputs_embeds``), so never saved or
averaged."""

CRITIC_SEED_OFFSET = 7_777
"""The critics' random stream: their seed is the run's plus this, so adding them leaves every other
random draw of the run (the DT's) as it was."""


def build_dt(method: str, cfg: DTConfig, obs_dim: int, act_dim: int, horizon: int,
             rtg_scale: float, seed: int = 0) -> DecisionTransformer:
    """The DT of a method: backbone (pre-trained or random), adaptation (LoRA / frozen / full),
    encoder and decoder. The seed fixes every freshly initialised weight."""
    spec = dt_method(method)
    torch.manual_seed(seed)
    backbone, info = load_backbone(cfg.backbone, cfg.n_layers, pretrained=spec.pretrained)
    rank = cfg.lora_rank if spec.pretrained else "full"  # a random backbone has nothing to adapt
    backbone = apply_lora(backbone, rank, cfg.lora_alpha)
    return DecisionTransformer(backbone, info.hidden, obs_dim, act_dim, horizon, rtg_scale, info)


def build_critics(cfg: DTConfig, obs_dim: int, act_dim: int, seed: int | None = None) -> CriticEnsemble:
    """The critics Q_phi1 ... Q_phi_N (``n_critics``; the paper's twin critics at 2); with ``seed``,
    initialised from their own random stream (:data:`CRITIC_SEED_OFFSET`). Without it (weights about
    to be loaded) the global stream is used."""
    if seed is None:
        return CriticEnsemble(obs_dim, act_dim, n=cfg.n_critics, hidden=cfg.critic_hidden,
                              layers=cfg.critic_layers)
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed + CRITIC_SEED_OFFSET)
        return CriticEnsemble(obs_dim, act_dim, n=cfg.n_critics, hidden=cfg.critic_hidden,
                              layers=cfg.critic_layers)


def critic_autocast(cfg: DTConfig, device: torch.device):
    """The critics' precision: the DT's, or fp32 (departure ``critic_precision: fp32``: bf16 values
    near Q = 0.03 lie 1-2e-4 apart, the size of one action's effect on a slot)."""
    if cfg.critic_precision == "fp32":
        return autocast("fp32", device)
    return autocast(cfg.precision, device)


def q1(critics: CriticEnsemble, cfg: DTConfig, device: torch.device, states: torch.Tensor,
       actions: torch.Tensor) -> torch.Tensor:
    """Q_phi1(s, a) in the rewards' units (MB/J): the critics' reward scale divided out."""
    with critic_autocast(cfg, device):
        return critics.critics[0](states, actions).float() / cfg.critic_reward_scale


def share_frozen(target: nn.Module, source: nn.Module) -> None:
    """Let the target DT use the online DT's frozen tensors (they never change): no second copy
    of the pre-trained backbone in memory, and eq. (26) only has the trainable part to mix."""
    for (_, t), (_, s) in zip(target.named_parameters(), source.named_parameters()):
        if not s.requires_grad:
            t.data = s.data

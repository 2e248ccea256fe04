"""Parameter counts of the decision transformers (Table II), of a built model or of a backbone's
config alone (on the meta device: no memory, no weights)."""
from __future__ import annotations

import copy
from typing import Any

import torch
from torch import nn

from ..backbones import apply_lora, backbone_family
from ..dt import DecisionTransformer
from ..networks import CriticEnsemble
from .build import TOKEN_EMBEDDINGS

__all__ = ["count_parameters", "parameter_counts"]


def count_parameters(backbone_config, n_devices: int, lora_rank: int | str, lora_alpha: float = 32.0,
                     *, horizon: int = 500, act_dim: int = 3, critics: bool = True,
                     critic_hidden: int = 512, critic_layers: int = 3) -> dict[str, Any]:
    """Parameters of LLM-CRDT (Table II), counted on the meta device (no memory, no weights).

    :param backbone_config: a transformers config, e.g. ``transformers.GPT2Config()`` (GPT-2 124M).
    :param n_devices: N; the state has 2 + 2N entries.
    :param lora_rank: r (0: frozen backbone, no adapters) or ``"full"``.
    :return: ``backbone`` (pre-trained weights, adapters excluded), ``lora``, ``encoder``,
        ``decoder``, ``critics`` (the two online critics; targets are copies, not parameters of
        the model), ``total`` (every parameter, as the paper's Table II counts them),
        ``token_embeddings`` (the backbone's token-embedding table, part of ``total`` but never
        read: the DT feeds ``inputs_embeds``), ``used`` (``total`` without them), ``trainable``
        (the parameters that train, never the token embeddings) and ``trainable_fraction``
        (``trainable`` / ``total``, the paper's share).
    """
    from transformers import AutoModel
    obs_dim = 2 + 2 * int(n_devices)
    with torch.device("meta"):
        backbone = AutoModel.from_config(copy.deepcopy(backbone_config))
        backbone_family(backbone.config)
        backbone = apply_lora(backbone, lora_rank, lora_alpha)
        model = DecisionTransformer(backbone, int(backbone_config.hidden_size), obs_dim, act_dim, horizon)
        ens = CriticEnsemble(obs_dim, act_dim, 2, critic_hidden, critic_layers) if critics else nn.Identity()
    return parameter_counts(model, ens)


def parameter_counts(model: DecisionTransformer, critics: nn.Module | None) -> dict[str, Any]:
    """The counts of :func:`count_parameters` for a built model and its critics (None: no critics)."""
    n = {"lora": 0, "backbone": 0}
    for name, p in model.transformer.named_parameters():
        n["lora" if "lora_" in name else "backbone"] += p.numel()
    n["encoder"] = sum(p.numel() for p in model.encoder_parameters())
    n["decoder"] = sum(p.numel() for p in model.decoder_parameters())
    n["critics"] = sum(p.numel() for p in critics.parameters()) if critics is not None else 0
    n["total"] = sum(p.numel() for p in model.parameters()) + n["critics"]
    n["token_embeddings"] = sum(p.numel() for name, p in model.named_parameters() if name.endswith(TOKEN_EMBEDDINGS))
    n["used"] = n["total"] - n["token_embeddings"]
    n["trainable"] = sum(p.numel() for name, p in model.named_parameters()
                         if p.requires_grad and not name.endswith(TOKEN_EMBEDDINGS)) + n["critics"]
    n["trainable_fraction"] = n["trainable"] / n["total"]
    return n

"""The small torch building blocks shared by every learned method: MLPs, critics, soft updates."""
from __future__ import annotations

import copy

import torch
from torch import nn

__all__ = ["mlp", "Critic", "CriticEnsemble", "TanhActor", "soft_update", "frozen_copy"]


def mlp(in_dim: int, out_dim: int, hidden: int = 256, layers: int = 2,
        activation: type[nn.Module] = nn.ReLU, layer_norm: bool = False) -> nn.Sequential:
    """``layers`` hidden layers of width ``hidden``, then a linear output layer."""
    mods: list[nn.Module] = []
    d = in_dim
    for _ in range(layers):
        mods.append(nn.Linear(d, hidden))
        if layer_norm:
            mods.append(nn.LayerNorm(hidden))
        mods.append(activation())
        d = hidden
    mods.append(nn.Linear(d, out_dim))
    return nn.Sequential(*mods)


class Critic(nn.Module):
    """Q(s, a): an MLP on the concatenated state and action. The paper's critics (Section V):
    three layers of 512 units with Mish activations."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: int = 512, layers: int = 3,
                 activation: type[nn.Module] = nn.Mish):
        super().__init__()
        self.net = mlp(obs_dim + act_dim, 1, hidden, layers, activation)

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([obs, act], dim=-1)).squeeze(-1)  # (...,)


class CriticEnsemble(nn.Module):
    """N independent critics evaluated together: output (N, ...). N = 2 gives twin critics
    (TD3, LLM-CRDT); N = 4 is the paper's SAC-N."""

    def __init__(self, obs_dim: int, act_dim: int, n: int = 2, hidden: int = 512, layers: int = 3,
                 activation: type[nn.Module] = nn.Mish):
        super().__init__()
        self.critics = nn.ModuleList(Critic(obs_dim, act_dim, hidden, layers, activation) for _ in range(n))

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        return torch.stack([q(obs, act) for q in self.critics], dim=0)  # (N, ...)


class TanhActor(nn.Module):
    """A deterministic policy a = tanh(MLP(s)) in the action box [-1, 1]^act_dim."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: int = 256, layers: int = 2):
        super().__init__()
        self.net = mlp(obs_dim, act_dim, hidden, layers)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.net(obs))


@torch.no_grad()
def soft_update(target: nn.Module, source: nn.Module, rho: float) -> None:
    """theta' <- rho theta + (1 - rho) theta', eq. (26), over parameters (buffers are copied)."""
    for t, s in zip(target.parameters(), source.parameters()):
        t.lerp_(s, rho)
    for t, s in zip(target.buffers(), source.buffers()):
        t.copy_(s)


def frozen_copy(module: nn.Module) -> nn.Module:
    """A deep copy with gradients disabled, the starting point of a target network."""
    target = copy.deepcopy(module)
    for p in target.parameters():
        p.requires_grad_(False)
    return target

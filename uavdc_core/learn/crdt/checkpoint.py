"""A trained decision transformer and its checkpoints (SB3-like ``save`` / ``load``).

A checkpoint holds the trainable tensors only, never the frozen pre-trained weights (the backbone
loader gives them back), with the config and the training record beside them; ``half`` is the
budget check's checkpoint at half the steps.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import torch
from torch import nn

from ...checks import checkpoint_file
from ..backbones import BackboneInfo
from ..dt import DecisionTransformer
from ..networks import CriticEnsemble
from ..torch_support import resolve_device
from .build import TOKEN_EMBEDDINGS, build_critics, build_dt, q1
from .config import DTConfig
from .control import DTController
from .parameters import parameter_counts

__all__ = ["TrainedDT", "trainable_state", "CHECKPOINT_FILES"]

CHECKPOINT_FILES = {"last": "dt.safetensors", "half": "dt_half.safetensors"}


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
        return parameter_counts(self.model, self.critics)

    @property
    def n_trainable(self) -> int:
        return int(self.parameter_counts["trainable"])

    @property
    def n_total(self) -> int:
        """The parameters the model uses: the backbone's token-embedding table, never read (the DT
        feeds ``inputs_embeds``), is not among them (SmolLM2's is 28 M of a one-block DT's 32 M)."""
        return int(self.parameter_counts["used"])

    def q1(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Q_phi1(s, a) of the trained critics in the rewards' units (MB/J)."""
        if self.critics is None:
            raise ValueError(f"a {self.method} model has no critics: Q is for llm_crdt")
        return q1(self.critics, self.cfg, next(self.critics.parameters()).device, states, actions)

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
        save_file(trainable_state(self.model), str(folder / CHECKPOINT_FILES["last"]))
        if self.half_state is not None:
            save_file(self.half_state, str(folder / CHECKPOINT_FILES["half"]))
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
        folder = Path(folder)
        weights = checkpoint_file(folder, checkpoint, CHECKPOINT_FILES)
        meta = json.loads((folder / "trained_dt.json").read_text())
        cfg = DTConfig(**meta["cfg"])
        dev = resolve_device(device or cfg.device, "device")
        model = build_dt(meta["method"], cfg, meta["obs_dim"], meta["act_dim"], meta["horizon"],
                         meta["rtg_scale"], meta["seed"])
        state = load_file(str(weights))
        expected = set(trainable_state(model))
        if set(state) != expected:
            raise ValueError(f"{folder}: stored tensors do not match the rebuilt model "
                             f"(missing {sorted(expected - set(state))[:5]}, "
                             f"unexpected {sorted(set(state) - expected)[:5]})")
        model.load_state_dict(state, strict=False)
        critics = None
        if (folder / "critics.safetensors").is_file():
            critics = build_critics(cfg, meta["obs_dim"], meta["act_dim"])
            critics.load_state_dict(load_file(str(folder / "critics.safetensors")))
            critics.to(dev)
        return cls(meta["method"], cfg, model.to(dev).eval(), critics, meta["obs_dim"], meta["act_dim"],
                   meta["horizon"], meta["rtg_scale"], meta["default_target_return"], meta["seed"],
                   meta["log"], [tuple(c) for c in meta["curve"]], meta["wall_s"])


def trainable_state(model: nn.Module) -> dict[str, torch.Tensor]:
    """Trainable tensors by name, without the token embedding (inputs_embeds bypasses it, so it
    never changes from its initial value)."""
    return {n: p.detach().cpu().contiguous() for n, p in model.named_parameters()
            if p.requires_grad and not n.endswith(TOKEN_EMBEDDINGS)}

"""Polyak averaging of a DT's trainable weights (:attr:`~.config.DTConfig.ema`), a departure from
the paper: with a constant learning rate the last iterate jumps between checkpoints, while the
average, like the target DT of eq. (26), moves slowly."""
from __future__ import annotations

from contextlib import contextmanager

import torch
from torch import nn

from .build import TOKEN_EMBEDDINGS

__all__ = ["WeightAverage"]


class WeightAverage:
    """The moving average of a model's trainable weights (:attr:`DTConfig.ema`).

    Training moves the model's own tensors; :meth:`swapped` puts the average in their place for as
    long as a checkpoint is evaluated or copied, and :meth:`install` leaves it there for good."""

    def __init__(self, model: nn.Module, decay: float):
        self.decay, self.t = float(decay), 0
        # The token embeddings train in name only (the DT feeds inputs_embeds): their average is
        # themselves, and averaging SmolLM2's 28 M of them cost a tenth of a DT step.
        self.params = [p for n, p in model.named_parameters() if p.requires_grad and not n.endswith(TOKEN_EMBEDDINGS)]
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

"""Q-guided inference for LLM-CRDT, beyond the paper (issue 21, item 5): QT's way of picking actions
(Hu et al., "Q-value Regularized Transformer", ICML 2024), on our DT and critics.

Algorithm 3 flies the one action the DT proposes for the return it is asked for. Here the DT is asked
for several returns at once -- the whole returns-to-go track of the context scaled by each factor --
and the trained twin critics score the candidate actions; the UAV flies the one with the largest
min_h Q_phi_h(s_t, a). The track the context keeps is Algorithm 3's own (R^_{t+1} = R^_t - r_t), so
only the choice among candidates differs. The book reports it as its own row, "LLM-CRDT + Q-guided
inference", never in place of Algorithm 3.
"""
from __future__ import annotations

from typing import Sequence

import torch

from .crdt import DTController, TrainedDT, _critic_autocast

__all__ = ["DEFAULT_FACTORS", "QGuidedController"]

DEFAULT_FACTORS = (0.8, 0.9, 1.0, 1.1, 1.2)
"""The asks of each step, as multiples of Algorithm 3's returns-to-go."""


class QGuidedController(DTController):
    """Algorithm 3 with the action chosen among candidates by the critics (see the module)."""

    def __init__(self, trained: TrainedDT, target_return: float | None = None,
                 factors: Sequence[float] = DEFAULT_FACTORS):
        if trained.critics is None:
            raise ValueError(f"Q-guided inference needs critics: a {trained.method} model has none")
        factors = tuple(float(f) for f in factors)
        if not factors or min(factors) <= 0:
            raise ValueError(f"factors must be positive multiples of the returns-to-go, got {factors}")
        self.trained, self.factors = trained, factors
        R1 = trained.default_target_return if target_return is None else float(target_return)
        super().__init__(trained.model, trained.cfg.context_len, R1, trained.cfg.precision)

    def decide(self) -> torch.Tensor:
        E, M = self.states.shape[0], len(self.factors)
        f = torch.tensor(self.factors, device=self.device).repeat(E)                     # (E*M,)
        candidates = self.actions_for(self.rtg.repeat_interleave(M, 0) * f[:, None])     # (E*M, act)
        s_t = self.states[:, -1].repeat_interleave(M, 0)                                 # (E*M, obs)
        with _critic_autocast(self.trained.cfg, self.device):
            q = self.trained.critics(s_t, candidates.clamp(-1.0, 1.0)).float().min(dim=0).values  # (E*M,)
        best = q.view(E, M).argmax(dim=1)                                                # (E,)
        return candidates.view(E, M, -1)[torch.arange(E, device=self.device), best]

"""Algorithm 3's a^_t without recomputing what one slot's slide of the context leaves unchanged.

Each slot the controller's context slides by one step: the oldest (R^, s, a) drops out, a_{t-1}
replaces its placeholder and (R^_t, s_t) come in. The tokens of the other K - 2 steps are the same
numbers as one slot before. With a one-block Llama backbone (the ``cpu`` profile's) a token's keys and
values in that block depend on the token alone, so they can be kept between slots: only the three new
tokens go through the encoder and the key and value projections, and the block then runs at the one
row a^_t is read from (:func:`~..backbones.last_block_rows`, the same code as training's forward).

The rotary embedding is applied at every call, at the positions the full pass would give (they count
the window's real tokens and so shift as it slides): the keys kept are those before it. The result is
the full pass's, :meth:`~..dt.DecisionTransformer.last_action`, up to the rounding of matmuls of other
shapes (tests/test_dt.py compares the two over whole episodes). With deeper backbones a token's
hidden state in a later block depends on the tokens before it, which the slide changes: there is
nothing to keep, and :class:`~.control.DTController` takes the full pass.
"""
from __future__ import annotations

from typing import Any

import torch

from ..backbones import last_block_kv, last_block_rows, one_block_llama, rotary
from ..dt import DecisionTransformer

__all__ = ["SlidingContext"]

Inputs = tuple[torch.Tensor, ...]
"""The DT's inputs in :meth:`~..dt.DecisionTransformer.last_action`'s order: returns-to-go (E, K),
states (E, K, obs), actions (E, K, act), timesteps (E, K), mask (E, K)."""


class SlidingContext:
    """a^_t of a one-block Llama DT for E contexts, keeping the block's keys and values between calls.

    A call whose inputs are the last call's slid by one step (checked on the numbers, every call)
    computes the three new tokens only; any other call (the first of an episode, a context that did
    not slide) takes every token. Inference only: the model must not change between calls (the
    controller starts a new one with each batch of episodes).
    """

    def __init__(self, model: DecisionTransformer):
        if not self.applies(model):
            raise ValueError("SlidingContext needs a DT on a one-block Llama backbone")
        self.model = model
        self.held: dict[str, Any] | None = None   # the last call's inputs and the block's keys and values

    @staticmethod
    def applies(model: DecisionTransformer) -> bool:
        return one_block_llama(model.transformer)

    @torch.no_grad()
    def __call__(self, returns_to_go, states, actions, timesteps, mask) -> torch.Tensor:
        """a^_t (E, act_dim), as ``model.last_action(...)`` gives it."""
        m, inputs = self.model, (returns_to_go, states, actions, timesteps, mask)
        T = 3 * states.shape[1] - 1                                  # the window's tokens but a_t
        tok_mask = mask.to(torch.long).repeat_interleave(3, dim=1)[:, :T]
        positions = (tok_mask.cumsum(dim=1) - 1).clamp(min=0)        # as DecisionTransformer.tokens
        if self.held is not None and slid(self.held["inputs"], inputs):
            two = m.tokens(*(x[:, -2:] for x in inputs))[0]          # (E, 6, C): steps t-1 and t
            new = two[:, 2:5]                                        # a_{t-1}, R^_t, s_t
            k_new, v_new = last_block_kv(m.transformer, new)         # (E, Hkv, 3, D)
            k = torch.cat([self.held["k"][:, :, 3:], k_new], dim=2)  # (E, Hkv, T, D)
            v = torch.cat([self.held["v"][:, :, 3:], v_new], dim=2)
            h_row = new[:, 2:]                                       # (E, 1, C)
        else:
            h = m.tokens(*inputs)[0][:, :T]                          # (E, T, C)
            k, v = last_block_kv(m.transformer, h)
            h_row = h[:, T - 1:]
        cos, sin = rotary(m.transformer, h_row, positions)
        rows = torch.tensor([T - 1], device=states.device)          # s_t's token
        out = last_block_rows(m.transformer, h_row, k, v, cos, sin, tok_mask, rows)[:, 0]
        self.held = {"inputs": tuple(x.clone() for x in inputs), "k": k, "v": v}
        return torch.tanh(m.predict_action(out))                    # (E, act_dim)


def slid(before: Inputs, now: Inputs) -> bool:
    """``now`` is ``before`` moved on by one step: every step but the newest equals the next one of
    ``before``, the action of the step before the newest excepted (it was the placeholder)."""
    if any(a.shape != b.shape for a, b in zip(before, now)):
        return False
    r0, s0, a0, t0, m0 = before
    r1, s1, a1, t1, m1 = now
    return (torch.equal(r1[:, :-1], r0[:, 1:]) and torch.equal(s1[:, :-1], s0[:, 1:])
            and torch.equal(a1[:, :-2], a0[:, 1:-1]) and torch.equal(t1[:, :-1], t0[:, 1:])
            and torch.equal(m1[:, :-1], m0[:, 1:]))

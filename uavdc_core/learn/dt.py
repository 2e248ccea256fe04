"""The decision transformer of Fig. 3 (Section III-B) around any causal-LM backbone (Section IV-B).

Data encoder -> causal transformer -> action decoder:

* the encoder maps each return-to-go R^_i, state s_i and action a_i of the K most recent steps to
  a token of the backbone's width with three linear layers, adds a learned embedding of the
  timestep i (eq. 18) and applies a LayerNorm;
* the tokens (R^, s, a) x K are interleaved into one sequence of 3K tokens and fed to the
  backbone through ``inputs_embeds`` (its word embeddings are never used);
* the decoder reads the outputs at the *state* tokens (they have seen R^_i and s_i but not a_i)
  and predicts a^_i = tanh(Linear(s_i^out)) in the action box [-1, 1]^3 (eq. 20; the tanh keeps the
  critics of LLM-CRDT inside the box they were trained on).

Short contexts are left-padded; ``mask`` marks the real steps. The backbone is given explicit
``position_ids`` that count real tokens only (the cumulative sum of the mask), so the first real
token is always position 0: left padding then changes no output at a real position, for GPT-2's
learned absolute positions and Llama's rotary ones alike. We keep the backbone's own positions
rather than zeroing them (as the original DT does for GPT-2) because the pre-trained weights were
learned with them; the timestep embedding is the only positional signal *we* add.
"""
from __future__ import annotations

import torch
from torch import nn

from .backbones import BackboneInfo, hidden_at

__all__ = ["DecisionTransformer"]


class DecisionTransformer(nn.Module):
    """pi_theta(a_i | R^_{<=i}, s_{<=i}, a_{<i}) over a window of K steps.

    :param backbone: a Hugging Face base model (GPT-2 or Llama style, possibly a peft wrapper)
        accepting ``inputs_embeds``, ``attention_mask`` and ``position_ids``.
    :param hidden: the backbone's hidden size d.
    :param obs_dim: state dimension (2 + 2N).
    :param act_dim: action dimension (3).
    :param horizon: the largest timestep; the time embedding covers 0..horizon.
    :param rtg_scale: R^ is divided by it so the return tokens are O(1).
    """

    def __init__(self, backbone: nn.Module, hidden: int, obs_dim: int, act_dim: int = 3,
                 horizon: int = 500, rtg_scale: float = 1.0, info: BackboneInfo | None = None):
        super().__init__()
        if rtg_scale <= 0:
            raise ValueError(f"rtg_scale must be > 0, got {rtg_scale!r}")
        self.obs_dim, self.act_dim, self.horizon, self.hidden = obs_dim, act_dim, horizon, hidden
        self.rtg_scale = float(rtg_scale)
        self.backbone_info = info
        # data encoder (eq. 18)
        self.embed_timestep = nn.Embedding(horizon + 1, hidden)
        self.embed_return = nn.Linear(1, hidden)
        self.embed_state = nn.Linear(obs_dim, hidden)
        self.embed_action = nn.Linear(act_dim, hidden)
        self.embed_ln = nn.LayerNorm(hidden)
        self.transformer = backbone
        # action decoder (eq. 20)
        self.predict_action = nn.Linear(hidden, act_dim)

    def forward(self, returns_to_go: torch.Tensor, states: torch.Tensor, actions: torch.Tensor,
                timesteps: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """Predicted actions a^_i at every step of the window.

        :param returns_to_go: (B, K) unscaled R^_i.
        :param states: (B, K, obs_dim).
        :param actions: (B, K, act_dim); a_i is visible only to later steps (the action at the
            last step may be anything, e.g. zeros at inference).
        :param timesteps: (B, K) int64 slot indices i (0-based).
        :param mask: (B, K) bool or 0/1, True at real steps; padding is on the left.
        :return: (B, K, act_dim) in [-1, 1]; values at padded steps are meaningless.
        """
        K = states.shape[1]
        tokens, tok_mask, position_ids = self.tokens(returns_to_go, states, actions, timesteps, mask)
        states_at = torch.arange(K, device=tokens.device) * 3 + 1                # s_i's token: 3i + 1
        s_out = self._hidden_at(tokens, tok_mask, position_ids, states_at)       # (B, K, C)
        return torch.tanh(self.predict_action(s_out))                           # (B, K, act_dim)

    def last_action(self, returns_to_go: torch.Tensor, states: torch.Tensor, actions: torch.Tensor,
                    timesteps: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """a^_t at the last step of the window only, (B, act_dim): ``forward(...)[:, -1]``, computed
        without the tokens it cannot see (the last action token) and, for Llama backbones, with the
        last block at the last state token only (:func:`~.backbones.hidden_at`). The last
        step must be real (``mask[:, -1]`` True), as in every segment of Algorithm 2."""
        tokens, tok_mask, position_ids = self.tokens(returns_to_go, states, actions, timesteps, mask)
        last_state = torch.tensor([tokens.shape[1] - 2], device=tokens.device)   # s_t's token: 3K - 2
        s_t = self._hidden_at(tokens, tok_mask, position_ids, last_state)[:, 0]  # (B, C)
        return torch.tanh(self.predict_action(s_t))                              # (B, act_dim)

    def _hidden_at(self, tokens, tok_mask, position_ids, rows):
        """The backbone's outputs at the token positions ``rows`` (:func:`~.backbones.hidden_at`). The
        window's last token, a_t, precedes none of the state tokens the decoder reads: it is left out."""
        return hidden_at(self.transformer, tokens[:, :-1], tok_mask[:, :-1], position_ids[:, :-1], rows)

    def tokens(self, returns_to_go, states, actions, timesteps, mask):
        """The data encoder (eq. 18): tokens (B, 3K, C), their mask (B, 3K) and positions (B, 3K)."""
        B, K = states.shape[:2]
        mask = mask.to(torch.long)
        t_emb = self.embed_timestep(timesteps.clamp(0, self.horizon))         # (B, K, C)
        r_tok = self.embed_return(returns_to_go.unsqueeze(-1) / self.rtg_scale) + t_emb
        s_tok = self.embed_state(states) + t_emb                                # (B, K, C)
        a_tok = self.embed_action(actions) + t_emb                              # (B, K, C)
        # interleave (R^_1, s_1, a_1, R^_2, ...): (B, K, 3, C) -> (B, 3K, C)
        tokens = torch.stack([r_tok, s_tok, a_tok], dim=2).reshape(B, 3 * K, self.hidden)
        tokens = self.embed_ln(tokens)
        tok_mask = mask.repeat_interleave(3, dim=1)                             # (B, 3K)
        position_ids = (tok_mask.cumsum(dim=1) - 1).clamp(min=0)                # (B, 3K)
        return tokens, tok_mask, position_ids

    def encoder_parameters(self) -> list[nn.Parameter]:
        """Parameters of the data encoder (eq. 18)."""
        mods = (self.embed_timestep, self.embed_return, self.embed_state, self.embed_action, self.embed_ln)
        return [p for m in mods for p in m.parameters()]

    def decoder_parameters(self) -> list[nn.Parameter]:
        """Parameters of the action decoder (eq. 20)."""
        return list(self.predict_action.parameters())

"""Algorithm 2, lines 5-8: what one training step sees.

* :func:`sample_segments` draws B windows of K steps from the offline trajectories (lines 5-6);
* :func:`n_step_td_targets` turns a window's rewards into the n-step targets of eq. (23) (lines 7-8);
* :func:`returns_to_go` and :func:`discounted_returns` are the per-row returns both read;
* :func:`masked_mean` is every loss's mean over the real (unpadded) steps, so the paper's sums over
  one window keep their relative weight lambda whatever B and K are.
"""
from __future__ import annotations

import numpy as np
import torch

from ...data.offline_data import OfflineDataset

__all__ = ["returns_to_go", "discounted_returns", "view_rows", "sample_segments", "n_step_td_targets",
           "masked_mean"]


def returns_to_go(data: OfflineDataset) -> np.ndarray:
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


def view_rows(data: OfflineDataset) -> np.ndarray:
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


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean of x over the True entries of mask (a zero when none): padding never counts."""
    m = mask.to(x.dtype)
    return (x * m).sum() / m.sum().clamp(min=1.0)

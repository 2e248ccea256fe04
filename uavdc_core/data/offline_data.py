"""The offline dataset container D = {tau_e} (Section III-B): episodes as arrays in memory.

Every offline learner trains from an :class:`OfflineDataset`: episodes concatenated along the
first axis, with ``episode_offsets`` marking where each starts. Subsets are views (an index
array of episodes), never copies of the data. Collection and Minari I/O live in
:mod:`uavdc_core.pipeline.datasets`; this module depends on nothing else of the project, so a learner
that reads datasets does not depend on how they were collected.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["OfflineDataset"]


@dataclass
class OfflineDataset:
    """Episodes stored end to end.

    ``observations[i]`` is s_t, ``next_observations[i]`` is s_{t+1}; ``terminations[i]`` is True
    when s_{t+1} is terminal (every device empty), ``truncations[i]`` when the horizon cut the
    episode there.
    """

    observations: np.ndarray      # (sum T_e, obs_dim) float32
    actions: np.ndarray           # (sum T_e, 3) float32 in [-1, 1]
    rewards: np.ndarray           # (sum T_e,) float32, MB/J
    next_observations: np.ndarray  # (sum T_e, obs_dim) float32
    terminations: np.ndarray      # (sum T_e,) bool
    truncations: np.ndarray       # (sum T_e,) bool
    episode_offsets: np.ndarray   # (E + 1,) int64: episode e is rows offsets[e]:offsets[e+1]
    metadata: dict[str, Any] = field(default_factory=dict)
    episode_index: np.ndarray | None = None
    """Which episodes this view holds (None: all). Set by :meth:`subset`."""

    # -- episodes ------------------------------------------------------------------------------
    @property
    def episodes(self) -> np.ndarray:
        n_all = len(self.episode_offsets) - 1
        return np.arange(n_all) if self.episode_index is None else self.episode_index

    @property
    def n_episodes(self) -> int:
        return int(len(self.episodes))

    @property
    def obs_dim(self) -> int:
        return int(self.observations.shape[1])

    @property
    def act_dim(self) -> int:
        return int(self.actions.shape[1])

    def episode_slice(self, e: int) -> slice:
        """Rows of the e-th episode of this view."""
        k = int(self.episodes[e])
        return slice(int(self.episode_offsets[k]), int(self.episode_offsets[k + 1]))

    @property
    def lengths(self) -> np.ndarray:
        k = self.episodes
        return (self.episode_offsets[k + 1] - self.episode_offsets[k]).astype(int)

    @property
    def returns(self) -> np.ndarray:
        """g(tau_e) = sum_t r_t of each episode of this view."""
        csum = np.concatenate([[0.0], np.cumsum(self.rewards, dtype=float)])
        k = self.episodes
        return csum[self.episode_offsets[k + 1]] - csum[self.episode_offsets[k]]

    @property
    def rows(self) -> np.ndarray:
        """Row indices (into the full arrays) of every transition of this view."""
        if self.episode_index is None:
            return np.arange(len(self.rewards))
        return np.concatenate([np.arange(self.episode_offsets[k], self.episode_offsets[k + 1])
                               for k in self.episodes]) if self.n_episodes else np.zeros(0, int)

    def subset(self, fraction: float, seed: int = 0) -> "OfflineDataset":
        """A view of a random ``fraction`` (0, 1] of this view's episodes (at least one)."""
        if not isinstance(fraction, (int, float)) or not 0.0 < fraction <= 1.0:
            raise ValueError(f"fraction must lie in (0, 1], got {fraction!r}")
        n = max(1, int(round(fraction * self.n_episodes)))
        chosen = np.sort(np.random.default_rng(seed).permutation(self.episodes)[:n])
        view = OfflineDataset(self.observations, self.actions, self.rewards, self.next_observations,
                              self.terminations, self.truncations, self.episode_offsets,
                              dict(self.metadata), chosen)
        view.metadata["subset"] = {"fraction": float(fraction), "seed": int(seed), "episodes": int(n)}
        return view

    def transitions(self) -> dict[str, np.ndarray]:
        """(s, a, r, s', done) arrays of this view for the MLP baselines; done = terminated only
        (a truncated episode bootstraps)."""
        r = self.rows
        return {"observations": self.observations[r], "actions": self.actions[r],
                "rewards": self.rewards[r], "next_observations": self.next_observations[r],
                "dones": self.terminations[r].astype(np.float32)}

    @classmethod
    def from_episodes(cls, episodes: list[dict[str, np.ndarray]], metadata: dict[str, Any] | None = None
                      ) -> "OfflineDataset":
        """Build from a list of episodes, each a dict with ``observations`` (T+1, obs_dim)
        (the last is the final next-state), ``actions`` (T, 3), ``rewards`` (T,),
        ``terminations`` (T,) and ``truncations`` (T,)."""
        if not episodes:
            raise ValueError("an OfflineDataset needs at least one episode")
        obs = [np.asarray(e["observations"], np.float32) for e in episodes]
        lengths = [len(e["actions"]) for e in episodes]
        for o, t in zip(obs, lengths):
            if len(o) != t + 1:
                raise ValueError("each episode's observations must hold T + 1 states (the last "
                                 f"is the final next state): got {len(o)} for T = {t}")
        return cls(
            observations=np.concatenate([o[:-1] for o in obs]),
            actions=np.concatenate([np.asarray(e["actions"], np.float32) for e in episodes]),
            rewards=np.concatenate([np.asarray(e["rewards"], np.float32) for e in episodes]),
            next_observations=np.concatenate([o[1:] for o in obs]),
            terminations=np.concatenate([np.asarray(e["terminations"], bool) for e in episodes]),
            truncations=np.concatenate([np.asarray(e["truncations"], bool) for e in episodes]),
            episode_offsets=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
            metadata=dict(metadata or {}),
        )

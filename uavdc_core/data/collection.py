"""Collecting offline trajectories D = {tau_e} (Section III-B): the reset seeds of a collection,
its settings (the ``dataset`` section of a profile) and a behaviour agent as a batched controller
of the one episode loop, :func:`~uavdc_core.sim.evaluation.run_episodes`."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..checks import Checked, flag, integer, number, spec
from .offline_data import OfflineDataset

__all__ = ["DatasetConfig", "COLLECTION_SEED_STRIDE", "collection_seeds", "dataset_id", "BehaviourCollector",
           "COLLECTION_MODES", "rollout", "policy_dataset"]


# -- collection ----------------------------------------------------------------------------------
COLLECTION_SEED_STRIDE = 100_000
"""Behaviour seed s collects episode e with reset seed seed_base + s * stride + e."""


@dataclass(frozen=True)
class DatasetConfig(Checked):
    """How an offline dataset is collected (the ``dataset`` section of a profile)."""

    SECTION = "dataset"

    n_trajectories: int = spec(1000, integer(1, COLLECTION_SEED_STRIDE))
    """Episodes per dataset (the paper: 1000)."""
    seed_base: int = spec(500_000, integer(100_000))
    """Collection reset seeds start here: above every training seed, below the evaluation seeds."""
    stochastic: bool = spec(True, flag())
    """Explore while collecting: SAC samples its policy, TD3 adds Gaussian noise to its actor."""
    td3_sigma: float = spec(0.1, number(0))
    """Std of TD3's collection noise, in action units (actions are clipped to [-1, 1])."""
    batch_envs: int = spec(50, integer(1))
    """Episodes rolled out in lockstep, one batched policy call per step (speed only)."""


def collection_seeds(profile, cfg: DatasetConfig, seed: int) -> list[int]:
    """Reset seeds of the collected episodes, checked disjoint from the evaluation seeds."""
    first = cfg.seed_base + seed * COLLECTION_SEED_STRIDE
    seeds = list(range(first, first + cfg.n_trajectories))
    if seeds[-1] >= profile.evaluation.seed_base:
        raise ValueError(f"collection seeds up to {seeds[-1]} would reach the evaluation seeds "
                         f"(seed_base={profile.evaluation.seed_base}); lower dataset.seed_base or seed")
    return seeds


def dataset_id(algo: str, seed: int, entry_name: str) -> str:
    """The Minari id of a dataset, ``uavdc/<algo>-s<seed>-<content>-v0``: ``content`` is the start of
    its cache key's hash, so the id names what the data is (the system, the agent, the collection),
    not which profile asked first; two profiles that collect the same data share one entry."""
    return f"uavdc/{algo}-s{int(seed)}-{entry_name.rsplit('-', 1)[-1][:10]}-v0"


COLLECTION_MODES = ("deterministic", "sample", "gaussian")


class BehaviourCollector:
    """A behaviour agent as a batched controller of :func:`~uavdc_core.sim.evaluation.run_episodes`:
    one ``predict`` call per slot for the episodes still running.

    :param model: anything with SB3's ``predict(obs, deterministic=...)`` on a batch of observations.
    :param mode: ``"deterministic"``, ``"sample"`` (the policy's own distribution, SAC) or
        ``"gaussian"`` (deterministic action + N(0, sigma^2) noise, clipped to [-1, 1], TD3).
    :param noise: the generator of the Gaussian noise.
    """

    def __init__(self, model, mode: str, sigma: float, noise: np.random.Generator):
        if mode not in COLLECTION_MODES:
            raise ValueError(f"mode must be one of {COLLECTION_MODES}, got {mode!r}")
        self.model, self.mode, self.sigma, self.noise = model, mode, float(sigma), noise

    def begin_episodes(self, envs: list) -> None:
        pass

    def act_batch(self, obs: np.ndarray, active: np.ndarray) -> np.ndarray:
        # Only the running episodes are asked, as the collection always did: SAC's sampling and
        # the Gaussian noise draw from one stream a row at a time, so asking the ended ones too
        # would shift every later draw and change the datasets.
        live = np.flatnonzero(active)
        actions, _ = self.model.predict(obs[live], deterministic=self.mode != "sample")
        actions = np.asarray(actions, dtype=np.float32).reshape(len(live), -1)
        if self.mode == "gaussian":
            actions = actions + self.sigma * self.noise.standard_normal(actions.shape)
        out = np.zeros((len(obs), actions.shape[1]), dtype=np.float32)
        out[live] = np.clip(actions, -1.0, 1.0)
        return out

    def observe_batch(self, rewards: np.ndarray) -> None:
        pass


def rollout(model, env, seeds: list[int], mode: str, sigma: float = 0.1, rng_seed: int = 0,
            batch_envs: int = 50, progress: bool = True) -> list[dict[str, np.ndarray]]:
    """Collect one episode per reset seed with a behaviour agent, ``batch_envs`` in lockstep:
    :func:`~uavdc_core.sim.evaluation.run_episodes` with a :class:`BehaviourCollector`, recording the
    transitions.

    :param env: the environment (true reward); the lockstep groups run on copies of it.
    :param rng_seed: seeds torch (SAC sampling) and numpy (Gaussian noise), so the data are reproducible.
    :return: episodes in the format of :meth:`OfflineDataset.from_episodes`, with ``seed``.
    """
    import torch

    from ..sim.evaluation import run_episodes

    collector = BehaviourCollector(model, mode, sigma, np.random.default_rng(rng_seed))
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(rng_seed)
        episodes = run_episodes(collector, env, seeds, record=False, transitions=True, batch=batch_envs,
                                progress="collect" if progress else None)
    return [{"seed": e.seed, **e.transitions} for e in episodes]


def policy_dataset(env, policy, seeds, metadata: dict[str, Any] | None = None) -> OfflineDataset:
    """One episode of ``policy`` (any policy :func:`~uavdc_core.sim.evaluation.run_episodes` takes)
    per reset seed, as a dataset."""
    from ..sim.evaluation import run_episodes
    return OfflineDataset.from_episodes([e.transitions for e in run_episodes(policy, env, seeds, record=False,
                                                                                transitions=True)], metadata)

"""Offline trajectory datasets D = {tau_e} (Section III-B): collected by the behaviour agents,
stored as Minari datasets in the cache, read back as :class:`~uavdc_core.offline_data.OfflineDataset`.

:func:`collect_dataset` rolls out a trained behaviour agent (:mod:`uavdc_core.agents`, SAC or
TD3, as in the paper's Section V) for ``n_trajectories`` episodes and stores them as a Minari
dataset inside a cache entry; :func:`load_offline_dataset` reads any such dataset back.
"""
from __future__ import annotations

import copy
import json
import os
import warnings
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from .checks import Checked, flag, integer, number, spec
from .offline_data import OfflineDataset

__all__ = ["OfflineDataset", "DatasetConfig", "collect_dataset", "rollout", "BehaviourCollector",
           "policy_dataset", "to_minari",
           "load_offline_dataset", "dataset_id", "collection_seeds", "minari_root"]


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


def dataset_id(profile, algo: str, seed: int = 0) -> str:
    """The Minari id of a profile's dataset, ``uavdc/<algo>-<profile>-s<seed>-v0``."""
    return f"uavdc/{algo}-{profile.name}-s{int(seed)}-v0"


COLLECTION_MODES = ("deterministic", "sample", "gaussian")


class BehaviourCollector:
    """A behaviour agent as a batched controller of :func:`~uavdc_core.evaluation.run_episodes`:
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
        # Only the running episodes are asked: SAC's sampling and the Gaussian noise draw one
        # row each, so an episode's data do not depend on when the others ended.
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
    :func:`~uavdc_core.evaluation.run_episodes` with a :class:`BehaviourCollector`, recording the
    transitions.

    :param env: the environment (true reward); the lockstep groups run on copies of it.
    :param rng_seed: seeds torch (SAC sampling) and numpy (Gaussian noise), so the data are reproducible.
    :return: episodes in the format of :meth:`OfflineDataset.from_episodes`, with ``seed``.
    """
    import torch

    from .evaluation import run_episodes

    collector = BehaviourCollector(model, mode, sigma, np.random.default_rng(rng_seed))
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(rng_seed)
        episodes = run_episodes(collector, env, seeds, record=False, transitions=True, batch=batch_envs,
                                progress="collect" if progress else None)
    return [{"seed": e.seed, **e.transitions} for e in episodes]


def policy_dataset(env, policy, seeds, metadata: dict[str, Any] | None = None) -> OfflineDataset:
    """One episode of ``policy`` (any policy :func:`~uavdc_core.evaluation.run_episodes` takes)
    per reset seed, as a dataset."""
    from .evaluation import run_episodes
    return OfflineDataset.from_episodes([e.transitions for e in run_episodes(policy, env, seeds, record=False,
                                                                                transitions=True)], metadata)


# -- Minari storage ------------------------------------------------------------------------------
@contextmanager
def minari_root(path: str | os.PathLike) -> Iterator[Path]:
    """Point Minari (``MINARI_DATASETS_PATH``) at ``path`` for the duration of the block."""
    old = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(path)
    try:
        yield Path(path)
    finally:
        if old is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = old


def _env_spec(system: dict[str, Any], layout_seed: int):
    """The registered env's spec, its kwargs JSON-serialisable (the SystemConfig as a dict)."""
    import gymnasium as gym

    from .env import ENV_ID

    spec = copy.deepcopy(gym.spec(ENV_ID))
    spec.kwargs = {"cfg": dict(system), "layout_seed": int(layout_seed)}
    return spec


def to_minari(dataset: OfflineDataset, dataset_id: str, root: str | os.PathLike, system: dict[str, Any],
              layout_seed: int, algorithm_name: str | None = None, description: str | None = None):
    """Write every episode of ``dataset`` (all of them, not just a view's) as a Minari dataset.

    :param dataset_id: the Minari id, e.g. ``uavdc/sac-cpu-s0-v0``.
    :param root: Minari datasets root (``MINARI_DATASETS_PATH`` for readers).
    :param system: ``SystemConfig.to_dict()`` of the environment (enters the env spec).
    :return: the :class:`minari.MinariDataset`.
    """
    import minari
    from minari.data_collector.episode_buffer import EpisodeBuffer

    from .config import SystemConfig
    from .env import UAVDataCollectionEnv

    env = UAVDataCollectionEnv(SystemConfig.from_dict(system), layout_seed=layout_seed)
    env.spec = _env_spec(system, layout_seed)
    seeds = dataset.metadata.get("episode_seeds")
    buffers = []
    for k in range(len(dataset.episode_offsets) - 1):
        lo, hi = int(dataset.episode_offsets[k]), int(dataset.episode_offsets[k + 1])
        obs = np.concatenate([dataset.observations[lo:hi], dataset.next_observations[hi - 1:hi]])
        buffers.append(EpisodeBuffer(id=k, seed=None if seeds is None else int(seeds[k]), observations=obs,
                                     actions=dataset.actions[lo:hi], rewards=dataset.rewards[lo:hi],
                                     terminations=dataset.terminations[lo:hi],
                                     truncations=dataset.truncations[lo:hi], infos={}))
    meta = {k: v for k, v in dataset.metadata.items() if k not in ("cache_key", "subset")}
    with minari_root(root), warnings.catch_warnings():
        # Minari nags about optional fields (author e-mail, ...): not ours to fill.
        warnings.filterwarnings("ignore", category=UserWarning, module="minari")
        ds = minari.create_dataset_from_buffers(
            dataset_id, buffers, env=env, eval_env=env, algorithm_name=algorithm_name, author="uavdc",
            code_permalink="uavdc_core/datasets.py", description=description)
        ds.storage.update_metadata({"uavdc": json.dumps(meta)})
    return ds


def _from_minari(ds) -> OfflineDataset:
    episodes = [{"observations": ep.observations, "actions": ep.actions, "rewards": ep.rewards,
                 "terminations": ep.terminations, "truncations": ep.truncations}
                for ep in ds.iterate_episodes()]
    raw = ds.storage.metadata.get("uavdc")
    meta = json.loads(raw) if isinstance(raw, str) else {}
    meta["dataset_id"] = ds.spec.dataset_id
    return OfflineDataset.from_episodes(episodes, meta)


def load_offline_dataset(source: str | os.PathLike, root: str | os.PathLike | None = None) -> OfflineDataset:
    """Read a Minari dataset back as an :class:`OfflineDataset` (arrays identical to the collected).

    :param source: a :func:`collect_dataset` cache entry folder, a Minari dataset folder (the one
        holding ``data/``), or a Minari dataset id (looked up under ``root``, else under
        ``MINARI_DATASETS_PATH``).
    """
    import minari

    path = Path(source)
    if path.is_dir() and (path / "dataset.json").is_file():           # a cache entry
        info = json.loads((path / "dataset.json").read_text())
        with minari_root(path / "minari"):
            data = _from_minari(minari.load_dataset(info["dataset_id"]))
        data.metadata["cache_key"] = path.name
        return data
    if path.is_dir() and (path / "data" / "metadata.json").is_file():  # a Minari dataset folder
        return _from_minari(minari.MinariDataset(path / "data"))
    if root is not None:
        with minari_root(root):
            return _from_minari(minari.load_dataset(str(source)))
    try:
        return _from_minari(minari.load_dataset(str(source)))
    except FileNotFoundError as e:
        raise ValueError(f"source must be a dataset cache entry, a Minari dataset folder or a Minari "
                         f"dataset id under MINARI_DATASETS_PATH, got {source!r}") from e


def _key_config(profile, algo: str, seed: int) -> dict[str, Any]:
    from .agents import behaviour_key
    return {"system": profile.system.to_dict(), "layout_seed": profile.evaluation.layout_seed,
            "dataset": profile.section("dataset", DatasetConfig).to_dict(), "algo": algo, "seed": int(seed),
            "behaviour_key": behaviour_key(profile, algo, seed), "dataset_id": dataset_id(profile, algo, seed)}


def _entry_name(algo: str, key_config: dict[str, Any]) -> str:
    from . import cache
    from .agents import _check_algo
    return cache.entry_key(f"dataset-{_check_algo(algo)}", key_config, cache.code_version([__name__]))


def dataset_key(profile, algo: str, seed: int = 0) -> str:
    """The cache key of a profile's dataset: its behaviour agent's key and the dataset config.
    Computed from those inputs alone: nothing is loaded, collected or trained."""
    from .profiles import load_profile

    profile = load_profile(profile)
    return _entry_name(algo, _key_config(profile, algo, seed))


def collect_dataset(profile, algo: str, seed: int = 0, progress: bool = True) -> OfflineDataset:
    """The offline dataset of a profile: ``n_trajectories`` episodes of the trained ``algo`` agent.

    Trains (or loads) the behaviour agent with :func:`uavdc_core.agents.train_behaviour`, rolls it
    out on reset seeds disjoint from the evaluation seeds, and stores the episodes as a Minari
    dataset in a cache entry. ``metadata["cache_key"]`` names that entry.

    :param profile: a :class:`~uavdc_core.profiles.Profile` or a profile name.
    :param algo: ``"sac"`` or ``"td3"``.
    :param seed: behaviour agent training seed; also selects the collection seeds.
    """
    from . import cache
    from .agents import _check_algo, make_behaviour_env, train_behaviour
    from .profiles import load_profile

    _check_algo(algo)
    profile = load_profile(profile)
    cfg = profile.section("dataset", DatasetConfig)
    seeds = collection_seeds(profile, cfg, int(seed))
    system = profile.system.to_dict()
    layout = profile.evaluation.layout_seed
    did = dataset_id(profile, algo, seed)
    key_config = _key_config(profile, algo, seed)
    entry_name = _entry_name(algo, key_config)

    def build(folder: Path) -> None:
        agent = train_behaviour(profile, algo, seed, checkpoint="selected")
        if not cfg.stochastic:
            mode = "deterministic"
        else:
            mode = "sample" if algo == "sac" else "gaussian"
        from .evaluation import fixed_threads
        with fixed_threads(agent.config.torch_threads):  # the same data in a worker and in a kernel
            episodes = rollout(agent.model, make_behaviour_env(profile), seeds, mode, cfg.td3_sigma,
                               rng_seed=cfg.seed_base + int(seed), batch_envs=cfg.batch_envs, progress=progress)
        data = OfflineDataset.from_episodes(episodes)
        data.metadata.update({
            "profile": profile.name, "system": system, "layout_seed": layout, "dataset": cfg.to_dict(),
            "collection_mode": mode, "episode_seeds": [e["seed"] for e in episodes],
            "behaviour": {"algo": algo, "seed": int(seed), "config": agent.config.to_dict(),
                          "total_timesteps": agent.config.total_timesteps,
                          "final_efficiency": agent.final_efficiency, "wall_s": agent.wall_s,
                          "cache_key": agent.cache_key},
            "return_mean": float(data.returns.mean()), "return_std": float(data.returns.std()),
            "dataset_cache_key": entry_name,
        })
        to_minari(data, did, folder / "minari", system, layout, algorithm_name=f"sb3-{algo}",
                  description=f"{cfg.n_trajectories} episodes of a {algo.upper()} behaviour agent on the "
                              f"UAV data-collection env (profile {profile.name})")
        (folder / "dataset.json").write_text(json.dumps({"dataset_id": did, "metadata": data.metadata},
                                                        indent=1))

    entry = cache.cached_dir(f"dataset-{algo}", key_config, build, code=[__name__])
    return load_offline_dataset(entry)

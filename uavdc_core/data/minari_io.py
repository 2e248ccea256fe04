"""Offline datasets as Minari datasets: written from an :class:`~uavdc_core.data.offline_data.OfflineDataset`
with the environment's spec, and read back with identical arrays."""
from __future__ import annotations

import copy
import json
import os
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from .offline_data import OfflineDataset

__all__ = ["minari_root", "to_minari", "load_offline_dataset"]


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

    from ..sim.env import ENV_ID

    spec = copy.deepcopy(gym.spec(ENV_ID))
    spec.kwargs = {"cfg": dict(system), "layout_seed": int(layout_seed)}
    return spec


def to_minari(dataset: OfflineDataset, dataset_id: str, root: str | os.PathLike, system: dict[str, Any],
              layout_seed: int, algorithm_name: str | None = None, description: str | None = None):
    """Write every episode of ``dataset`` (all of them, not just a view's) as a Minari dataset.

    :param dataset_id: the Minari id, e.g. ``uavdc/sac-s0-1f0c2a9b3d-v0`` (:func:`~uavdc_core.data.collection.dataset_id`).
    :param root: Minari datasets root (``MINARI_DATASETS_PATH`` for readers).
    :param system: ``SystemConfig.to_dict()`` of the environment (enters the env spec).
    :return: the :class:`minari.MinariDataset`.
    """
    import minari
    from minari.data_collector.episode_buffer import EpisodeBuffer

    from ..sim.config import SystemConfig
    from ..sim.env import UAVDataCollectionEnv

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
            code_permalink="uavdc_core/data/minari_io.py", description=description)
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

"""The offline datasets of a profile as cached jobs (Section III-B, Fig. 6): a dataset's key is its
behaviour agent's key plus its collection settings, computed without training anything;
:func:`collect_dataset` trains (or finds) the agent, collects with :mod:`uavdc_core.data.collection`
and stores the episodes as a Minari dataset (:mod:`uavdc_core.data.minari_io`) inside the entry.
The data layer's names are re-exported here, where the pages and tests look for them.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..data.collection import (COLLECTION_MODES, COLLECTION_SEED_STRIDE, BehaviourCollector, DatasetConfig,
                               collection_seeds, dataset_id, policy_dataset, rollout)
from ..data.minari_io import load_offline_dataset, minari_root, to_minari
from ..data.offline_data import OfflineDataset

__all__ = ["OfflineDataset", "DatasetConfig", "collect_dataset", "dataset_key", "rollout", "BehaviourCollector",
           "policy_dataset", "to_minari", "load_offline_dataset", "dataset_id", "collection_seeds", "minari_root",
           "COLLECTION_MODES", "COLLECTION_SEED_STRIDE"]


def _key_config(profile, algo: str, seed: int) -> dict[str, Any]:
    from ..learn.agents import behaviour_key
    return {"system": profile.system.to_dict(), "layout_seed": profile.evaluation.layout_seed,
            "dataset": profile.section("dataset", DatasetConfig).to_dict(), "algo": algo, "seed": int(seed),
            "behaviour_key": behaviour_key(profile, algo, seed)}  # no profile name: another profile reuses the data


def _checked_algo(algo: str) -> str:
    from ..checks import choice
    from ..learn.agents import ALGOS
    return choice(*ALGOS).check("algo", algo)


def _entry_name(algo: str, key_config: dict[str, Any]) -> str:
    from .. import cache
    return cache.entry_key(f"dataset-{_checked_algo(algo)}", key_config, cache.code_version([__name__]))


def dataset_key(profile, algo: str, seed: int = 0) -> str:
    """The cache key of a profile's dataset: its behaviour agent's key and the dataset config.
    Computed from those inputs alone: nothing is loaded, collected or trained."""
    from ..profiles import load_profile

    profile = load_profile(profile)
    return _entry_name(algo, _key_config(profile, algo, seed))


def collect_dataset(profile, algo: str, seed: int = 0, progress: bool = True) -> OfflineDataset:
    """The offline dataset of a profile: ``n_trajectories`` episodes of the trained ``algo`` agent.

    Trains (or loads) the behaviour agent with :func:`uavdc_core.learn.agents.train_behaviour`, rolls it
    out on reset seeds disjoint from the evaluation seeds, and stores the episodes as a Minari
    dataset in a cache entry. ``metadata["cache_key"]`` names that entry.

    :param profile: a :class:`~uavdc_core.profiles.Profile` or a profile name.
    :param algo: ``"sac"`` or ``"td3"``.
    :param seed: behaviour agent training seed; also selects the collection seeds.
    """
    from .. import cache
    from ..learn.agents import make_behaviour_env, train_behaviour
    from ..profiles import load_profile

    _checked_algo(algo)
    profile = load_profile(profile)
    cfg = profile.section("dataset", DatasetConfig)
    seeds = collection_seeds(profile, cfg, int(seed))
    system = profile.system.to_dict()
    layout = profile.evaluation.layout_seed
    key_config = _key_config(profile, algo, seed)
    entry_name = _entry_name(algo, key_config)
    did = dataset_id(algo, seed, entry_name)

    def build(folder: Path) -> None:
        agent = train_behaviour(profile, algo, seed, checkpoint="selected")
        if not cfg.stochastic:
            mode = "deterministic"
        else:
            mode = "sample" if algo == "sac" else "gaussian"
        from ..sim.evaluation import fixed_threads
        with fixed_threads(agent.config.torch_threads):  # the same data in a worker and in a kernel
            episodes = rollout(agent.model, make_behaviour_env(profile), seeds, mode, cfg.td3_sigma,
                               rng_seed=cfg.seed_base + int(seed), batch_envs=cfg.batch_envs, progress=progress)
        data = OfflineDataset.from_episodes(episodes)
        data.metadata.update({
            "system": system, "layout_seed": layout, "dataset": cfg.to_dict(),
            "collection_mode": mode, "episode_seeds": [e["seed"] for e in episodes],
            "behaviour": {"algo": algo, "seed": int(seed), "config": agent.config.to_dict(),
                          "total_timesteps": agent.config.total_timesteps,
                          "final_efficiency": agent.final_efficiency, "wall_s": agent.wall_s,
                          "cache_key": agent.cache_key},
            "return_mean": float(data.returns.mean()), "return_std": float(data.returns.std()),
            "dataset_cache_key": entry_name,
        })
        to_minari(data, did, folder / "minari", system, layout, algorithm_name=f"{agent.config.backend}-{algo}",
                  description=f"{cfg.n_trajectories} episodes of a {algo.upper()} behaviour agent on the "
                              "UAV data-collection env (its system is in the metadata)")
        (folder / "dataset.json").write_text(json.dumps({"dataset_id": did, "metadata": data.metadata},
                                                        indent=1))

    entry = cache.cached_dir(f"dataset-{algo}", key_config, build, code=[__name__])
    return load_offline_dataset(entry)

"""Offline dataset collection and Minari storage (uavdc_core.pipeline.datasets) at the smoke profile."""
from __future__ import annotations

import json

import numpy as np
import pytest

from uavdc_core.pipeline import datasets
from uavdc_core import load_profile
from uavdc_core.pipeline.datasets import (DatasetConfig, OfflineDataset, collect_dataset, load_offline_dataset,
                                 minari_root)

ARRAYS = ["observations", "actions", "rewards", "next_observations", "terminations", "truncations",
          "episode_offsets"]


# `profile` (smoke) and `cache` (a module-wide temporary cache) come from conftest.py.


def assert_same_arrays(a: OfflineDataset, b: OfflineDataset) -> None:
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_collect_shapes_and_metadata(profile, cache, algo):
    data = collect_dataset(profile, algo)
    cfg = profile.section("dataset", DatasetConfig)
    assert data.n_episodes == cfg.n_trajectories
    assert data.observations.shape == (int(data.lengths.sum()), 2 + 2 * profile.system.n_devices)
    assert data.actions.shape == (len(data.rewards), 3)
    assert np.all(np.abs(data.actions) <= 1.0)
    # Episodes chain: the next state of row i is the state of row i + 1 within an episode.
    for e in range(data.n_episodes):
        s = data.episode_slice(e)
        np.testing.assert_array_equal(data.observations[s][1:], data.next_observations[s][:-1])
        assert data.terminations[s][-1] or data.truncations[s][-1]
    meta = data.metadata
    assert meta["cache_key"].startswith(f"dataset-{algo}-")
    assert meta["system"] == profile.system.to_dict()
    assert meta["behaviour"]["algo"] == algo and meta["behaviour"]["cache_key"].startswith("behaviour-")
    seeds = meta["episode_seeds"]
    assert len(set(seeds)) == len(seeds) and max(seeds) < profile.evaluation.seed_base
    assert not set(seeds) & set(profile.evaluation.seeds)


def test_minari_round_trip(profile, cache, monkeypatch):
    import minari

    data = collect_dataset(profile, "sac")
    entry = cache / data.metadata["cache_key"]
    # Anyone pointing MINARI_DATASETS_PATH at the entry's folder can load it with minari itself.
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(entry / "minari"))
    ds = minari.load_dataset(data.metadata["dataset_id"])
    assert ds.total_episodes == data.n_episodes and ds.total_steps == len(data.rewards)
    assert ds.spec.env_spec.id == "uavdc/UAVDataCollection-v0"
    assert ds.spec.env_spec.kwargs["cfg"] == profile.system.to_dict()
    first = next(ds.iterate_episodes())
    np.testing.assert_array_equal(first.actions, data.actions[data.episode_slice(0)])
    # ... and our loaders give identical arrays, by id and by folder.
    by_id = load_offline_dataset(data.metadata["dataset_id"])
    assert_same_arrays(by_id, data)
    by_folder = load_offline_dataset(entry / "minari" / data.metadata["dataset_id"])
    assert_same_arrays(by_folder, data)
    np.testing.assert_allclose(by_id.returns, data.returns)


def test_to_minari_writes_any_dataset(profile, tmp_path):
    rng = np.random.default_rng(0)
    obs_dim = 2 + 2 * profile.system.n_devices
    episodes = [{"observations": rng.random((t + 1, obs_dim), dtype=np.float32),
                 "actions": rng.uniform(-1, 1, (t, 3)).astype(np.float32),
                 "rewards": rng.random(t, dtype=np.float32),
                 "terminations": np.r_[np.zeros(t - 1, bool), True],
                 "truncations": np.zeros(t, bool)} for t in (3, 5)]
    data = OfflineDataset.from_episodes(episodes, {"episode_seeds": [11, 12]})
    datasets.to_minari(data, "test/rand-v0", tmp_path, profile.system.to_dict(), 0)
    back = load_offline_dataset("test/rand-v0", root=tmp_path)
    assert_same_arrays(back, data)
    assert back.metadata["episode_seeds"] == [11, 12]


def test_subsets_are_views(profile, cache):
    data = collect_dataset(profile, "sac")
    n = data.n_episodes
    for fraction in (0.1, 0.2, 0.4, 0.8, 1.0):
        view = data.subset(fraction, seed=1)
        assert view.n_episodes == max(1, int(round(fraction * n)))
        assert np.shares_memory(view.observations, data.observations)
        assert np.shares_memory(view.rewards, data.rewards)
        assert len(set(view.episodes.tolist())) == view.n_episodes
    full = data.subset(1.0)
    np.testing.assert_allclose(np.sort(full.returns), np.sort(data.returns))
    for bad in (0.0, -0.1, 1.5, "half"):
        with pytest.raises(ValueError, match="fraction"):
            data.subset(bad)


def test_cache_hit_does_not_recollect(profile, cache, monkeypatch):
    first = collect_dataset(profile, "td3")

    def boom(*args, **kwargs):
        raise AssertionError("recollected although the cache entry exists")

    monkeypatch.setattr(datasets, "rollout", boom)
    second = collect_dataset(profile, "td3")
    assert second.metadata["cache_key"] == first.metadata["cache_key"]
    assert_same_arrays(first, second)


def test_corruption_recovery_and_determinism(profile, cache):
    first = collect_dataset(profile, "sac")
    entry = cache / first.metadata["cache_key"]
    h5 = next((entry / "minari").rglob("*.hdf5"))
    h5.write_bytes(h5.read_bytes()[:100])            # a truncated write
    again = collect_dataset(profile, "sac")
    assert again.metadata["cache_key"] == first.metadata["cache_key"]
    # Recollected from the same seeds with the same agent: identical arrays.
    assert_same_arrays(again, first)
    manifest = json.loads((entry / "MANIFEST.json").read_text())
    assert any(name.endswith(".hdf5") for name in manifest["files"])


def test_rollout_is_deterministic_given_seeds(profile, cache):
    from uavdc_core.learn.agents import make_behaviour_env, train_behaviour

    agent = train_behaviour(profile, "sac")
    seeds = [600_001, 600_002, 600_003]
    runs = [datasets.rollout(agent.model, make_behaviour_env(profile), seeds, "sample",
                             rng_seed=5, batch_envs=2, progress=False) for _ in range(2)]
    for a, b in zip(*runs):
        for key in ("observations", "actions", "rewards"):
            np.testing.assert_array_equal(a[key], b[key])
    other = datasets.rollout(agent.model, make_behaviour_env(profile), seeds, "sample",
                             rng_seed=6, batch_envs=2, progress=False)
    assert not np.array_equal(other[0]["actions"], runs[0][0]["actions"])


def test_bad_inputs_raise(profile, cache):
    with pytest.raises(ValueError, match="algo"):
        collect_dataset(profile, "dqn")
    with pytest.raises(ValueError, match="n_trajectories"):
        DatasetConfig(n_trajectories=0)
    with pytest.raises(ValueError, match="mode"):
        datasets.rollout(None, None, [1], "greedy")
    far = load_profile("smoke", {"dataset.seed_base": 999_999})
    with pytest.raises(ValueError, match="evaluation"):
        collect_dataset(far, "sac")
    with pytest.raises(ValueError, match="source"):
        load_offline_dataset("uavdc/does-not-exist-v0")


def test_minari_root_restores_env(monkeypatch, tmp_path):
    monkeypatch.setenv("MINARI_DATASETS_PATH", "/somewhere")
    with minari_root(tmp_path):
        import os
        assert os.environ["MINARI_DATASETS_PATH"] == str(tmp_path)
    import os
    assert os.environ["MINARI_DATASETS_PATH"] == "/somewhere"

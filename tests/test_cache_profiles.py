"""The experiment cache (atomic, verified, resumable) and the profiles."""
import json

import pytest

from uavdc_core import cache
from uavdc_core.profiles import PROFILE_NAMES, EvaluationConfig, load_profile


def test_cached_value_computes_once(tmp_cache):
    calls = []
    f = lambda: calls.append(1) or {"x": len(calls)}
    assert cache.cached_value("demo", {"a": 1}, f) == {"x": 1}
    assert cache.cached_value("demo", {"a": 1}, f) == {"x": 1}
    assert cache.cached_value("demo", {"a": 2}, f) == {"x": 2}
    assert len(calls) == 2


def test_corrupt_entry_is_rebuilt(tmp_cache):
    calls = []

    def build(folder):
        calls.append(1)
        (folder / "data.txt").write_text("payload")

    entry = cache.cached_dir("demo", {"k": 1}, build)
    (entry / "data.txt").write_text("damaged")
    entry2 = cache.cached_dir("demo", {"k": 1}, build)
    assert entry2 == entry and (entry / "data.txt").read_text() == "payload" and len(calls) == 2
    (entry / cache.MANIFEST).unlink()  # an interrupted write leaves no manifest
    cache.cached_dir("demo", {"k": 1}, build)
    assert len(calls) == 3


def test_failed_build_leaves_nothing_and_keeps_finished_entries(tmp_cache):
    done = cache.cached_dir("demo", {"job": 1}, lambda d: (d / "r.txt").write_text("1"))

    def crash(folder):
        (folder / "partial.txt").write_text("half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cache.cached_dir("demo", {"job": 2}, crash)
    names = [p.name for p in tmp_cache.iterdir() if p.name != ".locks"]
    assert names == [done.name], names  # no temp folder left, finished job kept
    assert json.loads((done / "config.json").read_text())["config"] == {"job": 1}


def test_key_depends_on_code_version():
    assert cache.entry_key("k", {"a": 1}, "v1") != cache.entry_key("k", {"a": 1}, "v2")
    assert cache.entry_key("k", {"a": 1, "b": 2}, "v") == cache.entry_key("k", {"b": 2, "a": 1}, "v")


def test_profiles_load_and_validate():
    assert {"smoke", "cpu", "paper"} <= set(PROFILE_NAMES)
    smoke = load_profile("smoke")
    assert smoke.system.n_devices < load_profile("cpu").system.n_devices
    assert load_profile("cpu").system.n_devices == 100
    ev = smoke.evaluation
    assert min(ev.seeds) >= ev.seed_base > max(ev.train_seeds)
    over = load_profile("smoke", {"system.height": 150.0})
    assert over.system.height == 150.0
    with pytest.raises(ValueError, match="profile"):
        load_profile("laptop")
    with pytest.raises(ValueError, match="height"):
        load_profile("smoke", {"system.height": -5.0})
    with pytest.raises(ValueError, match="unknown field"):
        load_profile("smoke", {"evaluation.episods": 3}).evaluation
    with pytest.raises(ValueError, match="train_seeds"):
        EvaluationConfig(train_seeds=(5,), seed_base=5)

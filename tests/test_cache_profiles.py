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


def test_profile_errors_name_the_field(tmp_path):
    bad = tmp_path / "typo.yaml"
    bad.write_text("sytem: {n_devices: 10}\n")
    with pytest.raises(ValueError, match=r"unknown section.*sytem.*allowed"):
        load_profile(str(bad))
    from uavdc_core.learn.crdt import DTConfig
    with pytest.raises(ValueError, match=r"dt\.lr must be a number.*1\.0e-3"):
        load_profile("smoke", {"dt.lr": "1e-3"}).section("dt", DTConfig)
    with pytest.raises(ValueError, match=r"evaluation\.episodes must be a number"):
        load_profile("smoke", {"evaluation.episodes": "2"})
    with pytest.raises(ValueError, match=r"section 'dt\.llm_crdt'.*unknown field"):
        load_profile("smoke", {"dt.llm_crdt.lamb": 1.0}).section("dt", DTConfig, variant="llm_crdt")


def test_cache_entries_survive_a_move_and_lookups_are_cheap(tmp_path, monkeypatch):
    import shutil
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "a"))
    entry = cache.cached_dir("demo", {"k": 3}, lambda d: (d / "w.bin").write_bytes(b"x" * 1000))
    shutil.copytree(tmp_path / "a", tmp_path / "b")          # copy: new mtimes, full check once
    shutil.rmtree(tmp_path / "a")
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "b"))
    calls = []
    moved = cache.cached_dir("demo", {"k": 3}, lambda d: calls.append(d))
    assert moved == tmp_path / "b" / entry.name and not calls
    (moved / "w.bin").write_bytes(b"y" * 1000)               # same size, new content and mtime
    assert cache.lookup("demo", {"k": 3}) is None
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "f"))
    (tmp_path / "f").write_text("not a folder")
    with pytest.raises(ValueError, match="UAVDC_CACHE"):
        cache.cache_root()


def test_a_nan_result_stops_the_page_and_files_respect_the_umask(tmp_path, tmp_cache, monkeypatch):
    import os
    from uavdc_core.report.results import save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    with pytest.raises(ValueError, match=r"methods\.bc\.mean is NaN"):
        save_results("p", "x", {"methods": {"bc": {"mean": float("nan"), "ci95": 0.1}}})
    old = os.umask(0o022)
    try:
        path = save_results("p", "x", {"methods": {"bc": {"mean": 1.0, "ci95": float("nan")}}})
        entry = cache.cached_dir("demo", {"umask": 1}, lambda d: (d / "f").write_text("1"))
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644
    assert entry.stat().st_mode & 0o777 == 0o755
    assert not list(tmp_path.glob("x/.p-*"))


def test_results_are_named_by_profile_content(tmp_path, monkeypatch):
    from uavdc_core.report.results import load_results, save_results
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path / "results"))
    book = save_results("p", load_profile("smoke"), {"x": 1})
    tuned = save_results("p", load_profile("smoke", {"dt.steps": 3}), {"x": 2})
    other = tmp_path / "elsewhere" / "smoke.yaml"
    other.parent.mkdir()
    other.write_text("system: {n_devices: 7}\n")
    elsewhere = save_results("p", load_profile(str(other)), {"x": 3})
    assert book.parent.name == "smoke"
    assert len({book.parent, tuned.parent, elsewhere.parent}) == 3
    assert json.loads(tuned.read_text())["profile_sections"]["dt"]["steps"] == 3
    assert load_results("p", "smoke")["x"] == 1 and load_results("p", str(other))["x"] == 3


def test_every_section_is_checked_when_the_profile_loads():
    with pytest.raises(ValueError, match=r"dt\.lr must be a number > 0"):
        load_profile("smoke", {"dt.lr": -1.0})
    with pytest.raises(ValueError, match=r"unknown section 'sytem'"):
        load_profile("smoke", {"sytem.n_devices": 3})
    with pytest.raises(ValueError, match=r"section 'dt'.*stepz"):
        load_profile("smoke", {"studies.overrides": {"dt.stepz": 3}})
    with pytest.raises(ValueError, match=r"baselines\.steps must be an integer"):
        load_profile("smoke", {"baselines.td3_bc.steps": 0})

"""The job layer: prefetching many profiles' jobs in one pool, and profiles without learning curves."""
from __future__ import annotations

import collections

import pytest

from uavdc_core.pipeline import experiments as ex
from uavdc_core import load_profile

TINY = {"behaviour.total_timesteps": 300, "behaviour.learning_starts": 100, "behaviour.eval_every": 150,
        "dataset.n_trajectories": 3, "baselines.steps": 20, "baselines.eval_every": 10, "evaluation.episodes": 2}


def test_prefetch_fills_the_cache_for_several_profiles(tmp_cache, monkeypatch):
    a = load_profile("smoke", TINY)
    b = load_profile("smoke", {**TINY, "system.n_devices": 10})
    # b's BC jobs need b's SAC dataset, which no task names: prefetch adds its agent and collects it.
    work = ex.tasks(a, ["td3", "bc"], [0]) + ex.tasks(b, ["bc"], [0, 1])
    assert not any(ex._is_cached(p, j, ("optimal",)) for p, j in work)
    ex.prefetch(work, ("optimal", "random"), workers=2, progress=False)
    assert all(ex._is_cached(p, j, ("optimal", "random")) for p, j in work)
    assert ex._is_cached(b, ex.Job("sac", 0), ("optimal",))

    def no_training(*args):
        raise AssertionError("a job was trained again after prefetch")

    monkeypatch.setattr(ex, "_build", no_training)
    out = ex.run(b, ["bc"], [0, 1], workers=2, progress=False)
    assert [r["seed"] for r in out["bc"]] == [0, 1]
    assert out["bc"][0]["curve"]["steps"][-1] == 20


def test_profile_without_learning_curves(tmp_cache):
    p = load_profile("smoke", {**TINY, "evaluation.curve_episodes": 0})
    assert ex._curve_fn(p) is None
    out = ex.run(p, ["bc"], [0], workers=1, progress=False)
    assert out["bc"][0]["curve"] == {"steps": [], "returns": []} or not out["bc"][0]["curve"].get("steps")
    with pytest.raises(ValueError, match="evaluation.curve_episodes"):
        load_profile("smoke", {"evaluation.curve_episodes": -1})


def test_book_work_holds_every_job_the_study_pages_ask_for(monkeypatch):
    """``make book`` trains studies.book_work() up front; a job missing from it would be computed
    lazily by its page (correct, but with idle cores), so the two must not drift apart."""
    from uavdc_core.pipeline import studies

    asked: set = set()
    monkeypatch.setattr(ex, "prefetch", lambda work, *a, **k: asked.update((p.to_dict().__repr__(), j) for p, j in work))
    monkeypatch.setattr(ex, "run", lambda *a, **k: collections.defaultdict(list))
    monkeypatch.setattr(ex, "train", lambda p, j: None)
    monkeypatch.setattr(ex, "evaluate_job", lambda *a, **k: [0.0])
    prof = load_profile("smoke")
    for parameter in studies.SWEEPS:
        studies.sweep(prof, parameter)
    studies.dataset_quality(prof)
    studies.dataset_quantity(prof)
    studies.lora_ranks(prof)
    studies.context_and_backbone(prof)
    studies.schedulers(prof)
    planned = {(p.to_dict().__repr__(), j) for p, j, *_ in studies.book_work(prof)}
    assert asked and asked <= planned, sorted(map(repr, asked - planned))[:3]


def test_a_missing_or_unknown_checkpoint_names_what_is_allowed(tmp_path):
    from uavdc_core.learn import agents, baselines, crdt

    (tmp_path / "model.pt").write_bytes(b"")
    with pytest.raises(ValueError, match=r"checkpoint must be one of \('last', 'half'\), got 'best'"):
        baselines.load_job(tmp_path, "best")
    with pytest.raises(ValueError, match="has no 'half' checkpoint \\(model_half.pt is missing\\)"):
        baselines.load_job(tmp_path, "half")
    with pytest.raises(ValueError, match="has no 'half' checkpoint \\(model_half.zip is missing\\)"):
        agents.load_job(tmp_path, "half")
    with pytest.raises(ValueError, match="has no 'last' checkpoint \\(dt.safetensors is missing\\)"):
        crdt.TrainedDT.load(tmp_path)

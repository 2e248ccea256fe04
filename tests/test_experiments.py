"""The job layer: prefetching many profiles' jobs in one pool, and profiles without learning curves."""
from __future__ import annotations

import collections

import numpy as np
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


def test_the_plateau_test_is_paired_and_a_wide_interval_does_not_pass():
    flat = ex.plateau_test([1.70, 1.75, 1.72], [1.69, 1.74, 1.73])
    assert flat["status"] == "at plateau" and flat["at_plateau"]
    assert flat["margin"] == pytest.approx(0.05 * np.mean([1.70, 1.75, 1.72]))
    assert ex.plateau_test([1.9, 1.95, 1.92], [1.6, 1.64, 1.63])["status"] == "still rising"
    assert ex.plateau_test([1.6, 1.64, 1.63], [1.9, 1.95, 1.92])["status"] == "falling"
    # a noisy method (TD3-like): a small mean change inside a wide interval is undetermined, not a plateau
    noisy = ex.plateau_test([0.3, 1.6, 0.9], [0.4, 1.5, 0.92])
    assert noisy["status"] == "undetermined" and not noisy["at_plateau"] and "disagree too much" in noisy["decide"]
    close = ex.plateau_test([1.70, 1.75, 1.72], [1.64, 1.79, 1.67])   # a few more seeds would settle it
    assert close["status"] == "undetermined" and "about 15 training seeds" in close["decide"]
    beyond = ex.plateau_test([0.3, 1.6, 0.9], [0.5, 1.2, 0.7])    # mean change beyond the margin, wide interval
    assert beyond["status"] == "undetermined" and "larger budget" in beyond["decide"]
    # one seed has no interval: never at plateau
    assert ex.plateau_test([1.7], [1.7])["status"] == "undetermined"
    # the same scores, unpaired in their order, give another answer: the test pairs seed by seed
    assert ex.plateau_test([1.70, 1.75, 1.72], [1.74, 1.73, 1.69])["status"] != "at plateau"


def test_paired_difference_pairs_by_seed():
    records = {"a": [{"seed": 0, "efficiency": 1.0}, {"seed": 1, "efficiency": 2.0}],
               "b": [{"seed": 1, "efficiency": 1.5}, {"seed": 0, "efficiency": 0.9}]}
    d = ex.paired_difference(records, "a", "b")
    assert d["values"] == pytest.approx([0.1, 0.5]) and d["seeds"] == [0, 1]
    with pytest.raises(ValueError, match="share no training seed"):
        ex.paired_difference({"a": [{"seed": 0, "efficiency": 1.0}], "b": [{"seed": 1, "efficiency": 1.0}]}, "a", "b")

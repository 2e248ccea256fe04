"""The critic's tuning on validation seeds (scripts/tune_critic.py, issue 21): its records, their summary,
and that no record ever scored a model on the book's evaluation seeds."""
from __future__ import annotations

import numpy as np
import pytest

from uavdc_core import load_profile
from uavdc_core.pipeline import critic


def _record(variant, seed, val, q=1.0):
    return {"variant": variant, "seed": seed, "overrides": {"lam": 1.0}, "validation_return": val,
            "dataset_return": 1.5, "critic": {"q_over_return": q, "correlation": 0.9, "pull": 0.01,
                                             "pull_positive_share": 0.5},
            "by_target_return": {"max": val, "mean": val - 0.1}, "train_wall_s": 10.0,
            "commit": "abc", "cpu_family": "F", "precision": "bf16"}


def test_tuning_summary_means_over_seeds_per_setting():
    s = critic.tuning_summary([_record("a", 0, 1.0, 0.5), _record("b", 0, 2.0), _record("a", 1, 3.0, 1.5)])
    assert list(s) == ["a", "b"]
    assert s["a"]["seeds"] == [0, 1] and s["a"]["validation_return"] == pytest.approx(2.0)
    assert s["a"]["q_over_return"] == pytest.approx(1.0) and s["a"]["by_target_return"]["mean"] == pytest.approx(1.9)
    assert s["a"]["made_by"] == [("abc", "F", "bf16")]


def test_committed_tuning_never_used_evaluation_seeds():
    records = critic.tuning_records("cpu")
    assert records, "book/tuning/critic_cpu.json is committed: page 03 of the cpu book shows it"
    ev = load_profile("cpu").evaluation
    assert len({(r["variant"], r["seed"]) for r in records}) == len(records)
    for r in records:
        assert not set(r["validation_seeds"]) & set(ev.seeds), r["variant"]
        assert max(r["validation_seeds"]) < ev.seed_base
        for k, v in r["overrides"].items():   # each record ran the setting its name stands for
            assert r["dt"][k] == v, (r["variant"], k)
        assert np.isfinite(r["validation_return"])


def test_committed_weight_average_probe_used_validation_seeds_and_shows_the_jitter():
    """book/tuning/weight_average_cpu.json (scripts/probe_weight_average.py), the evidence for dt.ema: no
    evaluation seed, and along every run the average moves less from row to row than the last iterate."""
    import json
    from pathlib import Path
    records = json.loads((Path(__file__).resolve().parents[1] / "book/tuning/weight_average_cpu.json").read_text())
    ev = load_profile("cpu").evaluation
    assert records
    for r in records:
        assert not set(r["validation_seeds"]) & set(ev.seeds) and max(r["validation_seeds"]) < ev.seed_base
        assert r["dt"]["ema"] == 0.0 and r["done"]
        last = np.array([row["last iterate"] for row in r["rows"]])
        avg = np.array([row["average 0.99"] for row in r["rows"]])
        assert np.abs(np.diff(avg)).mean() < np.abs(np.diff(last)).mean(), (r["method"], r["seed"])

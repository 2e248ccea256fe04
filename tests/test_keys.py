"""Cache keys follow each job's own inputs, and a job's numbers do not depend on where it runs."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from uavdc_core import cache, load_profile
from uavdc_core.pipeline import experiments as ex
from uavdc_core.learn.agents import behaviour_key
from uavdc_core.pipeline.datasets import dataset_key


def _keys(profile) -> dict[str, str]:
    out = {f"{m}/{s}": ex.job_key(profile, ex.Job(m, s)) for m in ex.METHODS for s in profile.evaluation.train_seeds}
    out.update({f"agent-{a}/{s}": behaviour_key(profile, a, s) for a in ex.ONLINE for s in profile.evaluation.train_seeds})
    out.update({f"dataset-{a}": dataset_key(profile, a, 0) for a in ex.ONLINE})
    return out


def _changed(base: dict[str, str], other: dict[str, str]) -> set[str]:
    return {k.split("/")[0] for k in base if base[k] != other[k]}


@pytest.fixture
def nothing_trains(monkeypatch):
    import uavdc_core.learn.agents as agents
    import uavdc_core.pipeline.datasets as datasets

    def fail(*args, **kwargs):
        raise AssertionError("computing a key trained, collected or loaded something")

    monkeypatch.setattr(agents, "_train", fail)
    monkeypatch.setattr(datasets, "collect_dataset", fail)
    monkeypatch.setattr(ex, "_build", fail)


def test_every_cpu_key_is_computed_without_training(tmp_cache, nothing_trains):
    """Keys come from configs and source alone (how fast: benchmarks/bench_jobs.py times the plan of a
    filled cache; a wall-clock bound here failed at 2.7 s on a machine busy with two builds)."""
    keys = _keys(load_profile("cpu"))
    assert len(set(keys.values())) == len(keys)
    assert not tmp_cache.exists() or not any(p.name.startswith(("job-", "behaviour-", "dataset-"))
                                             for p in tmp_cache.iterdir())


@pytest.mark.parametrize("override, retrained", [
    ({"dt.lam": 2.0}, {"llm_crdt"}),
    ({"dt.lora_rank": 8}, {"llm_dt", "llm_crdt"}),
    ({"dt.context_len": 5}, {"dt", "llm_dt", "llm_crdt"}),
    ({"dt.steps": 10}, {"dt"}),  # LLM-DT and LLM-CRDT have their own steps at cpu (dt.llm_dt, dt.llm_crdt)
    ({"dt.dt.steps": 10}, {"dt"}),  # a method's own section
    ({"dt.llm_crdt.steps": 10}, {"llm_crdt"}),
    ({"dt.ema": 0.9}, {"dt", "llm_dt", "llm_crdt"}),  # the averaged weights are every DT's
    ({"baselines.n_critics": 6}, {"sac_n"}),
    ({"baselines.td3_bc.steps": 7}, {"td3_bc"}),
    ({"baselines.actor_lr": 1e-4}, {"bc", "td3_bc", "sac_n"}),
    ({"behaviour.td3_sigma": 0.2}, {"td3", "agent-td3", "dataset-td3"}),  # offline jobs train on SAC's data
    ({"dataset.n_trajectories": 20}, {"dataset-sac", "dataset-td3", "bc", "td3_bc", "sac_n", "dt", "llm_dt",
                                      "llm_crdt"}),
])
def test_a_setting_retrains_only_the_jobs_that_read_it(tmp_cache, nothing_trains, override, retrained):
    cpu = load_profile("cpu")
    assert _changed(_keys(cpu), _keys(load_profile("cpu", override))) == retrained


def test_code_version_follows_the_imports():
    names = lambda m: {p.name for p in cache.module_closure([m])}  # noqa: E731
    dt, mlp, agents = names("uavdc_core.learn.crdt"), names("uavdc_core.learn.baselines"), names("uavdc_core.learn.agents")
    assert {"learner.py", "segments.py", "dt.py", "backbones.py", "networks.py", "offline_data.py"} <= dt
    from uavdc_core.pipeline import experiments as ex
    job = {p.name for p in cache.module_closure(ex.job_code(ex.Job("llm_crdt")))}
    assert {"learner.py", "evaluation.py", "env.py"} <= job  # its record holds a learning curve
    assert "baselines.py" not in dt and "agents.py" not in dt and "datasets.py" not in dt
    assert "learner.py" not in mlp and "backbones.py" not in mlp and "agents.py" not in mlp
    assert {"agents.py", "env.py", "physics.py", "allocator.py"} <= agents and "learner.py" not in agents
    for closure in (dt, mlp, agents):  # editing the plumbing or the report retrains nothing
        assert not closure & {"experiments.py", "cache.py", "studies.py", "claims.py", "plotting.py"}


def test_code_version_ignores_documentation_but_not_code(tmp_path, monkeypatch):
    """Rewording a docstring or a comment of a module that decides results keeps its models; a
    change of one constant retrains them."""
    pkg = tmp_path / "pkg"
    shutil.copytree(Path(cache.__file__).parent, pkg / "uavdc_core", ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(cache, "_PACKAGE_DIR", pkg / "uavdc_core")
    versions = []
    physics = pkg / "uavdc_core" / "sim" / "physics.py"
    src = physics.read_text()
    for text in (src,
                 src.replace('"""', '"""Reworded. ', 1) + "\n# a new comment\n",
                 src.replace("def ", "def _unused():\n    return 1\n\n\ndef ", 1)):
        physics.write_text(text)
        cache._code_version.cache_clear()
        versions.append(cache.code_version(["uavdc_core.sim.physics"]))
    cache._code_version.cache_clear()
    assert versions[0] == versions[1] != versions[2]


TINY = {"behaviour.total_timesteps": 300, "behaviour.learning_starts": 100, "behaviour.eval_every": 150,
        "dataset.n_trajectories": 3, "baselines.steps": 30, "baselines.eval_every": 10, "dt.steps": 6,
        "dt.eval_every": 3, "evaluation.episodes": 2}


def test_same_numbers_in_a_worker_and_in_the_caller(tmp_path, monkeypatch):
    """Issue 13: one worker (the caller computes lazily, with its own thread count) and a pool of
    two give identical results, because every job fixes its thread count."""
    import torch

    prof = load_profile("smoke", TINY)
    methods = ["sac", "bc", "td3_bc", "llm_crdt"]
    out = {}
    for workers in (1, 2):
        monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / f"w{workers}"))
        torch.set_num_threads(2)
        out[workers] = ex.run(prof, methods, [0], workers=workers, progress=False, budget_check=True)
    for m in methods:
        a, b = out[1][m][0], out[2][m][0]
        assert a["returns"] == b["returns"] and a["efficiency_half"] == b["efficiency_half"], m
        assert a["curve"] == b["curve"], m
    assert np.isfinite(out[1]["bc"][0]["efficiency_half"])

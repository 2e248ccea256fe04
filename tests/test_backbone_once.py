"""The pre-trained backbone is converted once before a pool of jobs starts, not inside the first DT-family job
that a worker times (review 16, B16-8: the smoke LLM-CRDT's 17.1 s against LLM-DT's 0.4 s at the same steps)."""
from __future__ import annotations

from uavdc_core import load_profile
from uavdc_core.pipeline import experiments as ex


def _calls(monkeypatch) -> list[int]:
    import uavdc_core.learn.backbones as backbones
    calls: list[int] = []
    monkeypatch.setattr(backbones, "smollm2_folder", lambda: calls.append(1))
    return calls


def test_a_pool_with_a_smollm2_job_converts_the_backbone_first(monkeypatch):
    calls = _calls(monkeypatch)
    smoke = load_profile("smoke")   # DT family on SmolLM2
    ex.convert_backbones(ex.tasks(smoke, ["bc", "llm_dt", "llm_crdt"], [0, 1]))
    assert calls == [1]                                   # once, however many jobs need it


def test_a_pool_without_one_converts_nothing(monkeypatch):
    calls = _calls(monkeypatch)
    ex.convert_backbones(ex.tasks(load_profile("smoke"), ["bc", "td3_bc"], [0]))
    assert calls == []


def test_prefetch_converts_before_the_pool_runs(monkeypatch):
    order: list[str] = []
    monkeypatch.setattr(ex, "convert_backbones", lambda work: order.append(f"convert {len(work)}"))
    monkeypatch.setattr(ex.jobgraph, "run", lambda *a, **k: order.append("pool"))
    monkeypatch.setattr(ex.jobgraph, "graph", lambda work, *a: work)
    ex.prefetch(iter(ex.tasks(load_profile("smoke"), ["llm_dt"], [0, 1])), workers=2, progress=False)
    assert order == ["convert 2", "pool"]                 # a generator of tasks is read once, into a list

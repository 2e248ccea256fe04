"""The modules of ``uavdc_core.pipeline`` form layers: no chain of imports (anywhere in a module,
inside functions too) leads from a module back to itself."""
from __future__ import annotations

from pathlib import Path

from uavdc_core import cache
from uavdc_core.pipeline import __file__ as _PIPELINE_INIT

PACKAGE = "uavdc_core.pipeline"


def _imports() -> dict[str, set[str]]:
    """Each pipeline module -> the pipeline modules its import statements name (cache._imports
    walks every ``import`` of a module's syntax tree, function-level ones included)."""
    names = [f"{PACKAGE}.{p.stem}" for p in sorted(Path(_PIPELINE_INIT).parent.glob("*.py")) if p.stem != "__init__"]
    return {m: {d for d in cache._imports(m)[0] if d in names} for m in names}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as [a, b, ..., a], or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        path.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                return path[path.index(d):] + [d]
            if d not in state and (found := visit(d)):
                return found
        path.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_the_cycle_finder_names_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None


def test_pipeline_modules_import_no_cycle():
    graph = _imports()
    assert {"experiments", "jobs", "studies"} <= {m.rsplit(".", 1)[1] for m in graph}
    cycle = _cycle(graph)
    assert cycle is None, "import cycle in uavdc_core.pipeline: " + " -> ".join(c.rsplit(".", 1)[1] for c in cycle)

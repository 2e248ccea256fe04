"""The package's folders are its layers, and imports point only down them (or within a layer)."""
from pathlib import Path

import uavdc_core
from uavdc_core import cache

# bottom to top; the root modules checks, cache and provenance are the foundation, profiles sits on the simulator
LAYERS = [("checks", "cache", "provenance"), ("sim",), ("profiles",), ("data",), ("learn",), ("pipeline",), ("report",)]


def _layer(module: str) -> int:
    part = module.split(".")[1]
    return next(i for i, names in enumerate(LAYERS) if part in names)


def _modules() -> list[str]:
    root = Path(uavdc_core.__file__).parent
    names = [cache._name_of(p) for p in sorted(root.rglob("*.py"))]
    return [n for n in names if n != "uavdc_core" and not cache._module_file(n).name == "__init__.py"]


def test_every_module_sits_in_a_layer():
    assert {m.split(".")[1] for m in _modules()} == {p for names in LAYERS for p in names}
    assert len(_modules()) >= 25


def test_imports_point_only_down():
    upward = []
    for module in _modules():
        deps, _ = cache._imports(module)
        for dep in deps:
            if dep.count(".") >= 1 and cache._module_file(dep).name != "__init__.py" and _layer(dep) > _layer(module):
                upward.append(f"{module} -> {dep}")
    assert not upward, "imports that point up a layer:\n" + "\n".join(upward)


def test_the_dataset_container_imports_nothing_of_the_project():
    deps, _ = cache._imports("uavdc_core.data.offline_data")
    assert deps == ()

"""The shape of the code, kept from sliding back: modules of one concept, short functions, public
names between modules, thin pages, and Algorithm 2 readable top to bottom from the learner's update."""
import ast
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MAX_MODULE_LINES = 450
MAX_FUNCTION_LINES = 60
MAX_NOTEBOOK_CODE_LINES = 585
"""60 % of the pages' 975 non-blank code lines before the logic moved into the package."""


def _python_files(*globs: str) -> list[Path]:
    return sorted(p for g in globs for p in ROOT.glob(g))


def _notebook_code(path: Path) -> str:
    nb = json.loads(path.read_text())
    cells = ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code"]
    return "\n".join(line for cell in cells for line in cell.splitlines() if not line.lstrip().startswith(("%", "!")))


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_names_crossing(source: str) -> list[str]:
    """``from project.module import _name`` and ``module._name`` for a project module imported by
    the source (another library's private names are that library's business)."""
    tree = ast.parse(source)
    modules: set[str] = set()
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            ours = node.level > 0 or (node.module or "").split(".")[0] == "uavdc_core"
            for a in node.names:
                if ours and _private(a.name):
                    found.append(f"line {node.lineno}: from {node.module} import {a.name}")
                elif ours:
                    modules.add(a.asname or a.name)
        elif isinstance(node, ast.Import):
            modules.update(a.asname or a.name.split(".")[0] for a in node.names if a.name.startswith("uavdc_core"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            base = node.value
            while isinstance(base, ast.Attribute):
                base = base.value
            if isinstance(base, ast.Name) and base.id in modules:
                found.append(f"line {node.lineno}: {ast.unparse(node)}")
    return found


def test_the_private_name_check_sees_both_forms():
    assert private_names_crossing("from uavdc_core.learn.crdt import _x\n") != []
    assert private_names_crossing("from .crdt import _x\n") != []
    assert private_names_crossing("from uavdc_core.pipeline import experiments as ex\nex._work()\n") != []
    assert private_names_crossing("import torch\ntorch._foreach_add_([], 1)\n") == []
    assert private_names_crossing("from uavdc_core.learn.crdt import train_dt\n") == []


def test_no_private_name_crosses_a_module_boundary():
    crossing = {}
    for path in _python_files("uavdc_core/**/*.py", "scripts/*.py", "benchmarks/*.py"):
        crossing[str(path.relative_to(ROOT))] = private_names_crossing(path.read_text())
    for path in _python_files("notebooks/*.ipynb"):
        crossing[str(path.relative_to(ROOT))] = private_names_crossing(_notebook_code(path))
    crossing = {k: v for k, v in crossing.items() if v}
    assert not crossing, f"private names used outside their module (make them public): {crossing}"


def test_no_module_is_over_its_size():
    sizes = {str(p.relative_to(ROOT)): sum(1 for line in p.read_text().splitlines() if line.strip())
             for p in _python_files("uavdc_core/**/*.py")}
    assert not {k: n for k, n in sizes.items() if n > MAX_MODULE_LINES}


def test_no_function_is_over_its_length():
    long = {}
    for path in _python_files("uavdc_core/**/*.py", "scripts/*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long[f"{path.relative_to(ROOT)}:{node.name}"] = n
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"


def test_the_pages_stay_thin():
    lines = sum(1 for p in _python_files("notebooks/*.ipynb") for line in _notebook_code(p).splitlines() if line.strip())
    assert lines <= MAX_NOTEBOOK_CODE_LINES, f"the notebooks hold {lines} code lines; logic belongs in uavdc_core"


def _update_calls() -> tuple[list[str], dict[str, int]]:
    """The learner's own methods that ``CRDTLearner.update`` calls, in call order, and the line of
    every method of the class."""
    tree = ast.parse((ROOT / "uavdc_core/learn/crdt/learner.py").read_text())
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "CRDTLearner")
    lines = {f.name: f.lineno for f in cls.body if isinstance(f, ast.FunctionDef)}
    update = next(f for f in cls.body if isinstance(f, ast.FunctionDef) and f.name == "update")
    calls = [n for n in ast.walk(update) if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
             and isinstance(n.func.value, ast.Name) and n.func.value.id == "self"]
    return [c.func.attr for c in sorted(calls, key=lambda c: (c.lineno, c.col_offset))], lines


def test_algorithm_2_reads_top_to_bottom_from_the_update():
    calls, lines = _update_calls()
    assert calls == ["td_targets", "critic_update", "dt_actions", "dt_update", "soft_update"]
    at = [lines[c] for c in calls]
    assert at == sorted(at) and at[0] > lines["update"], f"the steps of update are defined out of order: {at}"


@pytest.mark.parametrize("module", ["config", "segments", "build", "learner", "training", "averaging",
                                    "control", "checkpoint", "parameters", "jobs"])
def test_the_decision_transformers_are_one_concept_per_module(module):
    import importlib
    mod = importlib.import_module(f"uavdc_core.learn.crdt.{module}")
    assert mod.__doc__ and mod.__all__
    facade = importlib.import_module("uavdc_core.learn.crdt")
    assert all(not _private(n) for n in facade.__all__)

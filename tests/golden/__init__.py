"""The smoke book's results, as a committed copy: a change that should leave every number as it is
(a refactor, a move, a faster kernel) is checked against it by ``tests/test_notebooks.py``.

Refresh it only when a change is meant to alter results, and say so in the commit:
``python -m tests.golden <results folder of a smoke build>`` (e.g. ``results/smoke``).
"""
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent / "smoke"


def volatile(key: str) -> bool:
    """What differs between two builds of the same numbers: timings and the commit."""
    return key == "commit" or key.endswith("wall_s") or key.endswith("_ms")


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if not volatile(str(k))}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def differences(expected, actual, path: str = "") -> list[str]:
    if isinstance(expected, dict) and isinstance(actual, dict):
        out = [f"{path}.{k}: missing" for k in expected if k not in actual]
        out += [f"{path}.{k}: new" for k in actual if k not in expected]
        for k in expected.keys() & actual.keys():
            out += differences(expected[k], actual[k], f"{path}.{k}")
        return out
    if isinstance(expected, list) and isinstance(actual, list) and len(expected) == len(actual):
        return [d for i, (e, a) in enumerate(zip(expected, actual)) for d in differences(e, a, f"{path}[{i}]")]
    return [] if expected == actual else [f"{path}: {str(expected)[:80]} -> {str(actual)[:80]}"]


def write(results: Path) -> None:
    HERE.mkdir(exist_ok=True)
    for f in sorted(Path(results).glob("*.json")):
        (HERE / f.name).write_text(json.dumps(strip(json.loads(f.read_text())), indent=1, sort_keys=True) + "\n")

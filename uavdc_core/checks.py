"""Validation of notebook parameters: a bad value fails at the parameters cell, naming the
parameter and what is allowed."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from pathlib import Path
from typing import Any, Iterable, Mapping

__all__ = ["checkpoint_file", "check_int", "check_choice", "check_fraction_list", "check_seeds", "reject_unknown_parameters"]

_KERNEL_NAMES = {"In", "Out", "exit", "quit", "get_ipython", "open"}


def checkpoint_file(folder: Path, checkpoint: str, files: Mapping[str, str]) -> Path:
    """The file of a trained model's ``checkpoint`` in its cache entry (``files``: checkpoint name ->
    file name, as the learner saves them), or an error naming what is allowed or missing."""
    if checkpoint not in files:
        raise ValueError(f"checkpoint must be one of {tuple(files)}, got {checkpoint!r}")
    path = Path(folder) / files[checkpoint]
    if not path.is_file():
        raise ValueError(f"{Path(folder).name} has no {checkpoint!r} checkpoint ({files[checkpoint]} is missing)")
    return path


def reject_unknown_parameters(namespace: dict[str, Any], declared: Iterable[str]) -> None:
    """Fail when papermill injected a parameter the page does not have (``-p seeds ...`` on a
    page without ``seeds``): papermill itself only warns, and the page would run to the end with
    the parameter ignored. ``declared`` is ``set(globals())`` taken at the end of the parameters
    cell, before papermill's injected cell runs."""
    declared = set(declared)
    unknown = sorted(k for k in namespace if k not in declared and not k.startswith("_") and k not in _KERNEL_NAMES)
    if unknown:
        allowed = sorted(k for k in declared if not k.startswith("_") and k not in _KERNEL_NAMES)
        raise ValueError(f"unknown parameter(s) {unknown}; this page takes {allowed}")


def check_int(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"parameter {name!r} must be an integer, got {value!r} ({type(value).__name__})")
    if (low is not None and value < low) or (high is not None and value > high):
        bounds = f"[{low if low is not None else '-inf'}, {high if high is not None else 'inf'}]"
        raise ValueError(f"parameter {name!r} must lie in {bounds}, got {value}")
    return value


def check_choice(name: str, value: Any, allowed: Iterable[Any]) -> Any:
    allowed = list(allowed)
    if value not in allowed:
        raise ValueError(f"parameter {name!r} must be one of {allowed}, got {value!r}")
    return value


def check_fraction_list(name: str, values: Any) -> list[float]:
    if not isinstance(values, (list, tuple)) or not values:
        raise ValueError(f"parameter {name!r} must be a non-empty list of fractions in (0, 1], got {values!r}")
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 < v <= 1.0:
            raise ValueError(f"parameter {name!r} must hold fractions in (0, 1], got {v!r}")
    return [float(v) for v in values]


def check_seeds(name: str, values: Any) -> list[int]:
    if not isinstance(values, (list, tuple)) or not values:
        raise ValueError(f"parameter {name!r} must be a non-empty list of integer seeds, got {values!r}")
    return [check_int(f"{name}[{i}]", v, 0) for i, v in enumerate(values)]

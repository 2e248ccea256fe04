"""Machine-readable results files: what each notebook measured, for the tests and the claims page.

Files live in ``$UAVDC_RESULTS`` (default ``results/``), one JSON file per page and profile:
``results/<profile>/<page>.json``. Writes are atomic.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["results_dir", "save_results", "load_results"]


def results_dir(profile: str) -> Path:
    d = Path(os.environ.get("UAVDC_RESULTS", "results")) / profile
    d.mkdir(parents=True, exist_ok=True)
    return d


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        return None if math.isnan(f) else f
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def save_results(page: str, profile: str, data: dict[str, Any]) -> Path:
    """Write ``data`` to results/<profile>/<page>.json atomically; returns the path."""
    path = results_dir(profile) / f"{page}.json"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{page}-", suffix=".json")
    with os.fdopen(fd, "w") as f:
        json.dump({"page": page, "profile": profile, **_plain(data)}, f, indent=1)
    os.replace(tmp, path)
    return path


def load_results(page: str, profile: str) -> dict[str, Any] | None:
    """The results of a page, or None when that page has not run at this profile."""
    path = results_dir(profile) / f"{page}.json"
    return json.loads(path.read_text()) if path.is_file() else None

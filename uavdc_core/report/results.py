"""Machine-readable results files: what each notebook measured, for the tests and the claims page.

Files live in ``$UAVDC_RESULTS`` (default ``results/``), one JSON file per page and profile:
``results/<name>/<page>.json``, where the name is the profile's (``cpu``) when its content is the
built-in profile's, and the name plus a hash of its content otherwise (``smoke-1a2b3c4d`` for
``smoke`` with overrides, or for another file called ``smoke.yaml``), so runs with other settings
never overwrite the book's. Each file records the profile's sections, the commit, the CPU family
and the precision of the decision transformers (:func:`uavdc_core.provenance.describe`). Writes are
atomic.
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

from .. import provenance
from ..cache import umask_mode

__all__ = ["results_dir", "results_name", "save_results", "load_results", "origin"]


def results_name(profile) -> str:
    """The folder name of a profile's results (a Profile, a profile name or YAML path; any other
    string is used as it is, as a label)."""
    from ..profiles import PROFILE_NAMES, Profile, load_profile
    if isinstance(profile, str):
        if profile in PROFILE_NAMES or not profile.endswith((".yaml", ".yml")):
            return profile  # a built-in profile by name is its own content; anything else is a label
        profile = load_profile(profile)
    if not isinstance(profile, Profile):
        raise ValueError(f"profile must be a Profile, a profile name or a YAML path, got {profile!r}")
    return profile.results_name


def results_dir(profile) -> Path:
    d = Path(os.environ.get("UAVDC_RESULTS", "results")) / results_name(profile)
    d.mkdir(parents=True, exist_ok=True)
    return d


# A measured number under one of these keys is never NaN: a NaN there means a diverged model or a
# broken evaluation, and the page must stop instead of writing `null`. (An interval's half-width
# from one seed is NaN by design: it is unknown, and is written as null.)
_NEVER_NAN = ("mean", "efficiency", "full", "half")


def _plain(obj: Any, where: str = "") -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v, f"{where}.{k}" if where else str(k)) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v, where) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist(), where)
    if isinstance(obj, (np.floating, float)):
        f = float(obj)
        if math.isnan(f) and where.rsplit(".", 1)[-1] in _NEVER_NAN:
            raise ValueError(f"result {where} is NaN: a model diverged or an evaluation broke; not saved")
        return None if math.isnan(f) else f
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def origin(profile) -> dict[str, Any]:
    """What a results file of ``profile`` records of the machine: its CPU family and the precision
    that the profile's ``dt.precision`` resolves to here (:func:`uavdc_core.provenance.describe`)."""
    from ..profiles import load_profile
    sections = load_profile(profile).to_dict()["sections"]
    return provenance.describe((sections.get("dt") or {}).get("precision", "fp32"))


def save_results(page: str, profile, data: dict[str, Any]) -> Path:
    """Write ``data`` to results/<name>/<page>.json atomically (see :func:`results_name`); returns
    the path."""
    from ..profiles import Profile
    path = results_dir(profile) / f"{page}.json"
    if isinstance(profile, Profile):
        data = {"profile_sections": profile.to_dict()["sections"], "commit": provenance.commit(), **origin(profile),
                **data}
        profile = profile.name
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{page}-", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump({"page": page, "profile": profile, **_plain(data)}, f, indent=1)
        os.chmod(tmp, umask_mode(0o666))  # mkstemp makes 0600: results are for every reader the umask allows
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_results(page: str, profile) -> dict[str, Any] | None:
    """The results of a page, or None when that page has not run at this profile."""
    path = results_dir(profile) / f"{page}.json"
    return json.loads(path.read_text()) if path.is_file() else None

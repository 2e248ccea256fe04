"""The experiment cache: every expensive step is a pure function of its config, stored on disk.

An entry is a folder named by a hash of (kind, config, code version). It is built in a temporary
folder beside it and renamed into place only when complete, with a manifest of the SHA-256 of
every file; an entry whose manifest is missing or does not match (an interrupted or corrupt
write) is rebuilt. A sweep whose run was interrupted therefore resumes at the first missing job.

The location is ``$UAVDC_CACHE`` or ``.cache/uavdc`` under the working directory.
"""
from __future__ import annotations

import hashlib
import json
import os
import pickle
import shutil
import sys
import tempfile
import types
from pathlib import Path
from typing import Any, Callable, Iterable

__all__ = ["cache_root", "entry_key", "lookup", "cached_dir", "cached_value", "code_version", "CacheEntryError"]

MANIFEST = "MANIFEST.json"
_PACKAGE_DIR = Path(__file__).resolve().parent


class CacheEntryError(RuntimeError):
    """A cache entry failed to build; nothing was written in its place."""


def cache_root() -> Path:
    root = Path(os.environ.get("UAVDC_CACHE", Path.cwd() / ".cache" / "uavdc")).expanduser()
    root.mkdir(parents=True, exist_ok=True)
    return root


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def code_version(modules: Iterable[types.ModuleType | str] | None = None) -> str:
    """Hash of the source of the given modules (default: the whole ``uavdc_core`` package)."""
    if modules is None:
        files = sorted(p for p in _PACKAGE_DIR.glob("*.py") if p.name != "plotting.py")
    else:
        files = []
        for m in modules:
            mod = sys.modules[m] if isinstance(m, str) else m
            files.append(Path(mod.__file__).resolve())
    h = hashlib.sha256()
    for f in files:
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _canonical(obj: Any) -> Any:
    if hasattr(obj, "to_dict"):
        return _canonical(obj.to_dict())
    if isinstance(obj, dict):
        return {str(k): _canonical(v) for k, v in sorted(obj.items(), key=lambda kv: str(kv[0]))}
    if isinstance(obj, (list, tuple)):
        return [_canonical(v) for v in obj]
    if hasattr(obj, "__dataclass_fields__"):
        import dataclasses
        return _canonical(dataclasses.asdict(obj))
    if isinstance(obj, float):
        return repr(obj)
    return obj


def entry_key(kind: str, config: Any, code: str) -> str:
    payload = json.dumps({"kind": kind, "config": _canonical(config), "code": code}, sort_keys=True)
    return f"{kind}-{hashlib.sha256(payload.encode()).hexdigest()[:20]}"


def _valid(entry: Path) -> bool:
    manifest = entry / MANIFEST
    if not manifest.is_file():
        return False
    try:
        files = json.loads(manifest.read_text())["files"]
        return all((entry / name).is_file() and _sha256(entry / name) == digest
                   for name, digest in files.items())
    except (ValueError, KeyError, OSError):
        return False


def lookup(kind: str, config: Any, code: Iterable[types.ModuleType | str] | None = None) -> Path | None:
    """The folder of a valid cache entry, or None when it would have to be built."""
    entry = cache_root() / entry_key(kind, config, code_version(code))
    return entry if _valid(entry) else None


def cached_dir(kind: str, config: Any, build: Callable[[Path], None],
               code: Iterable[types.ModuleType | str] | None = None) -> Path:
    """The folder of a cache entry, built by ``build(tmp_folder)`` when missing or corrupt.

    :param kind: a short name of the step ("sac", "dataset", "bc", ...), the key's prefix.
    :param config: anything JSON-like (dataclasses and objects with ``to_dict`` included) that
        determines the result completely.
    :param build: writes the entry's files into the folder it is given.
    :param code: modules whose source enters the key (default: the whole package).
    """
    root = cache_root()
    entry = root / entry_key(kind, config, code_version(code))
    if _valid(entry):
        return entry
    tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{entry.name}-", dir=root))
    try:
        build(tmp)
        files = {str(p.relative_to(tmp)): _sha256(p) for p in sorted(tmp.rglob("*")) if p.is_file()}
        (tmp / "config.json").write_text(json.dumps({"kind": kind, "config": _canonical(config)},
                                                    indent=1))
        files["config.json"] = _sha256(tmp / "config.json")
        (tmp / MANIFEST).write_text(json.dumps({"files": files}, indent=1))
        if entry.exists() and not _valid(entry):  # a corrupt or partial entry: replace it
            shutil.rmtree(entry, ignore_errors=True)
        try:
            os.replace(tmp, entry)
        except OSError:
            if not _valid(entry):  # not a concurrent writer's finished entry: a real failure
                raise
            shutil.rmtree(tmp, ignore_errors=True)  # another process built the same entry first
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return entry


def cached_value(kind: str, config: Any, compute: Callable[[], Any],
                 code: Iterable[types.ModuleType | str] | None = None) -> Any:
    """A picklable value computed once by ``compute()`` and then read from the cache."""
    def build(folder: Path) -> None:
        with open(folder / "value.pkl", "wb") as f:
            pickle.dump(compute(), f, protocol=pickle.HIGHEST_PROTOCOL)

    entry = cached_dir(kind, config, build, code)
    with open(entry / "value.pkl", "rb") as f:
        return pickle.load(f)

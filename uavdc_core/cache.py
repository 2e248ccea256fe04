"""The experiment cache: every expensive step is a pure function of its config, stored on disk.

An entry is a folder named by a hash of (kind, config, code version). It is built in a temporary
folder beside it and renamed into place only when complete, with a manifest of the SHA-256 of
every file; an entry whose manifest is missing or does not match (an interrupted or corrupt
write) is rebuilt. A sweep whose run was interrupted therefore resumes at the first missing job.

Entries refer to each other by key (never by path), so a cache can be copied or moved whole.
While one process builds an entry it holds a lock on it (``.locks/<key>``, an ``flock`` that
dies with its holder): a second process asking for the same entry waits and then reuses it.

The code version of an entry is derived, not listed: the code (the syntax tree, without
docstrings and comments) of the module that computes it and of every project module that module
imports (directly or inside a function), found by reading their ``import`` statements. Modules that only move results around (this cache, the
profiles, the studies, the report) declare ``RESULT_NEUTRAL = True`` and are left out, so
editing them retrains nothing.

The location is ``$UAVDC_CACHE`` or ``.cache/uavdc`` under the working directory.
"""
from __future__ import annotations

import ast
import contextlib
import fcntl
import functools
import hashlib
import json
import os
import pickle
import shutil
import tempfile
import types
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator

__all__ = ["cache_root", "entry_key", "lookup", "cached_dir", "cached_value", "code_version",
           "module_closure", "lookup_key", "verify", "umask_mode", "CacheEntryError", "entry_names",
           "export_entries", "import_entries", "sweep_dead"]

RESULT_NEUTRAL = True
MANIFEST = "MANIFEST.json"
STAT = ".stat.json"
_PACKAGE = "uavdc_core"
_PACKAGE_DIR = Path(__file__).resolve().parent


class CacheEntryError(RuntimeError):
    """A cache entry failed to build, or a referenced entry is missing; nothing was written."""


def cache_root() -> Path:
    """``$UAVDC_CACHE`` (or ``.cache/uavdc``), created if missing."""
    root = Path(os.environ.get("UAVDC_CACHE", Path.cwd() / ".cache" / "uavdc")).expanduser()
    if root.exists() and not root.is_dir():
        raise ValueError(f"UAVDC_CACHE must name a folder (or a path where one can be created), "
                         f"got the file {root}")
    root.mkdir(parents=True, exist_ok=True)
    return root


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# -- code versions ---------------------------------------------------------------------------------
def _module_file(name: str) -> Path | None:
    rel = name.split(".")[1:]
    for cand in (_PACKAGE_DIR.joinpath(*rel).with_suffix(".py"), _PACKAGE_DIR.joinpath(*rel, "__init__.py")):
        if cand.is_file():
            return cand
    return None


@functools.lru_cache(maxsize=None)
def _imports(name: str) -> tuple[tuple[str, ...], bool]:
    """The project modules that module ``name`` imports anywhere in its source, and whether it
    declares itself RESULT_NEUTRAL."""
    path = _module_file(name)
    tree = ast.parse(path.read_text())
    neutral = any(isinstance(n, ast.Assign) and any(getattr(t, "id", None) == "RESULT_NEUTRAL" for t in n.targets)
                  for n in tree.body)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == _PACKAGE)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.split(".")[0] != _PACKAGE:
                continue
            for a in node.names:  # `from . import env` names a module, `from .env import X` a member
                sub = f"{mod}.{a.name}"
                found.add(sub if _module_file(sub) else mod)
    return tuple(sorted(m for m in found if _module_file(m) and m != name)), neutral


def module_closure(modules: Iterable[str]) -> list[Path]:
    """Source files of ``modules`` and of every project module they import, transitively.
    RESULT_NEUTRAL modules are neither hashed nor walked: they compute nothing a result depends
    on, so whatever a computing module needs it imports itself."""
    seen: set[str] = set()
    files: set[Path] = set()
    todo = [m if isinstance(m, str) else m.__name__ for m in modules]
    roots = set(todo)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        deps, neutral = _imports(name)
        if not neutral or name in roots:
            files.add(_module_file(name))
            todo.extend(deps)
    return sorted(files)


def code_version(modules: Iterable[types.ModuleType | str] | None = None) -> str:
    """Hash of the source that can change a result computed by ``modules`` (their import
    closure; default: every module of the package). ``[]``: no project code (e.g. a converted
    weight file). Computed once per process and set of modules: every key asks for it, and the
    code a process runs does not change while it runs."""
    names = None if modules is None else tuple(sorted(m if isinstance(m, str) else m.__name__ for m in modules))
    return _code_version(names)


@functools.lru_cache(maxsize=None)
def _code_version(modules: tuple[str, ...] | None) -> str:
    if modules is None:
        files = [p for p in sorted(_PACKAGE_DIR.rglob("*.py")) if not _imports(_name_of(p))[1]]
    else:
        files = module_closure(modules)
    h = hashlib.sha256()
    for f in files:
        h.update(str(f.relative_to(_PACKAGE_DIR)).encode())
        h.update(_code_of(f))
    return h.hexdigest()[:16]


def _code_of(path: Path) -> bytes:
    """A module's code without its docstrings and comments (its syntax tree, less every bare
    string statement): rewording documentation retrains nothing, any change of code does."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list):
            kept = [s for s in body if not (isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant)
                                            and isinstance(s.value.value, str))]
            node.body = kept or [ast.Pass()]
    return ast.dump(tree, include_attributes=False).encode()


def _name_of(path: Path) -> str:
    rel = path.relative_to(_PACKAGE_DIR).with_suffix("")
    parts = [p for p in rel.parts if p != "__init__"]
    return ".".join([_PACKAGE, *parts])


# -- keys and entries ------------------------------------------------------------------------------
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


def _stat(entry: Path, names: Iterable[str]) -> dict[str, list[int]]:
    out = {}
    for name in names:
        st = (entry / name).stat()
        out[name] = [st.st_size, st.st_mtime_ns]
    return out


def verify(entry: Path) -> bool:
    """Full check: every file of the manifest is there with its SHA-256."""
    try:
        files = json.loads((entry / MANIFEST).read_text())["files"]
        ok = all((entry / name).is_file() and _sha256(entry / name) == digest for name, digest in files.items())
    except (ValueError, KeyError, OSError):
        return False
    if ok:  # remember what the verified files look like: later lookups compare size and mtime
        with contextlib.suppress(OSError):
            _atomic_write(entry / STAT, json.dumps(_stat(entry, files)))
    return ok


def _valid(entry: Path) -> bool:
    """Cheap check (size and mtime as recorded by the last full check); a full check when they
    differ, e.g. on first use after a copy."""
    if not (entry / MANIFEST).is_file():
        return False
    try:
        files = json.loads((entry / MANIFEST).read_text())["files"]
        if json.loads((entry / STAT).read_text()) == _stat(entry, files):
            return True
    except (ValueError, KeyError, OSError):
        pass
    return verify(entry)


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def lookup(kind: str, config: Any, code: Iterable[types.ModuleType | str] | None = None) -> Path | None:
    """The folder of a valid cache entry, or None when it would have to be built."""
    return lookup_key(entry_key(kind, config, code_version(code)))


def lookup_key(key: str) -> Path | None:
    """The folder of the valid entry named ``key``, or None."""
    entry = cache_root() / key
    return entry if _valid(entry) else None


@contextlib.contextmanager
def _locked(root: Path, name: str) -> Iterator[None]:
    """An exclusive lock on one entry; released when the holder exits, also when it is killed."""
    locks = root / ".locks"
    locks.mkdir(exist_ok=True)
    with open(locks / name, "a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def _pid_alive(pid: int) -> bool:
    """Whether process ``pid`` still runs. A killed worker whose parent died too can stay a zombie
    (where nothing reaps orphans, as in some containers): it builds nothing, so it counts as gone."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rpartition(")")[2].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def sweep_dead(parent: Path, prefix: str) -> None:
    """Remove the folders ``<prefix><pid>-*`` under ``parent`` whose process ``pid`` is gone (a
    builder killed mid-build)."""
    for tmp in parent.glob(f"{prefix}*"):
        try:
            pid = int(tmp.name[len(prefix):].split("-")[0])
        except ValueError:
            pid = -1
        if pid != os.getpid() and not _pid_alive(pid):
            shutil.rmtree(tmp, ignore_errors=True)


def umask_mode(mode: int) -> int:
    """``mode`` less the process's umask (files made by mkstemp / mkdtemp ignore the umask)."""
    mask = os.umask(0)
    os.umask(mask)
    return mode & ~mask


def cached_dir(kind: str, config: Any, build: Callable[[Path], None],
               code: Iterable[types.ModuleType | str] | None = None) -> Path:
    """The folder of a cache entry, built by ``build(tmp_folder)`` when missing or corrupt.

    :param kind: a short name of the step ("sac", "dataset", "bc", ...), the key's prefix.
    :param config: anything JSON-like (dataclasses and objects with ``to_dict`` included) that
        determines the result completely.
    :param build: writes the entry's files into the folder it is given.
    :param code: modules whose import closure enters the key (default: the whole package).
    """
    root = cache_root()

    def fill(tmp: Path) -> None:
        build(tmp)
        files = {str(p.relative_to(tmp)): _sha256(p) for p in sorted(tmp.rglob("*")) if p.is_file()}
        (tmp / "config.json").write_text(json.dumps({"kind": kind, "config": _canonical(config)}, indent=1))
        files["config.json"] = _sha256(tmp / "config.json")
        (tmp / MANIFEST).write_text(json.dumps({"files": files}, indent=1))
        (tmp / STAT).write_text(json.dumps(_stat(tmp, files)))

    return _install(root, entry_key(kind, config, code_version(code)), fill)


def _install(root: Path, name: str, fill: Callable[[Path], None]) -> Path:
    """The valid entry ``name`` of ``root``; when missing or corrupt, ``fill(tmp)`` writes it (its
    files and manifest) into a temporary folder beside it, renamed into place under the entry's
    lock only when complete. A second process waits for the lock and reuses the entry."""
    entry = root / name
    if _valid(entry):
        return entry
    with _locked(root, name):
        if _valid(entry):  # another process built it while we waited
            return entry
        sweep_dead(root, f".tmp-{name}-")
        tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{name}-{os.getpid()}-", dir=root))
        try:
            os.chmod(tmp, umask_mode(0o777))
            fill(tmp)
            if entry.exists():  # a corrupt or partial entry: replace it
                shutil.rmtree(entry, ignore_errors=True)
            os.replace(tmp, entry)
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


# -- moving entries between machines -----------------------------------------------------------
def entry_names(root: Path | None = None) -> set[str]:
    """Names of the finished entries under ``root`` (default: the cache), valid or not."""
    root = cache_root() if root is None else root
    return {p.name for p in root.iterdir() if p.is_dir() and not p.name.startswith(".")}


def export_entries(names: Iterable[str], root: Path | None = None) -> bytes:
    """Valid entries ``names`` of ``root`` as one tar archive (what a remote worker sends back)."""
    import io
    import tarfile

    root = cache_root() if root is None else root
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w") as tar:
        for name in sorted(set(names)):
            entry = root / name
            if not _valid(entry):
                raise CacheEntryError(f"cannot export cache entry {name!r}: it is missing or corrupt in {root}")
            for path in sorted(entry.rglob("*")):
                if path.is_file() and path.name != STAT:  # the stat record is of this machine's files
                    tar.add(path, arcname=f"{name}/{path.relative_to(entry)}", recursive=False)
    return buf.getvalue()


def import_entries(blob: bytes, root: Path | None = None) -> list[str]:
    """Unpack an :func:`export_entries` archive into ``root`` (default: the cache). Each entry is
    extracted beside its place, checked against its manifest and renamed into place under its
    lock, as a locally built one: an interrupted import leaves only a temporary folder. Entries
    already present and valid are kept. Returns the names imported."""
    import io
    import tarfile

    root = cache_root() if root is None else root
    root.mkdir(parents=True, exist_ok=True)
    imported = []
    with tarfile.open(fileobj=io.BytesIO(blob), mode="r") as tar:
        members: dict[str, list[tarfile.TarInfo]] = {}
        for m in tar.getmembers():
            name, _, rest = m.name.partition("/")
            if not m.isfile() or not rest or name.startswith(".") or ".." in Path(m.name).parts:
                raise CacheEntryError(f"not a cache archive: unexpected member {m.name!r}")
            members.setdefault(name, []).append(m)
        for name, files in members.items():
            if _valid(root / name):
                continue

            def fill(tmp: Path, name: str = name, files: list = files) -> None:
                for m in files:
                    m.name = m.name.partition("/")[2]
                    tar.extract(m, tmp, filter="data")
                if not verify(tmp):
                    raise CacheEntryError(f"cache archive entry {name!r} does not match its manifest")

            _install(root, name, fill)
            imported.append(name)
    return imported

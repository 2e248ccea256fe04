"""The generated page that says how the book was built (``generated/reproducibility.md``) and the
build log beside it (``generated/build_log.json``): the profile, each page's parameters and wall
time, the cache's use, the package versions, the machine, how to rebuild and how to cite.

Every function takes the book's folders as arguments: the build (``scripts/build_book.py``) may
run from a copy of the book's sources, with this package installed elsewhere.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # writes a page about the build; editing it retrains nothing (see cache.code_version)

import json
import os
import platform
import sys
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from .book import executed_pages

__all__ = ["NO_COMMIT", "commit_recorded", "commit_words", "KEY_PACKAGES", "CITATION", "BuildStats", "package_version", "machine_info", "notebook_parameters",
           "copy_results", "write_build_log", "write_reproducibility"]

KEY_PACKAGES = ["uavdc", "numpy", "scipy", "torch", "transformers", "peft", "gymnasium",
                "stable-baselines3", "minari", "papermill", "jupyter-book", "matplotlib"]
"""The packages whose versions the page lists."""

CITATION = """@article{chen2025llmcrdt,
  title   = {Large Language Model-Empowered Decision Transformer
             for {UAV}-Enabled Data Collection},
  author  = {Chen, Zhixiong and Wang, Jiangzhou and Shin, Hyundong and Nallanathan, Arumugam},
  journal = {arXiv preprint arXiv:2509.13934},
  year    = {2025}
}"""
"""The paper this book re-executes (its arXiv record)."""


@dataclass(frozen=True)
class BuildStats:
    """What a build measured of itself, each None when it did not happen (a build of some pages
    trains nothing up front)."""
    built: int | None = None       # cache entries this build computed
    reused: int | None = None      # cache entries earlier builds had left, used by this one
    train_s: float | None = None   # wall time of training every job up front
    pages_s: float | None = None   # wall time of executing the pages
    workers: int | None = None     # pages executed at a time


def package_version(name: str) -> str:
    """The installed version of ``name``, or ``not installed``."""
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def machine_info() -> dict[str, Any]:
    """The machine the book was built on: platform, Python, cores, memory, torch threads and GPU."""
    info = {"platform": platform.platform(), "python": sys.version.split()[0],
            "cpu_count": os.cpu_count(), "processor": platform.processor() or platform.machine()}
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
        info["memory_gib"] = round(kb / 2**20, 1)
    except OSError:
        pass
    try:
        import torch
        info["torch_threads"] = torch.get_num_threads()
        info["gpu"] = torch.cuda.get_device_name(0) if torch.cuda.is_available() else "none"
    except ImportError:
        pass
    return info


def notebook_parameters(notebook: Path) -> list[tuple[str, str, str]]:
    """(name, default, what it is) of each parameter a notebook declares in its ``parameters``
    cell, read from the cell itself (the page's copy of that cell is not shown)."""
    import nbformat

    nb = nbformat.read(notebook, as_version=4)
    cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
    out = []
    for line in cell.source.splitlines():
        code, _, comment = line.partition("#")
        name, eq, default = code.partition("=")
        if eq and name.strip().isidentifier() and not name.strip().startswith("_"):
            default, comment = default.strip(), comment.strip()
            if default == "None":  # "None: the profile's values" reads as its own default, in words
                default, comment = "unset", comment.removeprefix("None:").strip()
            comment = comment.replace("None:", "unset:")
            out.append((name.strip(), default, comment))
    return out


def copy_results(profile: str, pages: list[dict], out_dir: Path) -> list[Path]:
    """The results files of this build, copied into ``out_dir``/results beside the generated pages
    so that the book links them for download."""
    import shutil

    from .results import results_dir

    dest = Path(out_dir) / "results"
    dest.mkdir(parents=True, exist_ok=True)
    copied = []
    for page in executed_pages(pages):
        src = results_dir(profile) / f"{page}.json"
        if src.is_file():
            shutil.copy(src, dest / src.name)
            copied.append(dest / src.name)
    return copied


def write_build_log(log: list[dict], profile: str, pages: list[dict], out_dir: Path,
                    stats: BuildStats) -> dict[str, Any]:
    """``out_dir``/build_log.json: this build's page records over those of earlier builds (a build
    of some pages keeps the others' records), the commit, the machine and what the results files
    record of it. Returns what it wrote."""
    from .. import provenance
    from .results import origin

    path = Path(out_dir) / "build_log.json"
    old = {r["page"]: r for r in json.loads(path.read_text()).get("pages", [])} if path.is_file() else {}
    old.update({r["page"]: r for r in log})
    records = [old[p["output"]] for p in pages if p["output"] in old]
    machine = machine_info() | origin(profile)  # what the results files of this build record
    written = {"profile": profile, "commit": provenance.commit(short=True) or "unknown", "machine": machine,
               "cache": {"built": stats.built, "reused": stats.reused}, "train_s": stats.train_s, "pages": records}
    path.write_text(json.dumps(written, indent=1))
    return written


NO_COMMIT = "not recorded (built outside a git checkout)"
"""What the pages say where the build found no git commit to record (review 8, B-12: not "unknown")."""


def commit_recorded(commit: str | None) -> bool:
    """Whether the build recorded a git commit (a build outside a checkout writes none, or "unknown")."""
    return bool(commit) and commit != "unknown"


def commit_words(commit: str | None, digits: int | None = None) -> str:
    """A commit as the pages write it: "`26d5455`", or :data:`NO_COMMIT` where none was recorded."""
    if not commit_recorded(commit):
        return NO_COMMIT
    return f"`{commit[:digits] if digits else commit}`"


def _summary(build: dict[str, Any], stats: BuildStats) -> list[str]:
    """The page's title, its admonition (profile, commit, CPU family, precision) and the paragraphs
    on wall time and the cache."""
    profile, commit, machine = build["profile"], build["commit"], build["machine"]
    cache_line = ("" if stats.built is None else
                  f" This build computed {stats.built} new cache entries (trained models, datasets, evaluations) "
                  f"on top of the {stats.reused} entries that earlier builds had left in it (an entry is used only if "
                  f"its configuration and code are those of this build).")
    return ["# Reproducibility", "",
            f":::{{admonition}} How this book was built — {profile} profile",
            f":class: {'warning' if profile == 'smoke' else 'note'}",
            f"Built at profile **{profile}** from commit {commit_words(commit)} on a CPU of family **{machine['cpu_family']}**, "
            f"the decision transformers in **{machine['dt_precision']}**. Every page below ran at that profile"
            # said only where a commit was recorded: else no row holds one (review 23, B23-7)
            + ("; the commit that wrote each page's results file is in its row" if commit_recorded(commit) else "")
            + (". The same commit gives the same numbers" if commit_recorded(commit) else
               ". This build recorded no commit; two builds of one commit give the same numbers")
            + " on a CPU of the same family: kernels of other instruction sets round differently, even in fp32.",
            ":::", "",
            "This page is written by the build itself (`scripts/build_book.py`). It records the profile "
            "each page ran at, its parameters and wall time, the package versions and the machine.", "",
            f"Commit: {commit_words(commit)}. The pages' wall times below add up to {sum(r['wall_s'] for r in build['pages']):.0f} s of "
            "kernel time" + ("" if stats.pages_s is None else
                             f"; they ran {stats.workers or 'several'} at a time, the claims page last, so executing them took "
                             f"{stats.pages_s:.0f} s of wall-clock time")
            + f" (expensive steps are cached; a rebuild reuses them).{cache_line}",
            _pool_words(stats), ""]


def _pool_words(stats: BuildStats) -> str:
    """What the up-front pool did: with one worker it trains nothing (the pages compute what they miss
    as they run, :func:`~uavdc_core.pipeline.experiments.prefetch`), else it trained every missing job."""
    if stats.train_s is None:
        return ""
    if (stats.workers or 0) <= 1:
        return ("With one worker the build trains nothing before executing the pages: each page computed the jobs "
                "it found missing as it ran" + (f" (this build's {stats.built} new cache entries)" if stats.built else "")
                + ", so the page times below include that training.")
    if stats.built == 0:
        return (f"Every job the pages ask for was in the cache already: the build's pool of {stats.workers} worker "
                f"processes found nothing to train ({stats.train_s:.0f} s), and the page times below read the cache.")
    return (f"Before executing the pages, the build trained and evaluated every job the pages ask for in one pool of "
            f"{stats.workers} worker processes: {stats.train_s:.0f} s. The page times below then read what it computed "
            "from the cache.")


def _pages_table(records: list[dict], profile: str, downloads: set[str]) -> list[str]:
    """One row per page: its profile, parameters, wall time, the commit of its results file and
    the file's download link (``downloads``: the pages whose results file was copied)."""
    from .results import load_results

    lines = ["## Pages", "", "| page | profile | parameters | wall time (s) | results file written at commit | results file |",
             "|:--|:--|:--|--:|:--|:--|"]
    for r in records:
        params = ", ".join(f"`{k}={v}`" for k, v in r["parameters"].items() if k != "profile")
        res = load_results(r["page"], r["parameters"].get("profile", profile)) or {}
        written = f"`{res['commit'][:7]}`" if commit_recorded(res.get("commit")) else "none recorded"   # B24: not "–"
        link = f"{{doc}}`{r['page']}`"  # no text: Sphinx shows the page's own title, the chapter's
        get = (f"{{download}}`{r['page']}.json <results/{r['page']}.json>`" if r["page"] in downloads else "–")
        lines.append(f"| {link} | `{r['parameters'].get('profile')}` | {params or '–'} | {r['wall_s']:.1f} | {written} | {get} |")
    return lines


def _environment_tables(machine: dict[str, Any]) -> list[str]:
    """The versions of :data:`KEY_PACKAGES` and the machine, one property a row."""
    lines = ["", "## Packages", "", "| package | version |", "|:--|:--|"]
    lines += [f"| {p} | {package_version(p)} |" for p in KEY_PACKAGES]
    lines += ["", "## Machine", "", "| property | value |", "|:--|:--|"]
    lines += [f"| {k.replace('_', ' ')} | {({True: 'yes', False: 'no'}.get(v, v) if isinstance(v, bool) else v)} |"
              for k, v in machine.items()]
    return lines


def _rebuild(profile: str, commit: str | None = None) -> list[str]:
    """How to install and rebuild the book, and how to run a notebook with other parameters; without a ``commit``
    recorded, which one to clone is not the page's to say (review 23, B23-7)."""
    at = ("at the commit above" if commit_recorded(commit) else
          "at the commit whose results you want (this build recorded none: it ran outside a git checkout)")
    return ["", "## Install and rebuild", "",
            f"On Linux with Python 3 and `make`: clone the repository {at}, then", "", "```",
            "make venv          # .venv from environment.lock (pip --no-deps)",
            f"make book PROFILE={profile}",
            "make test          # the test suite", "```", "",
            "`environment.lock` pins every package and its version (`make lock` writes it from `requirements.in`). "
            "Trained models are cached in `.cache/uavdc` (or `$UAVDC_CACHE`) and the results files are written "
            "to `results/<profile>/` (or `$UAVDC_RESULTS`); the links in the table above download this build's.",
            "", "## The parameters of each notebook", "",
            "Each notebook declares its parameters in its first code cell (tagged `parameters`, hidden on its page); "
            "papermill replaces them, e.g.", "", "```",
            ".venv/bin/papermill notebooks/07_lora_rank.ipynb out.ipynb \\",
            "    -p profile smoke -y \"ranks: [0, 16]\"",
            ".venv/bin/papermill notebooks/05_dataset_quality.ipynb out.ipynb \\",
            "    -p profile cpu -y \"overrides: {dt.steps: 400}\"",
            "```", "",
            "`overrides` is a mapping of dotted profile settings (`section.field`, or `section.method.field` for one "
            "method, e.g. `behaviour.sac.total_timesteps`) applied on top of the profile; a page run with overrides writes "
            "its results to `results/<profile>-<hash>/`, never over the book's. A bad value stops the page in its "
            "first cells with a message that names the parameter.", ""]


def _parameters_table(pages: list[dict], root: Path) -> list[str]:
    """Every parameter of every notebook (read from ``root``/<notebook>), one a row."""
    lines = ["| notebook (`notebooks/`) | parameter | default | what it is |", "|:--|:--|:--|:--|"]
    for nb in dict.fromkeys(p["notebook"] for p in pages if "notebook" in p):
        for name, default, what in notebook_parameters(Path(root) / nb):
            lines.append(f"| `{Path(nb).stem}` | `{name}` | `{default}` | {what or '–'} |")
    return lines


def _citation(commit: str, profile: str) -> list[str]:
    # a commit no build recorded is no citation (review 24, B23-7's remainder): the repository and the profile then
    this = (f"the repository at commit {commit_words(commit)}" if commit_recorded(commit) else
            "the repository at the commit you build (this build recorded none)")
    return ["", "## How to cite", "", "The paper:", "", "```bibtex", CITATION, "```", "",
            f"This book: {this}, built at profile `{profile}` (this page).", ""]


def write_reproducibility(log: list[dict], profile: str, pages: list[dict], root: Path, out_dir: Path,
                          stats: BuildStats = BuildStats()) -> Path:
    """``out_dir``/reproducibility.md, the generated page that says how this book was built, after
    :func:`write_build_log` and :func:`copy_results` (whose files its table links); ``log``: this
    build's page records, ``pages``: book/pages.yml, ``root``: the folder of the book's sources."""
    build = write_build_log(log, profile, pages, out_dir, stats)
    downloads = {p.stem for p in copy_results(profile, pages, out_dir)}
    lines = [*_summary(build, stats), *_pages_table(build["pages"], profile, downloads),
             *_environment_tables(build["machine"]), *_rebuild(profile, build["commit"]), *_parameters_table(pages, root),
             *_citation(build["commit"], profile)]
    path = Path(out_dir) / "reproducibility.md"
    path.write_text("\n".join(lines) + "\n")
    return path

"""Build the book: execute every page of book/pages.yml with papermill, then render with Jupyter Book.

    python scripts/build_book.py --profile cpu          # what `make book` runs
    python scripts/build_book.py --profile smoke --only 01_system_model --no-html

Executed notebooks go to generated/ (git-ignored), with generated/build_log.json and the
generated reproducibility page (profile, packages, machine, wall time of every page).
Expensive steps inside the notebooks are cached (uavdc_core.cache), so a second build reuses them.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
CLAIMS_PAGE = "09_claims"  # reads every other page's results, so it runs last
KEY_PACKAGES = ["uavdc", "numpy", "scipy", "torch", "transformers", "peft", "gymnasium",
                "stable-baselines3", "minari", "papermill", "jupyter-book", "matplotlib"]


def load_pages(path: Path = ROOT / "book" / "pages.yml") -> list[dict]:
    """book/pages.yml: every page of the book in order (those with a ``notebook`` are executed)."""
    pages = yaml.safe_load(path.read_text())
    for p in pages:
        p.setdefault("parameters", {})
        for field in ("output", "part"):
            if not p.get(field):
                raise ValueError(f"book/pages.yml: every page needs '{field}', got {p!r}")
    return pages


TOC_HEADER = """# Written by scripts/build_book.py from book/pages.yml (edit that file, not this one).
format: jb-book
root: book/intro
defaults:
  numbered: true   # chapters, figures and tables are numbered in the book's own sequence (3.2, ...)
"""


def toc_text(pages: list[dict] | None = None) -> str:
    """The Jupyter Book table of contents that follows book/pages.yml: one part per run of pages
    with the same ``part`` caption."""
    parts: list[dict] = []
    for p in load_pages() if pages is None else pages:
        if not parts or parts[-1]["caption"] != p["part"]:
            parts.append({"caption": p["part"], "chapters": []})
        parts[-1]["chapters"].append({"file": f"generated/{p['output']}"})
    return TOC_HEADER + yaml.safe_dump({"parts": parts}, sort_keys=False, allow_unicode=True)


def write_toc() -> Path:
    path = ROOT / "_toc.yml"
    text = toc_text()
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path


def kernel_name() -> str:
    from jupyter_client.kernelspec import KernelSpecManager
    return "uavdc" if "uavdc" in KernelSpecManager().find_kernel_specs() else "python3"


def execute(profile: str, only: list[str] | None = None, out_dir: Path = GENERATED,
            extra: dict | None = None, workers: int | None = None) -> list[dict]:
    """Run each page's notebook with papermill; returns one log record per page, in book order.

    Pages run ``workers`` at a time (default: the training pool's count), each in its own kernel:
    no page reads another's results except the claims page, which runs after all the others."""
    from concurrent.futures import ThreadPoolExecutor

    from uavdc_core.pipeline.experiments import default_workers

    out_dir.mkdir(parents=True, exist_ok=True)
    # The pages' kernels draw no progress bars (a static page would show them as stderr noise) and
    # do not warn that ipywidgets is missing (tqdm's notebook bars need it); every other warning
    # and everything else a page writes to stderr stays visible in the book.
    os.environ["TQDM_DISABLE"] = "1"
    os.environ["PYTHONWARNINGS"] = ",".join(filter(None, [os.environ.get("PYTHONWARNINGS"), "ignore:IProgress not found"]))
    pages = [p for p in load_pages() if "notebook" in p and (not only or p["output"] in only)]
    readers = [p for p in pages if p["output"] == CLAIMS_PAGE]
    with ThreadPoolExecutor(max_workers=workers or default_workers()) as pool:
        log = list(pool.map(lambda page: _execute_page(page, profile, out_dir, extra),
                            [p for p in pages if p not in readers]))
    return log + [_execute_page(page, profile, out_dir, extra) for page in readers]


def _execute_page(page: dict, profile: str, out_dir: Path, extra: dict | None) -> dict:
    import papermill as pm

    params = {"profile": profile, **page["parameters"], **(extra or {})}
    out = out_dir / f"{page['output']}.ipynb"
    print(f"[book] {page['output']}: {page['notebook']} {params}", flush=True)
    t0 = time.perf_counter()
    pm.execute_notebook(str(ROOT / page["notebook"]), str(out), parameters=params,
                        kernel_name=kernel_name(), cwd=str(ROOT), progress_bar=False)
    wall = time.perf_counter() - t0
    finish_page(out, page.get("title"))
    print(f"[book] {page['output']}: {wall:.1f} s", flush=True)
    return {"page": page["output"], "notebook": page["notebook"], "parameters": params,
            "wall_s": round(wall, 2)}


def finish_page(notebook: Path, title: str | None = None) -> None:
    """One pass over an executed notebook: tag the cell papermill injected (the page's parameters)
    ``remove-cell`` (the banner says how the page was built, the parameters are on the
    reproducibility page) and, with ``title``, replace its first Markdown heading (its page title)."""
    import nbformat

    nb = nbformat.read(notebook, as_version=4)
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "injected-parameters" in tags and "remove-cell" not in tags:
            cell.metadata["tags"] = [*tags, "remove-cell"]
    for cell in nb.cells if title else []:
        if cell.cell_type == "markdown" and cell.source.lstrip().startswith("# "):
            cell.source = f"# {title}\n{cell.source.lstrip().partition(chr(10))[2]}"
            break
    nbformat.write(nb, notebook)


def write_verdicts(profile: str, out_dir: Path = GENERATED) -> Path:
    """The verdicts that open the intro (``book/intro.md`` includes this file): the claims page's
    rows of this build, with badges and links, or a note that the claims page has not run."""
    from uavdc_core.report.claims import claims_markdown, verdict_badge
    from uavdc_core.report.pages import doc_link
    from uavdc_core.report.results import load_results

    r = load_results(CLAIMS_PAGE, profile)
    path = out_dir / "verdicts.md"
    out_dir.mkdir(parents=True, exist_ok=True)
    if not r:
        path.write_text(":::{admonition} No verdicts in this build\n:class: warning\nThe claims page "
                        f"({doc_link('09_claims')}) has not run at profile **{profile}** in this build.\n:::\n")
        return path
    claims = [row for row in r["rows"] if row["verdict"] != "measured"]
    counts = {v: n for v, n in r["counts"].items() if v != "measured"}
    smoke = r["profile"] == "smoke"
    lines = [f":::{{admonition}} The verdicts of this build — {r['profile']} profile",
             f":class: {'warning' if smoke else 'note'}",
             f"Built at profile **{r['profile']}** from the results of commit `{(r.get('commit') or 'unknown')[:7]}` "
             f"(CPU family {r.get('cpu_family', 'unknown')}, decision transformers in {r.get('dt_precision', 'unknown')}): "
             + ", ".join(f"{verdict_badge(v)} {n}" for v, n in counts.items()) + ". "
             f"How each verdict is decided, and the rows that put them in context, are on {doc_link('09_claims', 'the claims page')}.",
             *(["", "**Smoke profile:** toy budgets that only check that the book builds. These verdicts mean nothing "
                    "about the methods."] if smoke else []),
             ":::", "",
             claims_markdown(claims, caption="The paper's claims and what this build found, each linked to the "
                                             "chapter that measures it.", name="intro-verdicts")]
    path.write_text("\n".join(lines) + "\n")
    return path


def _version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def _machine() -> dict:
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


def _precision(profile: str) -> dict:
    """The CPU family and the DT precision this build ran with (what its results files record)."""
    from uavdc_core import provenance
    from uavdc_core.profiles import load_profile
    sections = load_profile(profile).to_dict()["sections"]
    return provenance.describe((sections.get("dt") or {}).get("precision", "fp32"))


def write_reproducibility(log: list[dict], profile: str, out_dir: Path = GENERATED,
                          built: int | None = None, reused: int | None = None, train_s: float | None = None) -> Path:
    """The generated page that says how this book was built."""
    old = {}
    old_path = out_dir / "build_log.json"
    if old_path.is_file():
        old = {r["page"]: r for r in json.loads(old_path.read_text()).get("pages", [])}
    old.update({r["page"]: r for r in log})
    records = [old[p["output"]] for p in load_pages() if p["output"] in old]
    from uavdc_core import provenance
    commit = provenance.commit(short=True) or "unknown"  # the results files' commit, from one place
    machine = _machine()
    origin = _precision(profile)
    machine.update(origin)
    old_path.write_text(json.dumps({"profile": profile, "commit": commit, "machine": machine,
                                    "cache": {"built": built, "reused": reused}, "train_s": train_s,
                                    "pages": records}, indent=1))
    cache_line = ("" if built is None else
                  f" This build computed {built} new cache entries (trained models, datasets, evaluations) "
                  f"on top of the {reused} entries that earlier builds had left in it (an entry is used only if "
                  f"its configuration and code are those of this build).")
    from uavdc_core.report.pages import TITLES
    from uavdc_core.report.results import load_results

    lines = ["# Reproducibility", "",
             f":::{{admonition}} How this book was built — {profile} profile",
             f":class: {'warning' if profile == 'smoke' else 'note'}",
             f"Built at profile **{profile}** from commit `{commit}` on a CPU of family **{origin['cpu_family']}**, "
             f"the decision transformers in **{origin['dt_precision']}**. Every page below ran at that profile; "
             "the commit that wrote each page's results file is in its row. The same commit gives the same numbers "
             "on a CPU of the same family: kernels of other instruction sets round differently, even in fp32.",
             ":::", "",
             "This page is written by the build itself (`scripts/build_book.py`). It records the profile "
             "each page ran at, its parameters and wall time, the package versions and the machine.", "",
             f"Commit: `{commit}`. Total execution time of the pages below: "
             f"{sum(r['wall_s'] for r in records):.0f} s, summed over pages that run side by side, the claims page "
             f"last (expensive steps are cached; a rebuild reuses them).{cache_line}",
             "" if train_s is None else
             f"Before executing the pages, the build trained and evaluated every job the pages ask for in one "
             f"pool of worker processes: {train_s:.0f} s. The page times below are then mostly reading the cache.", "",
             "## Pages", "", "| page | profile | parameters | wall time (s) | results file written at commit |",
             "|:--|:--|:--|--:|:--|"]
    for r in records:
        params = ", ".join(f"`{k}={v}`" for k, v in r["parameters"].items() if k != "profile")
        res = load_results(r["page"], r["parameters"].get("profile", profile)) or {}
        written = f"`{res['commit'][:7]}`" if res.get("commit") else "–"
        link = f"{{doc}}`{TITLES.get(r['page'], r['page'])} <{r['page']}>`"
        lines.append(f"| {link} | `{r['parameters'].get('profile')}` | {params or '–'} | {r['wall_s']:.1f} | {written} |")
    lines += ["", "## Packages", "", "| package | version |", "|:--|:--|"]
    lines += [f"| {p} | {_version(p)} |" for p in KEY_PACKAGES]
    lines += ["", "## Machine", "", "| property | value |", "|:--|:--|"]
    lines += [f"| {k.replace('_', ' ')} | {v} |" for k, v in machine.items()]
    lines += ["", "## Rebuild", "", "```", f"make book PROFILE={profile}", "```", "",
              "Re-execute one page with other parameters, e.g.:", "", "```",
              ".venv/bin/papermill notebooks/07_lora_rank.ipynb out.ipynb -p profile smoke -y \"ranks: [0, 16]\"",
              "```"]
    path = out_dir / "reproducibility.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def build_html() -> None:
    jb = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jb) if jb.exists() else "jupyter-book", "build", str(ROOT), "--builder", "html"]
    subprocess.run(cmd, cwd=ROOT, check=True)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", default="cpu", help="smoke, cpu, paper, or a path to a profile YAML")
    ap.add_argument("--only", nargs="*", help="execute only these pages (by output name)")
    ap.add_argument("--no-html", action="store_true", help="execute the pages but do not render")
    args = ap.parse_args(argv)
    from uavdc_core.cache import entry_names
    from uavdc_core.profiles import load_profile
    load_profile(args.profile)  # an unknown profile fails here, before any work
    os.environ.setdefault("UAVDC_RESULTS", str(ROOT / "results"))
    t0 = time.perf_counter()
    before = entry_names()
    train_s = None
    if not args.only:
        # Every job of every page in one pool, heaviest first: no core waits at the end of a page.
        from uavdc_core.pipeline import experiments, studies
        print("[book] training every job of the book (uavdc_core.pipeline.studies.book_work)", flush=True)
        experiments.prefetch(studies.book_work(args.profile))
        train_s = round(time.perf_counter() - t0, 1)
        print(f"[book] training: {train_s} s", flush=True)
    log = execute(args.profile, args.only)
    after = entry_names()
    write_reproducibility(log, args.profile, built=len(after - before), reused=len(after & before),
                          train_s=train_s)
    write_verdicts(args.profile)
    write_toc()
    if not args.no_html:
        build_html()
    print(f"[book] done in {time.perf_counter() - t0:.0f} s: {ROOT / '_build' / 'html' / 'index.html'}")


if __name__ == "__main__":
    main()

"""Build the book: execute every page of book/pages.yml with papermill, then render with Jupyter Book.

    python scripts/build_book.py --profile cpu          # what `make book` runs
    python scripts/build_book.py --profile smoke --only 01_system_model --no-html

Executed notebooks go to generated/ (git-ignored), with generated/build_log.json and the
generated reproducibility page (profile, packages, machine, wall time of every page).
Expensive steps inside the notebooks are cached (uavdc_core.cache), so a second build reuses them.
What the build writes besides the executed pages is in uavdc_core.report.book (the table of
contents, the landing page filled from book/intro.md, the verdicts) and uavdc_core.report.reproducibility.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from uavdc_core.report import book, forest
from uavdc_core.report.reproducibility import BuildStats, write_reproducibility

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
PAGES = ROOT / "book" / "pages.yml"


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
    pages = [p for p in book.load_pages(PAGES) if "notebook" in p and (not only or p["output"] in only)]
    readers = [p for p in pages if p["output"] == book.CLAIMS_PAGE]
    with ThreadPoolExecutor(max_workers=workers or default_workers()) as pool:
        log = list(pool.map(lambda page: _execute_page(page, profile, out_dir, extra),
                            [p for p in pages if p not in readers]))
    return log + [_execute_page(page, profile, out_dir, extra) for page in readers]


def _execute_page(page: dict, profile: str, out_dir: Path, extra: dict | None) -> dict:
    """Run one page's notebook into ``out_dir`` and finish it (:func:`uavdc_core.report.book.finish_page`)."""
    import papermill as pm

    params = {"profile": profile, **page["parameters"], **(extra or {})}
    out = out_dir / f"{page['output']}.ipynb"
    print(f"[book] {page['output']}: {page['notebook']} {params}", flush=True)
    t0 = time.perf_counter()
    pm.execute_notebook(str(ROOT / page["notebook"]), str(out), parameters=params,
                        kernel_name=kernel_name(), cwd=str(ROOT), progress_bar=False)
    wall = time.perf_counter() - t0
    book.finish_page(out, page.get("title"))
    print(f"[book] {page['output']}: {wall:.1f} s", flush=True)
    return {"page": page["output"], "notebook": page["notebook"], "parameters": params,
            "wall_s": round(wall, 2)}


def build_html() -> None:
    jb = Path(sys.executable).with_name("jupyter-book")
    cmd = [str(jb) if jb.exists() else "jupyter-book", "build", str(ROOT), "--builder", "html"]
    subprocess.run(cmd, cwd=ROOT, check=True)


def train_all(profile: str) -> float:
    """Every job of every page in one pool, heaviest first, so that no core waits at the end of a
    page; returns its wall time."""
    from uavdc_core.pipeline import experiments, studies

    t0 = time.perf_counter()
    print("[book] training every job of the book (uavdc_core.pipeline.studies.book_work)", flush=True)
    experiments.prefetch(studies.book_work(profile))
    train_s = round(time.perf_counter() - t0, 1)
    print(f"[book] training: {train_s} s", flush=True)
    return train_s


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", default="cpu", help="smoke, cpu, paper, or a path to a profile YAML")
    ap.add_argument("--only", nargs="*", help="execute only these pages (by output name)")
    ap.add_argument("--no-html", action="store_true", help="execute the pages but do not render")
    args = ap.parse_args(argv)
    from uavdc_core.cache import entry_names
    from uavdc_core.pipeline.experiments import default_workers
    from uavdc_core.profiles import load_profile
    load_profile(args.profile)  # an unknown profile fails here, before any work
    os.environ.setdefault("UAVDC_RESULTS", str(ROOT / "results"))
    t0 = time.perf_counter()
    before = entry_names()
    train_s = None if args.only else train_all(args.profile)
    t_pages = time.perf_counter()
    log = execute(args.profile, args.only)
    pages_s = round(time.perf_counter() - t_pages, 1)
    after = entry_names()
    pages = book.load_pages(PAGES)
    stats = BuildStats(built=len(after - before), reused=len(after & before), train_s=train_s, pages_s=pages_s,
                       workers=default_workers())
    write_reproducibility(log, args.profile, pages, ROOT, GENERATED, stats)
    book.write_verdicts(args.profile, GENERATED)
    forest.write_forest(args.profile, GENERATED)
    book.write_intro(ROOT, args.profile, pages, GENERATED, default_workers())
    book.write_page_verdicts(args.profile, pages, GENERATED)
    book.write_toc(ROOT, pages)
    if not args.no_html:
        build_html()
    print(f"[book] done in {time.perf_counter() - t0:.0f} s: {ROOT / '_build' / 'html' / 'index.html'}")


if __name__ == "__main__":
    main()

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


EARLY_PAGES_AFTER_S = 600.0
"""When the studies' jobs still need more than this (wall seconds at the build's workers, by the
plan; ``$UAVDC_EARLY_PAGES_AFTER_S`` replaces it), the main comparison's pages are executed and
rendered first, so that a reader can open them while the studies train."""


def early_pages_after_s() -> float:
    return float(os.environ.get("UAVDC_EARLY_PAGES_AFTER_S", EARLY_PAGES_AFTER_S))


def train_all(profile: str, work_of=None, what: str = "every job of the book") -> float:
    """The jobs of ``work_of(profile)`` (default: every page's, ``studies.book_work``) in one pool,
    heaviest first, so that no core waits at the end of a page; returns its wall time."""
    from uavdc_core.pipeline import experiments, studies

    work_of = work_of or studies.book_work
    t0 = time.perf_counter()
    print(f"[book] training {what} (uavdc_core.pipeline.studies.{work_of.__name__})", flush=True)
    experiments.prefetch(work_of(profile))
    train_s = round(time.perf_counter() - t0, 1)
    print(f"[book] training: {train_s} s", flush=True)
    return train_s


def in_background(fn, *args):
    """Start ``fn(*args)`` in a daemon thread; the returned function waits for it and returns its value
    or raises its exception. Daemon, so that an interrupted build does not wait for the pool to drain
    (its worker processes get the terminal's interrupt themselves)."""
    import threading
    out: dict = {}

    def target() -> None:
        try:
            out["value"] = fn(*args)
        except BaseException as e:  # re-raised in the caller's thread
            out["error"] = e

    thread = threading.Thread(target=target, name=getattr(fn, "__name__", "background"), daemon=True)
    thread.start()

    def wait():
        thread.join()
        if "error" in out:
            raise out["error"]
        return out["value"]
    return wait


def studies_wall_s(profile: str, workers: int) -> float:
    """The plan's wall time of what the whole book still has to train (the main comparison's jobs
    being done, the studies')."""
    from uavdc_core.pipeline import jobgraph, studies
    return jobgraph.wall_estimate(jobgraph.run_order(jobgraph.graph(studies.book_work(profile)), None), workers)


def main_pages(pages: list[dict]) -> list[str]:
    """The pages of the main comparison: every executed page that shows no study, but the claims page."""
    from uavdc_core.report.pages import page_study
    return [p for p in book.executed_pages(pages) if page_study(p) is None and p != book.CLAIMS_PAGE]


def render(profile: str, log: list[dict], pages: list[dict], stats, html: bool,
           shown: list[dict] | None = None, early: str | None = None) -> None:
    """Everything the build writes besides the executed pages, then the HTML of the ``shown`` pages
    (default: all ``pages``, book/pages.yml's); ``early``: what still trains, for the landing page's
    banner of an early render."""
    write_reproducibility(log, profile, pages, ROOT, GENERATED, stats)
    book.write_verdicts(profile, GENERATED)
    forest.write_forest(profile, GENERATED)
    book.write_intro(ROOT, profile, pages, GENERATED, stats.workers, early=early)
    book.write_page_verdicts(profile, pages, GENERATED)
    book.write_toc(ROOT, shown or pages)
    if html:
        build_html()


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", default="cpu", help="smoke, cpu, full, paper, or a path to a profile YAML")
    ap.add_argument("--only", nargs="*", help="execute only these pages (by output name)")
    ap.add_argument("--no-html", action="store_true", help="execute the pages but do not render")
    args = ap.parse_args(argv)
    from uavdc_core.cache import entry_names
    from uavdc_core.pipeline.experiments import default_workers
    from uavdc_core.pipeline.jobgraph import duration_words
    from uavdc_core.profiles import load_profile
    load_profile(args.profile)  # an unknown profile fails here, before any work
    os.environ.setdefault("UAVDC_RESULTS", str(ROOT / "results"))
    t0 = time.perf_counter()
    before = entry_names()
    pages = book.load_pages(PAGES)
    workers = default_workers()
    train_s, first, log, early_s = None, [], [], 0.0
    if not args.only:
        from uavdc_core.pipeline import studies
        train_s = train_all(args.profile, studies.main_work, "the main comparison's jobs first")
        left = studies_wall_s(args.profile, workers)
        if left > early_pages_after_s():
            # The studies train while the main comparison's pages execute and render: those pages only
            # read the cache, and waiting for them would leave the pool's cores idle for their minutes.
            studies_done = in_background(train_all, args.profile)
            first = main_pages(pages)
            t_pages = time.perf_counter()
            log = execute(args.profile, first, workers=1)  # one kernel beside the pool's workers
            early_s = time.perf_counter() - t_pages  # the pages' share of the wall time: their execution, not the render
            left = max(left - early_s, 0.0)  # the studies trained meanwhile
            shown = [p for p in pages if "notebook" not in p or p["output"] in first]
            studies_first = next(p["output"] for p in pages if "notebook" in p and p["output"] not in first)
            n = book.chapter_numbers(pages)  # plain numbers: links to pages not built yet would not resolve
            early = (f"the studies and the claims (chapters {n[studies_first]}–{n[book.CLAIMS_PAGE]} of the whole "
                     f"book) are not in it yet: they train for about {duration_words(left)} more")
            render(args.profile, log, pages, BuildStats(
                built=len(entry_names() - before), reused=len(entry_names() & before), train_s=train_s,
                pages_s=round(early_s, 1), workers=workers), not args.no_html, shown, early)
            print(f"[book] the main comparison's pages ({', '.join(first)}) are ready"
                  + ("" if args.no_html else f" at {ROOT / '_build' / 'html' / 'index.html'}")
                  + f"; the studies train for about {duration_words(left)} more", flush=True)
            train_s += studies_done()
        else:
            train_s += train_all(args.profile)
    t_pages = time.perf_counter()
    rest = [p for p in (args.only or book.executed_pages(pages)) if p not in first]
    order = book.executed_pages(pages)
    log = sorted(log + (execute(args.profile, rest) if rest else []), key=lambda r: order.index(r["page"]))
    pages_s = round(early_s + time.perf_counter() - t_pages, 1)
    after = entry_names()
    stats = BuildStats(built=len(after - before), reused=len(after & before), train_s=train_s, pages_s=pages_s,
                       workers=workers)
    render(args.profile, log, pages, stats, not args.no_html)
    print(f"[book] done in {time.perf_counter() - t0:.0f} s: {ROOT / '_build' / 'html' / 'index.html'}")


if __name__ == "__main__":
    main()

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


def _landing_facts(r: dict, profile: str, out_dir: Path) -> list[str]:
    """The 30-second read of a build: the machine (from the build log), the CPU family and precision
    (from the results files), seeds, episodes and backbone (from the profile the results record)."""
    from uavdc_core.pipeline.studies import study_config
    from uavdc_core.profiles import load_profile
    from uavdc_core.report.pages import backbone_words

    log = out_dir / "build_log.json"
    machine = json.loads(log.read_text()).get("machine", {}) if log.is_file() else {}
    cores = machine.get("cpu_count")
    gpu = machine.get("gpu") or "none"
    prof = load_profile(profile)
    ev = prof.evaluation
    seeds = list(ev.train_seeds)
    study_seeds = list(study_config(prof).seeds)
    return [f"**Machine:** {f'{cores} CPU cores' if cores else 'CPU cores unknown'} of family "
            f"**{r.get('cpu_family', 'unknown')}** ({r.get('machine', 'unknown architecture')}), GPU: {gpu}.",
            f"**Seeds and episodes:** the main comparison trains {len(seeds)} seed{'s' * (len(seeds) > 1)} "
            f"({', '.join(map(str, seeds))}) of every learned method, the studies {len(study_seeds)} "
            f"({', '.join(map(str, study_seeds))}); every model is scored on {ev.episodes} fixed evaluation episodes.",
            f"**Backbone:** {backbone_words(prof)}."]


def _ceiling_finding(rows: list[dict]) -> list[str]:
    """The book's one finding about the paper itself, from the claims page's ceiling audit: the
    paper's efficiencies above the ceiling of its own Table I, with the unit reading it rests on."""
    from uavdc_core.report.pages import doc_link
    from uavdc_core.sim.config import SystemConfig

    above = [row for row in rows if row.get("above_ceiling") == "every episode"]
    if not above:
        return []
    bits = SystemConfig().data_unit_bits
    which = "; ".join(f"{row['claim'].removeprefix('Ceiling audit: ')}: {row['paper']}, {row['ours']}" for row in above)
    return ["", f"**A finding about the paper itself.** {len(above)} of the efficiencies the paper reports "
                f"{'lies' if len(above) == 1 else 'lie'} above the "
                f"efficiency ceiling of its own Table I system on every evaluation episode of this build ({which}): no "
                f"flight of the system its text describes can reach {'it' if len(above) == 1 else 'them'}. The ceiling counts data in the paper's own "
                "unit, the MB of its $D_{\\max}$ and of its MB/J, so it holds whatever a MB is in bits; this book "
                f"reads 1 MB as {bits:,.0f} bits (the reading that fits the paper's reported efficiencies), which sets "
                "how fast data can be uploaded, not the ceiling. The derivation is on "
                f"{doc_link('01_system_model', 'the system model page')}, the audit on "
                f"{doc_link('09_claims', 'the claims page')}."]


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
             *[x for fact in _landing_facts(r, profile, out_dir) for x in ("", fact)],
             *_ceiling_finding(r["rows"]),
             *(["", "**Smoke profile:** toy budgets that only check that the book builds. These verdicts mean nothing "
                    "about the methods."] if smoke else []),
             ":::", "",
             claims_markdown(claims, caption="The paper's claims and what this build found, each linked to the "
                                             "chapter that measures it.", name="intro-verdicts")]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_page_verdicts(profile: str, out_dir: Path = GENERATED) -> list[Path]:
    """Each page's own verdict: the claims page's rows for that page, written into the page's cell
    tagged ``verdict`` (``uavdc_core.report.pages.VERDICT_TAG``) once every page has run, so that a
    page and the claims page are one judgement and never disagree."""
    import nbformat

    from uavdc_core.report.claims import claims_markdown
    from uavdc_core.report.pages import VERDICT_TAG, doc_link
    from uavdc_core.report.results import load_results

    r = load_results(CLAIMS_PAGE, profile)
    written = []
    for page in (p["output"] for p in load_pages() if "notebook" in p):
        path = out_dir / f"{page}.ipynb"
        if not path.is_file():
            continue
        nb = nbformat.read(path, as_version=4)
        cells = [c for c in nb.cells if VERDICT_TAG in c.metadata.get("tags", [])]
        if not cells:
            continue
        rows = [row for row in (r or {}).get("rows", []) if row["page"] == page and row["verdict"] != "measured"]
        body = (claims_markdown(rows) + f"\n\nEach verdict is decided as on {doc_link('09_claims', 'the claims page')}."
                if rows else "No claim of the paper is judged on this page." if r else
                f"The claims page has not run at profile **{profile}**: this page has no verdict yet.")
        for cell in cells:
            cell.source = f"::::{{admonition}} This page's verdict — {profile} profile\n:class: tip\n{body}\n::::\n"
        nbformat.write(nb, path)
        written.append(path)
    return written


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


def copy_results(profile: str, out_dir: Path = GENERATED) -> list[Path]:
    """The results files of this build, copied beside the generated pages so that the book links
    them for download."""
    import shutil

    from uavdc_core.report.results import results_dir

    dest = out_dir / "results"
    dest.mkdir(parents=True, exist_ok=True)
    copied = []
    for page in (p["output"] for p in load_pages() if "notebook" in p):
        src = results_dir(profile) / f"{page}.json"
        if src.is_file():
            shutil.copy(src, dest / src.name)
            copied.append(dest / src.name)
    return copied


CITATION = """@article{chen2025llmcrdt,
  title   = {Large Language Model-Empowered Decision Transformer
             for {UAV}-Enabled Data Collection},
  author  = {Chen, Zhixiong and Wang, Jiangzhou and Shin, Hyundong and Nallanathan, Arumugam},
  journal = {arXiv preprint arXiv:2509.13934},
  year    = {2025}
}"""
"""The paper this book re-executes (its arXiv record)."""


def write_reproducibility(log: list[dict], profile: str, out_dir: Path = GENERATED,
                          built: int | None = None, reused: int | None = None, train_s: float | None = None,
                          pages_s: float | None = None, workers: int | None = None) -> Path:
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
    from uavdc_core.report.results import origin as results_origin
    origin = results_origin(profile)  # what the results files of this build record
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

    downloads = {p.stem: p for p in copy_results(profile, out_dir)}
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
             f"Commit: `{commit}`. The pages' wall times below add up to {sum(r['wall_s'] for r in records):.0f} s of "
             "kernel time" + ("" if pages_s is None else
                              f"; they ran {workers or 'several'} at a time, the claims page last, so executing them took "
                              f"{pages_s:.0f} s of wall-clock time")
             + f" (expensive steps are cached; a rebuild reuses them).{cache_line}",
             "" if train_s is None else
             f"Before executing the pages, the build trained and evaluated every job the pages ask for in one "
             f"pool of worker processes: {train_s:.0f} s. The page times below are then mostly reading the cache.", "",
             "## Pages", "", "| page | profile | parameters | wall time (s) | results file written at commit | results file |",
             "|:--|:--|:--|--:|:--|:--|"]
    for r in records:
        params = ", ".join(f"`{k}={v}`" for k, v in r["parameters"].items() if k != "profile")
        res = load_results(r["page"], r["parameters"].get("profile", profile)) or {}
        written = f"`{res['commit'][:7]}`" if res.get("commit") else "–"
        link = f"{{doc}}`{TITLES.get(r['page'], r['page'])} <{r['page']}>`"
        get = (f"{{download}}`{r['page']}.json <results/{r['page']}.json>`" if r["page"] in downloads else "–")
        lines.append(f"| {link} | `{r['parameters'].get('profile')}` | {params or '–'} | {r['wall_s']:.1f} | {written} | {get} |")
    lines += ["", "## Packages", "", "| package | version |", "|:--|:--|"]
    lines += [f"| {p} | {_version(p)} |" for p in KEY_PACKAGES]
    lines += ["", "## Machine", "", "| property | value |", "|:--|:--|"]
    lines += [f"| {k.replace('_', ' ')} | {({True: 'yes', False: 'no'}.get(v, v) if isinstance(v, bool) else v)} |"
              for k, v in machine.items()]
    lines += ["", "## Install and rebuild", "",
              "On Linux with Python 3 and `make`: clone the repository at the commit above, then", "", "```",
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
              "first cells with a message that names the parameter.", "",
              "| notebook (`notebooks/`) | parameter | default | what it is |", "|:--|:--|:--|:--|"]
    for nb in dict.fromkeys(p["notebook"] for p in load_pages() if "notebook" in p):
        for name, default, what in notebook_parameters(ROOT / nb):
            lines.append(f"| `{Path(nb).stem}` | `{name}` | `{default}` | {what or '–'} |")
    lines += ["", "## How to cite", "", "The paper:", "", "```bibtex", CITATION, "```", "",
              f"This book: the repository at commit `{commit}`, built at profile `{profile}` (this page).", ""]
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
    from uavdc_core.pipeline.experiments import default_workers
    t_pages = time.perf_counter()
    log = execute(args.profile, args.only)
    pages_s = round(time.perf_counter() - t_pages, 1)
    after = entry_names()
    write_reproducibility(log, args.profile, built=len(after - before), reused=len(after & before),
                          train_s=train_s, pages_s=pages_s, workers=default_workers())
    write_verdicts(args.profile)
    write_page_verdicts(args.profile)
    write_toc()
    if not args.no_html:
        build_html()
    print(f"[book] done in {time.perf_counter() - t0:.0f} s: {ROOT / '_build' / 'html' / 'index.html'}")


if __name__ == "__main__":
    main()

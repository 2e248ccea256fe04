"""The book as a whole: its list of pages (``book/pages.yml``) and table of contents, the finishing
touches on an executed page, and the verdicts the build writes once every page has run (the
landing page's verdicts and each page's own verdict cell, both from the claims page's rows).

Every function takes the book's folders as arguments: the build (``scripts/build_book.py``) may
run from a copy of the book's sources, with this package installed elsewhere.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # writes pages from results; editing it retrains nothing (see cache.code_version)

from pathlib import Path

import yaml

__all__ = ["CLAIMS_PAGE", "TOC_HEADER", "load_pages", "executed_pages", "toc_text", "write_toc", "finish_page",
           "landing_facts", "ceiling_rows", "ceiling_finding", "write_verdicts", "page_verdict",
           "write_page_verdicts"]

CLAIMS_PAGE = "09_claims"
"""The page that reads every other page's results: the build runs it last."""

TOC_HEADER = """# Written by scripts/build_book.py from book/pages.yml (edit that file, not this one).
format: jb-book
root: book/intro
defaults:
  numbered: true   # chapters, figures and tables are numbered in the book's own sequence (3.2, ...)
"""


def load_pages(path: Path) -> list[dict]:
    """book/pages.yml: every page of the book in order (those with a ``notebook`` are executed)."""
    pages = yaml.safe_load(Path(path).read_text())
    for p in pages:
        p.setdefault("parameters", {})
        for field in ("output", "part"):
            if not p.get(field):
                raise ValueError(f"book/pages.yml: every page needs '{field}', got {p!r}")
    return pages


def executed_pages(pages: list[dict]) -> list[str]:
    """The output names of the pages that have a notebook, in book order."""
    return [p["output"] for p in pages if "notebook" in p]


def toc_text(pages: list[dict]) -> str:
    """The Jupyter Book table of contents that follows book/pages.yml: one part per run of pages
    with the same ``part`` caption."""
    parts: list[dict] = []
    for p in pages:
        if not parts or parts[-1]["caption"] != p["part"]:
            parts.append({"caption": p["part"], "chapters": []})
        parts[-1]["chapters"].append({"file": f"generated/{p['output']}"})
    return TOC_HEADER + yaml.safe_dump({"parts": parts}, sort_keys=False, allow_unicode=True)


def write_toc(root: Path, pages: list[dict]) -> Path:
    """``root``/_toc.yml from ``pages``, rewritten only when its text changes."""
    path = Path(root) / "_toc.yml"
    text = toc_text(pages)
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path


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


def landing_facts(r: dict, profile: str, out_dir: Path) -> list[str]:
    """The 30-second read of a build: the machine (from the build log in ``out_dir``), the CPU
    family and precision (from the claims page's results ``r``), seeds, episodes and backbone (from
    the profile the results record)."""
    import json

    from ..pipeline.studies import study_config
    from ..profiles import load_profile
    from .pages import backbone_words

    log = Path(out_dir) / "build_log.json"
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


def ceiling_rows(rows: list[dict]) -> list[tuple[str, dict]]:
    """The claims page's ceiling-audit rows (:attr:`~.verdicts.ClaimRow.ceiling_audit`), each as
    (what it audits, the row)."""
    from .verdicts import ClaimRow
    audits = [ClaimRow.from_dict(row) for row in rows]
    return [(row.audited, row.to_dict()) for row in audits if row.ceiling_audit]


def ceiling_finding(rows: list[dict]) -> list[str]:
    """The book's one finding about the paper itself, from the claims page's ceiling audit: the
    paper's efficiencies above the ceiling of its own Table I, with the unit reading it rests on."""
    from ..sim.config import SystemConfig
    from .pages import doc_link

    above = [(what, row) for what, row in ceiling_rows(rows) if row.get("above_ceiling") == "every episode"]
    if not above:
        return []
    bits = SystemConfig().data_unit_bits
    which = "; ".join(f"{what}: {row['paper']}, {row['ours']}" for what, row in above)
    one = len(above) == 1
    return ["", f"**A finding about the paper itself.** {len(above)} of the efficiencies the paper reports "
                f"{'lies' if one else 'lie'} above the "
                f"efficiency ceiling of its own Table I system on every evaluation episode of this build ({which}): no "
                f"flight of the system its text describes can reach {'it' if one else 'them'}. The ceiling counts data in the paper's own "
                "unit, the MB of its $D_{\\max}$ and of its MB/J, so it holds whatever a MB is in bits; this book "
                f"reads 1 MB as {bits:,.0f} bits (the reading that fits the paper's reported efficiencies), which sets "
                "how fast data can be uploaded, not the ceiling. The derivation is on "
                f"{doc_link('01_system_model', 'the system model page')}, the audit on "
                f"{doc_link('09_claims', 'the claims page')}."]


def _verdicts_admonition(r: dict, profile: str, out_dir: Path) -> list[str]:
    """The admonition that opens the landing page's verdicts: the build's origin and counts, the
    landing facts, the ceiling finding and, at the smoke profile, a warning."""
    from .claims import verdict_badge
    from .pages import doc_link

    counts = {v: n for v, n in r["counts"].items() if v != "measured"}
    smoke = r["profile"] == "smoke"
    return [f":::{{admonition}} The verdicts of this build — {r['profile']} profile",
            f":class: {'warning' if smoke else 'note'}",
            f"Built at profile **{r['profile']}** from the results of commit `{(r.get('commit') or 'unknown')[:7]}` "
            f"(CPU family {r.get('cpu_family', 'unknown')}, decision transformers in {r.get('dt_precision', 'unknown')}): "
            + ", ".join(f"{verdict_badge(v)} {n}" for v, n in counts.items()) + ". "
            f"How each verdict is decided, and the rows that put them in context, are on {doc_link('09_claims', 'the claims page')}.",
            *[x for fact in landing_facts(r, profile, out_dir) for x in ("", fact)],
            *ceiling_finding(r["rows"]),
            *(["", "**Smoke profile:** toy budgets that only check that the book builds. These verdicts mean nothing "
                   "about the methods."] if smoke else []),
            ":::"]


def write_verdicts(profile: str, out_dir: Path) -> Path:
    """The verdicts that open the intro (``book/intro.md`` includes ``out_dir``/verdicts.md): the
    claims page's rows of this build, with badges and links, or a note that the claims page has not run."""
    from .claims import claims_markdown
    from .pages import doc_link
    from .results import load_results

    r = load_results(CLAIMS_PAGE, profile)
    out_dir = Path(out_dir)
    path = out_dir / "verdicts.md"
    out_dir.mkdir(parents=True, exist_ok=True)
    if not r:
        path.write_text(":::{admonition} No verdicts in this build\n:class: warning\nThe claims page "
                        f"({doc_link('09_claims')}) has not run at profile **{profile}** in this build.\n:::\n")
        return path
    claims = [row for row in r["rows"] if row["verdict"] != "measured"]
    lines = [*_verdicts_admonition(r, profile, out_dir), "",
             claims_markdown(claims, caption="The paper's claims and what this build found, each linked to the "
                                             "chapter that measures it.", name="intro-verdicts")]
    path.write_text("\n".join(lines) + "\n")
    return path


def page_verdict(page: str, profile: str, r: dict | None) -> str:
    """The body of ``page``'s verdict cell: the claims page's rows for it (``r``, its results, or
    None when the claims page has not run)."""
    from .claims import claims_markdown
    from .pages import doc_link

    rows = [row for row in (r or {}).get("rows", []) if row["page"] == page and row["verdict"] != "measured"]
    if rows:
        return claims_markdown(rows) + f"\n\nEach verdict is decided as on {doc_link('09_claims', 'the claims page')}."
    if r:
        return "No claim of the paper is judged on this page."
    return f"The claims page has not run at profile **{profile}**: this page has no verdict yet."


def write_page_verdicts(profile: str, pages: list[dict], out_dir: Path) -> list[Path]:
    """Each page's own verdict: the claims page's rows for that page, written into the page's cell
    tagged ``verdict`` (:data:`uavdc_core.report.pages.VERDICT_TAG`) once every page has run, so
    that a page and the claims page are one judgement and never disagree."""
    import nbformat

    from .pages import VERDICT_TAG
    from .results import load_results

    r = load_results(CLAIMS_PAGE, profile)
    written = []
    for page in executed_pages(pages):
        path = Path(out_dir) / f"{page}.ipynb"
        if not path.is_file():
            continue
        nb = nbformat.read(path, as_version=4)
        cells = [c for c in nb.cells if VERDICT_TAG in c.metadata.get("tags", [])]
        if not cells:
            continue
        body = page_verdict(page, profile, r)
        for cell in cells:
            cell.source = f"::::{{admonition}} This page's verdict — {profile} profile\n:class: tip\n{body}\n::::\n"
        nbformat.write(nb, path)
        written.append(path)
    return written

"""The book as a whole: its list of pages (``book/pages.yml``) and table of contents, the finishing
touches on an executed page, and what the build writes once every page has run: the landing page
(``book/intro.md`` filled with this build's profile and results), its verdicts and each page's own
verdict cell, both from the claims page's rows.

Every function takes the book's folders as arguments: the build (``scripts/build_book.py``) may
run from a copy of the book's sources, with this package installed elsewhere.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # writes pages from results; editing it retrains nothing (see cache.code_version)

import re
import os
from pathlib import Path

import yaml

from .found_pages import CLAIMS_PAGE, FOUND_HEADING, FOUND_TAG, height_shapes, page_found, page_remarks  # noqa: F401

__all__ = ["CLAIMS_PAGE", "TOC_HEADER", "load_pages", "executed_pages", "toc_text", "write_toc", "finish_page",
           "landing_facts", "ceiling_finding", "write_verdicts", "page_verdict",
           "write_page_verdicts", "machine_workers", "FOUND_TAG", "FOUND_HEADING", "page_found", "page_remarks", "height_shapes", "INTRO_TEMPLATE", "INTRO_PAGE", "chapter_numbers", "chapter_ref",
           "profile_cost", "pool_words", "intro_facts", "fill_intro", "write_intro"]


INTRO_TEMPLATE = Path("book") / "intro.md"
"""The landing page's text, with ``{{...}}`` placeholders that :func:`write_intro` fills."""
INTRO_PAGE = "intro"
"""The landing page the build writes (``generated/intro.md``), the root of the table of contents."""

TOC_HEADER = """# Written by scripts/build_book.py from book/pages.yml (edit that file, not this one).
format: jb-book
root: generated/intro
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

    from ..pipeline.studies import STUDIES, study_seeds
    from ..profiles import load_profile
    from .pages import STUDY_WORDS, backbone_words

    log = Path(out_dir) / "build_log.json"
    machine = json.loads(log.read_text()).get("machine", {}) if log.is_file() else {}
    cores = machine.get("cpu_count")
    gpu = machine.get("gpu") or "none"
    prof = load_profile(profile)
    ev = prof.evaluation
    seeds = list(ev.train_seeds)
    by_seeds: dict[tuple[int, ...], list[str]] = {}
    for study in STUDIES:
        by_seeds.setdefault(tuple(study_seeds(prof, study)), []).append(STUDY_WORDS[study])
    studies = ("the studies " + "; ".join(f"{len(s)} ({', '.join(map(str, s))})" for s in by_seeds) if len(by_seeds) == 1
               else "the studies: " + "; ".join(f"{', '.join(names)} {len(s)} ({', '.join(map(str, s))})"
                                                for s, names in by_seeds.items()))
    return [f"**Machine:** {f'{cores} CPU cores' if cores else 'CPU cores unknown'} of family "
            f"**{r.get('cpu_family', 'unknown')}** ({r.get('machine', 'unknown architecture')}), GPU: {gpu}.",
            f"**Seeds and episodes:** the main comparison trains {len(seeds)} seed{'s' * (len(seeds) > 1)} "
            f"({', '.join(map(str, seeds))}) of every learned method, {studies}; every model is scored on "
            f"{ev.episodes} fixed evaluation episodes.",
            f"**Backbone:** {backbone_words(prof)}."]


def ceiling_finding(rows: list[dict], context: str = "") -> list[str]:
    """The book's one finding about the paper itself, from the claims page's ceiling audit: the
    paper's efficiencies above the ceiling of its own Table I, in the claims page's closing's two groups
    (:func:`~.found_pages.ceiling_groups_words`, one sentence for both; review 15, B15-10), with the unit
    reading it rests on, said once (review 15, B15-14), and ``context``, the ceilings' values the rows' shares are
    of (the claims results' ``audit_context``; review 18, B18-11)."""
    from .audit import hover_reading_words
    from .found_pages import ceiling_groups_words
    from .pages import doc_link

    groups = ceiling_groups_words(rows, landing=True)
    if not groups:
        return []
    return ["", f"**A finding about the paper itself.** {groups}{f' {context}' if context else ''} The ceiling counts data in the paper's own unit, the MB "
                "of its $D_{\\max}$ and of its MB/J, so it holds whatever a MB is in bits "
                f"({hover_reading_words()}); this book's reading of the MB is a choice: it sets how fast data can be "
                f"uploaded, not the ceiling. The derivation is on {doc_link('01_system_model', 'the system model page')}, the audit on "
                f"{doc_link('09_claims', 'the claims page')}."]


def _verdicts_admonition(r: dict, profile: str, out_dir: Path) -> list[str]:
    """The admonition that opens the landing page's verdicts: the build's origin and counts, the
    landing facts, the claims page's findings across the pages, the ceiling finding and, at the smoke
    profile, a warning."""
    from .claims import verdict_badge
    from .found_pages import learned_words
    from .pages import doc_link
    from .reproducibility import commit_words

    counts = {v: n for v, n in r["counts"].items() if v != "measured"}
    smoke = r["profile"] == "smoke"
    return [f":::{{admonition}} The verdicts of this build — {r['profile']} profile",
            f":class: {'warning' if smoke else 'note'}",
            f"Built at profile **{r['profile']}** on CPU family {r.get('cpu_family', 'unknown')} (decision transformers in "
            f"{r.get('dt_precision', 'unknown')}) from the results of commit {commit_words(r.get('commit'), 7)}: "
            + ", ".join(f"{verdict_badge(v)} {n}" for v, n in counts.items()) + ". "
            f"How each verdict is decided, and the rows that put them in context, are on {doc_link('09_claims', 'the claims page')}.",
            *[x for fact in landing_facts(r, profile, out_dir) for x in ("", fact)],
            *(["", learned] if (learned := learned_words(profile)) else []),   # the claims page's synthesis, as it says it
            *ceiling_finding(r["rows"], r.get("audit_context", "")),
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


def _set_found(nb, body: str | None) -> None:
    """Replace the page's closing section (the cell tagged :data:`FOUND_TAG`) by ``body``, last."""
    import nbformat

    nb.cells = [c for c in nb.cells if FOUND_TAG not in c.metadata.get("tags", [])]
    if body:
        nb.cells.append(nbformat.v4.new_markdown_cell(body, metadata={"tags": [FOUND_TAG]}))


def write_page_verdicts(profile: str, pages: list[dict], out_dir: Path) -> list[Path]:
    """Each page's own verdict: the claims page's rows for that page, written into the page's cell
    tagged ``verdict`` (:data:`uavdc_core.report.pages.VERDICT_TAG`) once every page has run, so
    that a page and the claims page are one judgement and never disagree; and its closing section
    (:func:`page_found`), for a page with claims."""
    import nbformat

    from .forest import forest_rows
    from .pages import VERDICT_TAG, on_its_own_page
    from .results import load_results

    r = load_results(CLAIMS_PAGE, profile)
    judged = any(row["verdict"] != "measured" for row in (r or {}).get("rows", []))
    forest = forest_rows(profile) if judged else []  # read once for every page's closing section
    written = []
    for page in executed_pages(pages):
        path = Path(out_dir) / f"{page}.ipynb"
        if not path.is_file():
            continue
        nb = nbformat.read(path, as_version=4)
        cells = [c for c in nb.cells if VERDICT_TAG in c.metadata.get("tags", [])]
        found = page_found(page, profile, r, forest)
        if not cells and not found:
            continue
        body = on_its_own_page(page_verdict(page, profile, r), page)
        for cell in cells:
            cell.source = f"::::{{admonition}} This page's verdict — {profile} profile\n:class: tip\n{body}\n::::\n"
        _set_found(nb, found and on_its_own_page(found, page))
        nbformat.write(nb, path)
        written.append(path)
    return written


# -- the landing page ------------------------------------------------------------------------------
def chapter_numbers(pages: list[dict]) -> dict[str, int]:
    """Each page's chapter number as Jupyter Book numbers it (``numbered: true`` over every part of
    the toc, the root unnumbered): its position in book/pages.yml."""
    return {p["output"]: i for i, p in enumerate(pages, 1)}


def chapter_ref(pages: list[dict], page: str, last: str | None = None, word: str = "chapter") -> str:
    """"chapter N" (or, with ``last``, "chapters N–M") as links to the pages, numbered from ``pages``;
    an unknown page is a KeyError, never a wrong number. ``word``: "Chapter" to open a sentence."""
    n = chapter_numbers(pages)
    if last is None:
        return f"{{doc}}`{word} {n[page]} </generated/{page}>`"
    return f"{word}s {{doc}}`{n[page]} </generated/{page}>`–{{doc}}`{n[last]} </generated/{last}>`"


def profile_cost(profile: str, workers: int) -> tuple[int, float, float]:
    """The whole book at ``profile``: its jobs (cached or not), and the core-hours and wall seconds
    of the local pool at ``workers`` that those not in this cache still need (the rates of ``uavdc
    jobs plan``)."""
    from ..pipeline.jobgraph import wall_estimate
    from ..pipeline.jobs import book_graph

    nodes = list(book_graph(profile).values())
    return len(nodes), sum(n.seconds for n in nodes) / 3600, wall_estimate(nodes, workers)


def _sac_n_words(r03: dict | None) -> dict[str, str]:
    """SAC-N against the random policy, and its critics' spread, from page 03's results."""
    from .pages import fmt_ci

    if not r03:
        return {"sac_n_vs_random": "Chapter 3 has not run at this build, so it does not compare SAC-N with the random "
                                   "policy here.", "sac_n_critics": "Chapter 3 shows how far its critics disagree."}
    sac, rnd, log = r03["methods"]["sac_n"], r03["reference"]["random"], r03["sac_n_last_log"]
    relation = ("SAC-N below it, the two intervals apart" if sac["high"] < rnd["low"] else
                "SAC-N above it, the two intervals apart" if sac["low"] > rnd["high"] else "the two intervals overlap")
    spread = 100 * log["q/std"] / max(abs(log["q/mean"]), 1e-9)
    agree = "; so little that the minimum over them adds almost no pessimism" if spread < 1 else ""
    return {"sac_n_vs_random": f"At this build SAC-N scores {fmt_ci(sac)} MB/J and the random policy "
                               f"{fmt_ci(rnd)} MB/J: {relation}.",
            "sac_n_critics": f"At the end of its training its critics differ across the ensemble by {spread:.1f} % of "
                             f"their mean Q on the data's actions{agree}."}


def _budget_words(r03: dict | None) -> str:
    from ..pipeline.experiments import LABELS

    checks = (r03 or {}).get("budget_check", {})
    found = [f"{LABELS[m]} {checks[m]['status']}" for m in ("dt", "llm_dt", "llm_crdt") if m in checks]
    return (f"At this build the budget check finds {', '.join(found)}." if found
            else "Chapter 3's budget check says which of them are flat over the second half of their budgets.")


def _study_kinds_words(prof) -> str:
    """Which studies this profile judges and which it shows as demonstrations, in one sentence."""
    from ..pipeline.studies import STUDIES, checked
    from .pages import STUDY_WORDS

    judged = [STUDY_WORDS[s] for s in STUDIES if checked(prof, s)]
    shown = [STUDY_WORDS[s] for s in STUDIES if not checked(prof, s)]
    if not shown:  # page 06's sweep is the one part of a judged study that no claim reads
        return (f"At profile {prof.name} every study is judged; the scheduler comparison's is judged at the main "
                "comparison's system on its models, and its sweep over device counts is shown, not judged.")
    if not judged:
        return f"At profile {prof.name} every study is a demonstration."
    return (f"At profile {prof.name} {_and(judged)} {'are' if len(judged) > 1 else 'is'} judged, and "
            f"{_and(shown)} {'are demonstrations' if len(shown) > 1 else 'is a demonstration'}.")


def _and(words: list[str]) -> str:
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} and {words[-1]}"


def machine_workers() -> int:
    """The pool a plain build on this machine uses (:func:`~uavdc_core.pipeline.jobgraph.default_workers`
    without ``$UAVDC_WORKERS``: one worker per core, at most 4), whatever this build was launched with."""
    return max(1, min(4, os.cpu_count() or 1))


def pool_words(workers: int) -> str:
    """Where the cost estimate's pool comes from (review 6, item 17: "at most 4 workers" read as a limit
    of the machine): a plain build's rule, one worker per core and at most 4, or the pool asked for."""
    if workers == machine_workers():
        return f"a plain build's pool: one worker per core, at most 4; this machine has {os.cpu_count()} cores"
    return "the pool asked for, not a plain build's"


def intro_facts(profile: str, pages: list[dict], workers: int | None = None) -> dict[str, str]:
    """Every number and finding the landing page states, from the profile and the results of this
    build (``{{name}}`` in :data:`INTRO_TEMPLATE`); ``workers``: the pool the cpu book's wall time
    assumes (default :func:`machine_workers`, so that it does not change with how a build was launched)."""
    from ..learn.baselines import BaselineConfig
    from ..learn.crdt import DTConfig
    from ..pipeline.jobgraph import duration_words
    from ..profiles import load_profile
    from .pages import check_episode_words, data_unit_reading
    from .results import load_results

    prof = load_profile(profile)
    dt = {m: prof.section("dt", DTConfig, variant=m) for m in ("dt", "llm_dt", "llm_crdt")}
    crdt, paper = dt["llm_crdt"], load_profile("paper").section("dt", DTConfig, variant="llm_crdt")
    sac_n = prof.section("baselines", BaselineConfig, variant="sac_n")
    workers = machine_workers() if workers is None else workers
    jobs, core_h, wall_s = profile_cost("cpu", workers)
    r03 = load_results("03_offline_comparison", profile)
    return {"profile": prof.name,
            "dt_steps": f"{dt['dt'].steps:,}", "llm_dt_steps": f"{dt['llm_dt'].steps:,}",
            "llm_crdt_steps": f"{crdt.steps:,}", "sac_n_steps": f"{sac_n.steps:,}",
            "cpu_sac_n_steps": f"{load_profile('cpu').section('baselines', BaselineConfig, variant='sac_n').steps:,}",
            "budget_check": _budget_words(r03),
            "check_episodes": check_episode_words(prof),
            "study_kinds": _study_kinds_words(prof),
            "data_unit": data_unit_reading(prof.system),
            "cpu_cost": f"{jobs:,} jobs; those not in this build's cache still need {core_h:,.1f} core-hours, about "
                        f"{duration_words(wall_s)} on {workers} worker{'s' * (workers != 1)} ({pool_words(workers)}), as "
                        "`uavdc jobs plan --profile cpu` plans them",
            "critic_layers": str(crdt.critic_layers), "critic_hidden": str(crdt.critic_hidden),
            "critic_warmup": f"{crdt.critic_warmup:,}", "critic_precision": crdt.critic_precision,
            "precision": crdt.precision, "rho": f"{crdt.rho:g}",
            "target_share": f"{100 * (1 - crdt.rho) ** crdt.steps:.0f}",
            "lam": f"{crdt.lam:g}", "lam_mode": crdt.lam_mode, "paper_lam": f"{paper.lam:g}",
            "ema": f"{crdt.ema:g}", "lr": _number(crdt.lr), "paper_lr": _number(paper.lr),
            **_sac_n_words(r03)}


def _number(x: float) -> str:
    """A setting as its profile writes it: 0.001, 1e-5."""
    return f"{x:g}".replace("e-0", "e-")


_PLACEHOLDER = re.compile(r"\{\{([\w:.]+)\}\}")


def chapter_title(root: Path, pages: list[dict], page: str) -> str:
    """A page's chapter title, "N. Title", as the book's navigation shows it: its number
    (:func:`chapter_numbers`) and its entry's ``title`` in book/pages.yml, or else its notebook's
    first heading."""
    entry = next((p for p in pages if p["output"] == page), None)
    if entry is None:
        raise KeyError(page)
    title = entry.get("title")
    if title is None:
        import json
        cells = json.loads((Path(root) / entry["notebook"]).read_text())["cells"]
        first = "".join(cells[0]["source"]).splitlines()[0]
        title = first.lstrip("#").strip()
    return f"{chapter_numbers(pages)[page]}. {title}"


def fill_intro(template: str, facts: dict[str, str], pages: list[dict], root: Path | None = None) -> str:
    """``template`` with each ``{{name}}`` replaced by ``facts[name]``, ``{{chapter:PAGE}}`` by a
    link "chapter N" (``{{Chapter:PAGE}}`` "Chapter N"), ``{{chapters:FIRST..LAST}}`` by
    "chapters N–M" and ``{{title:PAGE}}`` by the chapter's "N. Title" (:func:`chapter_title`, read
    under ``root``); an unknown name is a KeyError."""
    def one(m: re.Match) -> str:
        key = m.group(1)
        word, _, target = key.partition(":")
        if word == "title":
            return chapter_title(root, pages, target)
        if word.lower() == "chapter":
            return chapter_ref(pages, target, word=word)
        if word.lower() == "chapters":
            first, _, last = target.partition("..")
            return chapter_ref(pages, first, last, word=word[:-1])
        return facts[key]
    return _PLACEHOLDER.sub(one, template)


def write_intro(root: Path, profile: str, pages: list[dict], out_dir: Path, workers: int | None = None,
                early: str | None = None) -> Path:
    """``out_dir``/intro.md: :data:`INTRO_TEMPLATE` filled with this build's facts (:func:`intro_facts`);
    ``early``: what is still training, for a banner under the title while the build renders the main
    comparison's pages before the studies. ``workers`` (this build's pages at a time) is not what the
    cost estimate assumes: that is a plain build's pool on this machine (:func:`machine_workers`)."""
    text = fill_intro((Path(root) / INTRO_TEMPLATE).read_text(), intro_facts(profile, pages), pages, root)
    if early:
        title, _, rest = text.partition("\n")
        text = (f"{title}\n\n```{{warning}}\nAn early render: {early}. The verdicts below read only the pages "
                "that have run; the build renders the whole book again when the studies are done.\n```\n" + rest)
    path = Path(out_dir) / f"{INTRO_PAGE}.md"
    path.write_text(text)
    return path

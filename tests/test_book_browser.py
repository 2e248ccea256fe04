"""The built book as a reader sees it, in a real browser (issue 11): Debian's headless Chromium
loads every page of the smoke book, and a small script in the page reports its visible text, its
figures and anything wider than the content column. Each defect class of issue 32 has its check
here (``defect_class_problems``), each seen to fail on a small page built to break it.

    python tests/test_book_browser.py _build/html cpu     # the same checks on any built book
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from uavdc_core.report.claims_page import AUDIT_HEADERS, CONTEXT_HEADERS
from uavdc_core.report.verdicts import CLAIM_HEADERS, FULL_READING, NO_EFFECT, VERDICTS

ROOT = Path(__file__).resolve().parents[1]
INSTALL = "apt-get install -y chromium   (Debian's package; .ci/run installs it)"
# Raw Python in the text a reader sees: reprs, tracebacks, dicts, internal method keys.
FORBIDDEN = [r"PosixPath", r"Traceback", r"\{'", r"\bllm_crdt\b", r"\bllm_dt\b", r"\bsac_n\b", r"\btd3_bc\b",
             r"\bNone\b", r"\bFalse\b", r"\bTrue\b"]

# Runs in the page once it has loaded; writes what it found into <pre id="__uavdc_check">.
_SCRIPT = r"""
<script>
var __uavdc_done = false;
function __uavdc_go() {
  if (__uavdc_done) return;
  __uavdc_done = true;
  try { check(); } catch (e) {
    var pre = document.createElement('pre'); pre.id = '__uavdc_check';
    pre.textContent = JSON.stringify({error: String(e) + ' ' + e.stack}); document.body.appendChild(pre);
  }
}
// After the load event, or 5 s (of virtual time) after the DOM is parsed if a resource never loads.
window.addEventListener('load', function () { setTimeout(__uavdc_go, 0); });
document.addEventListener('DOMContentLoaded', function () { setTimeout(__uavdc_go, 5000); });
function check() {
  var art = document.querySelector('article.bd-article') || document.querySelector('main') || document.body;
  // a claims row folds its whole reading under its lead (review 17, B17-3): the checks read it open, as a reader would
  art.querySelectorAll('td details').forEach(function (d) { d.open = true; });
  var col = art.getBoundingClientRect();
  var wide = [];
  art.querySelectorAll('*').forEach(function (el) {
    var r = el.getBoundingClientRect();
    if (r.width === 0 || el.closest('details:not([open])') || el.closest('mjx-assistive-mml')) return;
    if (r.right > col.right + 2 || r.left < col.left - 2) {
      var what = el.tagName.toLowerCase() + (el.className && el.className.baseVal === undefined ? '.' + el.className : '');
      wide.push(what + ' (' + Math.round(r.width) + ' px in a ' + Math.round(col.width) + ' px column): '
                + (el.innerText || '').slice(0, 60));
    }
  });
  var imgs = Array.prototype.slice.call(art.querySelectorAll('img'));
  var uncaptioned = imgs.filter(function (img) {
    var f = img.closest('figure'); return !(f && f.querySelector('figcaption'));
  }).map(function (img) { return img.getAttribute('src'); });
  var admonitions = Array.prototype.slice.call(art.querySelectorAll('.admonition')).map(function (a) {
    return a.innerText.slice(0, 300); });
  var rows = Array.prototype.slice.call(art.querySelectorAll('tr')).map(function (tr) {
    return Array.prototype.slice.call(tr.cells).map(function (c) { return c.innerText.trim(); }); });
  var links = Array.prototype.slice.call(art.querySelectorAll('a')).map(function (a) {
    return [a.innerText.trim(), a.getAttribute('href') || '']; });
  var loaded = imgs.map(function (img) {
    var r = img.getBoundingClientRect();
    return [img.getAttribute('src') || '', img.complete ? img.naturalWidth : 0, Math.round(r.width), Math.round(r.height)]; });
  var headings = Array.prototype.slice.call(art.querySelectorAll('h1, h2')).map(function (h) { return h.innerText.trim(); });
  var captions = Array.prototype.slice.call(art.querySelectorAll('figcaption, caption')).map(function (c) {
    var n = c.querySelector('.caption-number'), t = c.querySelector('.caption-text');
    return [n ? n.innerText.trim() : '', t ? t.innerText.trim().slice(0, 40) : '']; });
  // each table by itself, each row with the first link in it (a claims row's link to its page)
  var tables = Array.prototype.slice.call(art.querySelectorAll('table')).map(function (t) {
    return Array.prototype.slice.call(t.rows).map(function (tr) {
      var a = tr.querySelector('a');
      return {cells: Array.prototype.slice.call(tr.cells).map(function (c) { return c.innerText.trim(); }),
              href: a ? (a.getAttribute('href') || '') : ''}; }); });
  var figures = Array.prototype.slice.call(art.querySelectorAll('figure')).map(function (f) {
    var c = f.querySelector('figcaption');
    return {srcs: Array.prototype.slice.call(f.querySelectorAll('img')).map(function (i) { return i.getAttribute('src') || ''; }),
            caption: c ? c.innerText.trim() : ''}; });
  // each text node a reader reads as prose or in a table, code, cell outputs and math left out (the minus check)
  var prose = [], walk = document.createTreeWalker(art, NodeFilter.SHOW_TEXT, null);
  while (walk.nextNode()) {
    var p = walk.currentNode.parentElement;
    if (p && !p.closest('pre, code, kbd, samp, script, style, svg, .cell_input, .highlight, .math, mjx-container'))
      prose.push(walk.currentNode.nodeValue);
  }
  var pre = document.createElement('pre'); pre.id = '__uavdc_check';
  pre.textContent = JSON.stringify({text: art.innerText, prose: prose, rows: rows, tables: tables, figures: figures, links: links, loaded: loaded, headings: headings, captions: captions, wide: wide.slice(0, 20), n_wide: wide.length,
                                    images: imgs.length, uncaptioned: uncaptioned, admonitions: admonitions,
                                    column: Math.round(col.width)});
  document.body.appendChild(pre);
}
</script>
"""


def chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def toc_pages(root: Path) -> list[str]:
    toc = yaml.safe_load((root / "_toc.yml").read_text())
    return [toc["root"]] + [c["file"] for part in toc["parts"] for c in part["chapters"]]


def inspect(html: Path, browser: str) -> dict:
    """Load ``html`` in headless Chromium and return what the in-page script found."""
    probe = html.with_name(f"_check_{html.name}")
    text = html.read_text()
    probe.write_text(text.replace("</body>", _SCRIPT + "</body>"))
    try:
        for _ in range(3):  # a headless start now and then dumps the page before its load event
            proc = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                                   "--window-size=1400,1000", "--timeout=10000", "--dump-dom",
                                   probe.as_uri()], capture_output=True, text=True, timeout=120)
            m = re.search(r'<pre id="__uavdc_check">(.*?)</pre>', proc.stdout, re.S)
            if m:
                break
    finally:
        probe.unlink(missing_ok=True)
    assert m, f"{html.name}: the check script did not run\n{proc.stderr[-2000:]}"
    import html as htmllib
    found = json.loads(htmllib.unescape(m.group(1)))
    assert "error" not in found, f"{html.name}: the check script failed: {found.get('error')}"
    return found


# "At Table I's system" says where a number was measured: only true where the build's system is Table I's.
TABLE_I_CLAIM = re.compile(r"\b(?:at|on|in|with|for) Table I['’]s system")
# A figure number of the paper (the book numbers its own figures 8.1, 8.2, ...): it must say "paper".
PAPER_FIGURE = re.compile(r"\bFigs?\. \d+(?!\d)(?!\.\d)")
# A cross-reference Sphinx could not resolve renders as its raw label (or its role, unparsed).
UNRESOLVED = re.compile(r"\b(?:tbl|fig|eq|sec)-p\d\d-[\w-]+|\{(?:numref|doc|ref|eq)\}")
INTRO = "generated/intro"
# A chapter reference in the landing page's prose: "chapter 3", "chapters 4–11".
CHAPTER_REF = re.compile(r"\b[Cc]hapters? (\d+)(?:\s*[–-]\s*(\d+))?")
STUDY_PAGES = ("generated/04_", "generated/05_", "generated/06_", "generated/07_", "generated/08_")


def _snippet(text: str, i: int) -> str:
    return repr(text[max(0, i - 60):i + 60])


def chapter_problems(found: dict, chapters: list[str]) -> list[str]:
    """Every chapter number in the text is a link, to the page of that number in the book's order
    (``chapters``: the toc's numbered pages, in order)."""
    out, linked = [], set()
    for text, href in found.get("links", []):
        m, page = re.fullmatch(r"(?:chapters? )?(\d+)", text), re.search(r"([\w-]+)\.html", href)
        if not (m and page):
            continue
        linked.add(m.group(1))
        want = f"generated/{page.group(1)}"
        if want in chapters and chapters.index(want) + 1 != int(m.group(1)):
            out.append(f"the link {text!r} leads to {want}, which is chapter {chapters.index(want) + 1}")
    for m in CHAPTER_REF.finditer(found["text"]):
        for n in filter(None, m.groups()):
            if n not in linked:
                out.append(f"chapter {n} is named without a link to it (a number typed, not computed): "
                           f"…{_snippet(found['text'], m.start())}…")
    return out


def intro_problems(found: dict, profile: str, results: dict | None) -> list[str]:
    """The landing page's numbers against the build's profile and page 03's ``results``."""
    from uavdc_core import load_profile
    from uavdc_core.learn.crdt import DTConfig

    text, out = found["text"].replace("−", "-"), []
    prof = load_profile(profile)
    steps = [f"{prof.section('dt', DTConfig, variant=m).steps:,}" for m in ("dt", "llm_dt", "llm_crdt")]
    m = re.search(r"DT trains ([\d,]+) steps, LLM-DT ([\d,]+) and LLM-CRDT ([\d,]+)", text)
    if not m:
        out.append("the landing page does not state the DT family's step budgets")
    elif list(m.groups()) != steps:
        out.append(f"the landing page's step budgets {m.groups()} are not the profile's {tuple(steps)}")
    mode = prof.section("dt", DTConfig, variant="llm_crdt").lam_mode
    for m in re.finditer(r"lam_mode:? (\w+)", text):
        if m.group(1) != mode:
            out.append(f"the landing page says lam_mode {m.group(1)}, the profile {mode}")
    m = re.search(r"SAC-N scores (-?[\d.]+) ± [\d.]+ MB/J and the random policy (-?[\d.]+)", text)
    if results and not m:
        out.append("the landing page does not set SAC-N beside the random policy")
    elif results:
        want = (f"{results['methods']['sac_n']['mean']:.3f}", f"{results['reference']['random']['mean']:.3f}")
        if m.groups() != want:
            out.append(f"the landing page's SAC-N and random {m.groups()} are not page 03's {want}")
    if results and "SAC-N stays below the random policy" in text:
        sac, rnd = results["methods"]["sac_n"], results["reference"]["random"]
        if not sac["high"] < rnd["low"]:
            out.append("says SAC-N stays below the random policy where page 03's intervals do not show it")
    return out


FOUND = "What this page found"
FOREST = "forest.svg"


STRAIGHT = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"'})
"""Curly quotes back to straight ones (Sphinx's smartquotes curl them in the rendered text)."""


def findings_problems(found: dict, page: str, claims: dict | None) -> list[str]:
    """Every chapter (each executed page: not the landing page, nor the reproducibility page) ends
    with "What this page found"; on a page with claims (the claims page's results ``claims``) it
    gives each of them with the claims page's verdict."""
    rows = [r for r in (claims or {}).get("rows", []) if f"generated/{r['page']}" == page and r["verdict"] != "measured"]
    heads, text = found.get("headings", []), found["text"]
    chapter = re.fullmatch(r"generated/\d\d_\w+", page) is not None
    if not rows:
        return ([f"the chapter does not end with a '{FOUND}' section (last heading: {heads[-1] if heads else None!r})"]
                if chapter and claims and (not heads or FOUND not in heads[-1]) else [])
    if not heads or FOUND not in heads[-1]:
        return [f"a page with {len(rows)} claim(s) does not end with a '{FOUND}' section (last heading: "
                f"{heads[-1] if heads else None!r})"]
    # Sphinx's smartquotes curl the claims' quotes and apostrophes on the page: compare them straight
    section, out = text[text.rfind(FOUND):].translate(STRAIGHT), []
    said = "|".join(re.escape(v) for v in sorted(VERDICTS, key=len, reverse=True))  # "did not hold: ..." before "did not hold"
    for r in rows:
        m = re.search(re.escape(r["claim"]) + rf"\s*—\s*({said}):", section)
        if not m:
            out.append(f"'{FOUND}' does not give the claim {r['claim']!r} with its verdict")
        elif m.group(1) != r["verdict"]:
            out.append(f"'{FOUND}' says {m.group(1)!r} for {r['claim']!r}, the claims page {r['verdict']!r}")
    return out


def forest_problems(found: dict) -> list[str]:
    """The landing page shows its summary figure, loaded and of non-zero size."""
    shown = [x for x in found.get("loaded", []) if x[0].endswith(FOREST)]
    if not shown:
        return [f"the landing page has no summary figure ({FOREST})"]
    return [f"the summary figure {src} did not load or has no size ({w} px wide loaded, {rw}×{rh} px shown)"
            for src, w, rw, rh in shown if not (w > 0 and rw > 0 and rh > 0)]


def content_problems(found: dict, page: str, table_i: bool) -> list[str]:
    """What a page says against what it measured (issue 23): each check one class of defect a
    program can see in the text a reader gets."""
    text, out = found["text"].replace("’", "'"), []  # the book sets curly apostrophes
    for m in UNRESOLVED.finditer(text):
        out.append(f"an unresolved cross-reference {m.group(0)!r}: …{_snippet(text, m.start())}…")
    if not table_i:
        for m in TABLE_I_CLAIM.finditer(text):
            out.append(f"says {m.group(0)!r} at a profile whose system is not Table I's: …{_snippet(text, m.start())}…")
    own = [(n, t.replace("’", "'")) for n, t in found.get("captions", []) if n]  # the book's own numbers
    for m in PAPER_FIGURE.finditer(text):
        if any(n == m.group(0) and text[m.end():].lstrip().startswith(t) for n, t in own):
            continue  # a caption's own number ("Fig. 1" on the unnumbered landing page)
        if not re.search(r"paper(?:['’]s)? $", text[max(0, m.start() - 9):m.start()], re.I):
            out.append(f"{m.group(0)!r} without 'paper' (the book's own figures are numbered too): "
                       f"…{_snippet(text, m.start())}…")
    rows = found.get("rows", [])
    for row in rows:  # a claims table's row whose verdict badge reads "not tested"
        line = " | ".join(row)
        if "not tested" in row and not (re.search(r"profile \w+", line) and "core-hours" in line):
            out.append(f"a 'not tested' row names no profile and cost that would test it: {line[:160]!r}")
    cells = [c.replace("−", "-") for row in rows for c in row]
    for m in re.finditer(r"by a constant ([+−-][\d,]+)", text):
        if m.group(1).replace("−", "-") not in cells:
            out.append(f"the text's constant {m.group(1)} is in no table cell of the page")
    if page == INTRO:
        for what, pattern in (("the CPU cores", r"\d+ CPU cores"), ("the CPU family", r"CPU (?:cores )?of family \S+"),
                              ("the precision", r"\b(?:fp32|bf16)\b"), ("the seeds", r"\d+ seeds? \("),
                              ("the evaluation episodes", r"\d+ fixed evaluation episodes"),
                              ("the backbone and its depth", r"(?:SmolLM2|GPT-2)[^.]*\blayers\b")):
            if not re.search(pattern, text):
                out.append(f"the landing page does not name {what}")
    if page.startswith(STUDY_PAGES):
        if not any(a.replace("’", "'").startswith("This page's verdict") for a in found["admonitions"]):
            out.append("a study page without its own verdict")
        if "smaller budgets than the main comparison" in text and "run at the main comparison's budgets" in text:
            out.append("says both that the studies run at smaller budgets and at the main comparison's")
    if page == "generated/reproducibility":
        for what in ("How to cite", "environment.lock", "overrides", ".json"):
            if what not in text:
                out.append(f"the reproducibility page does not give {what!r}")
    return out


# -- the defect classes of issue 32, each one check of what the reader sees ---------------------------
CLAIMS_PAGE = "generated/09_claims"
CLAIMS_HEADER = list(CLAIM_HEADERS)
ROW_HEADERS = [CLAIMS_HEADER, list(AUDIT_HEADERS), list(CONTEXT_HEADERS)]
"""The headers of the tables of claims rows: the claims', the ceiling audit's, our context's."""


def table_rows(found: dict, header: list[str]) -> list[dict]:
    """The rows (after the header) of every table of the page whose header row is ``header``, each
    as {column: cell} with ``href``, the first link in the row. For :data:`CLAIMS_HEADER`, every table
    of claims rows (:data:`ROW_HEADERS`), its cells named by the claims table's columns."""
    headers = ROW_HEADERS if header == CLAIMS_HEADER else [header]
    return [dict(zip(header, row["cells"]), href=row["href"]) for table in found.get("tables", [])
            if table and table[0]["cells"] in headers for row in table[1:] if len(row["cells"]) == len(header)]


def linked_page(href: str, page: str) -> str:
    """The page (``generated/<name>``) a link leads to; a link inside the page is to ``page``."""
    m = re.search(r"([\w-]+)\.html", href)
    return f"generated/{m.group(1)}" if m else page


# Words that rule a number out for every flight, not only as a mean over many episodes.
OUT_OF_REACH = re.compile(r"\bany (?:flight|episode)\b|\bno (?:flight|episode)\b[^.]*\breach|\beven once\b|"
                          r"\beven for a single (?:episode|draw)\b|\ba single draw of its data would rarely\b|"
                          r"\bout of reach\b")


def ceiling_audit_problems(found: dict, page: str, claims: dict | None) -> list[str]:
    """Issue 32, class 1 (the ceiling audit overstated): on the landing and the claims page, words
    that put a number of the paper out of reach of any flight name only the rows the claims page's
    results (``claims``) mark above the ceiling for a single episode, each audit row's note says what
    its row's ``above_ceiling`` says, and the landing page's count of such numbers is theirs."""
    from uavdc_core.report.audit import MEAN_OF_EPISODES, SINGLE_EPISODE
    from uavdc_core.report.verdicts import CEILING_PREFIX

    if page not in (INTRO, CLAIMS_PAGE) or not claims:
        return []
    # a ceiling-audit row is one with above_ceiling (ClaimRow.ceiling_audit), '' where nothing is ruled out
    above = {r["claim"].removeprefix(CEILING_PREFIX).translate(STRAIGHT): r["above_ceiling"]
             for r in claims["rows"] if r.get("above_ceiling") is not None}
    out = []
    for row in table_rows(found, CLAIMS_HEADER):
        what, note = row["claim"].translate(STRAIGHT), row["note"].translate(STRAIGHT)
        if not what.startswith(CEILING_PREFIX):
            continue
        what = what.removeprefix(CEILING_PREFIX)
        if what not in above:
            out.append(f"the ceiling-audit row {what!r} is not in the claims page's results")
            continue
        if bool(OUT_OF_REACH.search(note)) != (above[what] == SINGLE_EPISODE):
            out.append(f"the ceiling-audit row {what!r} (above the ceiling for {above[what] or 'nothing'!r}) "
                       f"{'does not say' if above[what] == SINGLE_EPISODE else 'says'} it is out of reach of a "
                       f"single episode: {note[:160]!r}")
        if above[what] == MEAN_OF_EPISODES and "a mean over" not in note:
            out.append(f"the ceiling-audit row {what!r} does not say it rules out only a mean over episodes")
        if not above[what] and not note.startswith("below the expected ceiling"):
            out.append(f"the ceiling-audit row {what!r} is below the expected ceiling, its note does not say so")
    prose = found["text"]
    for cell in sorted({c for row in found.get("rows", []) for c in row if len(c) > 20}, key=len, reverse=True):
        prose = prose.replace(cell, "\n")  # the tables' cells are judged above, row by row
    prose = prose.translate(STRAIGHT)
    for sentence in re.split(r"(?<=[.!?])\s+(?=[A-Z])|\n+", prose):
        if not OUT_OF_REACH.search(sentence):
            continue
        named = [w for w in above if w in sentence]
        if not named:
            out.append(f"puts the paper's numbers out of reach of any flight without naming which: {sentence[:160]!r}")
        out += [f"puts {w!r} out of reach of any flight, where the audit rules it out only for "
                f"{above[w] or 'nothing'!r}: {sentence[:160]!r}" for w in named if above[w] != SINGLE_EPISODE]
    single = sum(v == SINGLE_EPISODE for v in above.values())
    m = re.search(r"(\d+) of the efficiencies the paper reports lie", prose)
    if m and int(m.group(1)) != single:
        out.append(f"says {m.group(1)} of the paper's efficiencies lie above the ceiling for a single episode, the "
                   f"audit {single}")
    if page == INTRO and single and not m:
        out.append(f"the landing page does not give the ceiling audit's finding ({single} number(s) out of reach of a "
                   "single episode)")
    return out


UP_TO = re.compile(r"\bup to [+−-]?\d[\d.,]*\s*%")
# The range over every point of a sweep, as the claims rows give it: "from −9.0 % (N = 10) to +164.8 % (N = 20)".
EVERY_POINT = re.compile(r"\bfrom [+−-]?\d[\d.,]* % \([^)]*\) to [+−-]?\d[\d.,]* % \(")


def up_to_problems(found: dict) -> list[str]:
    """Issue 32, class 2 ("up to X %" hides a negative point): an "up to" number in our columns of a
    claims row (ours, note) comes with our range over every point, the smallest included, in the
    same clause (between semicolons). The paper's own words (the claim and the paper's columns) may
    say "up to"."""
    return [f"{row['claim'][:60]!r}: {col} says {m.group(0)!r} without the range over every point "
            f"(\"from … % (…) to … % (…)\"): {clause[:160]!r}"
            for row in table_rows(found, CLAIMS_HEADER) for col in ("ours", "note") for clause in row[col].split("; ")
            for m in UP_TO.finditer(clause) if not EVERY_POINT.search(clause)]


SCHEDULER_PAGE = "generated/06_scheduler_comparison"


def scheduler_findings_problems(found: dict, page: str, r06: dict | None) -> list[str]:
    """Issue 32, class 6 (the scheduler page hides what it found): page 06 says where Algorithm 1
    lies against each baseline, above, below or level, by page 06's results' paired gain (``r06``);
    its largest gain carries its sign; and it counts the RB contention along LLM-CRDT's own flights."""
    from uavdc_core.report.plotting import SCHEDULER_NAMES
    from uavdc_core.report.verdicts import WORD, paired_outcome

    if page != SCHEDULER_PAGE:
        return []
    text, out = found["text"].translate(STRAIGHT).replace("−", "-"), []
    m = re.search(r"Algorithm 1 against each baseline([^\n]*)", text)
    paired = ((r06 or {}).get("table_i_paired") or {}).get("llm_crdt") or {}
    for sch in ("random", "data_aware", "gain_aware"):
        name = SCHEDULER_NAMES[sch]
        said = m and re.search(rf"over {re.escape(name)}: ({'|'.join(WORD.values())})", m.group(1))
        if not said:
            out.append(f"page 06 does not say whether Algorithm 1 lies above or below {name} (\"Algorithm 1 against "
                       f"each baseline … over {name}: above|below|undecided|within\")")
            continue
        g = (paired.get(sch) or {}).get("gain_pct")
        if g:
            want = WORD[paired_outcome(g, 100.0)]   # the paired outcome, not the means (review 15, B15-3)
            if said.group(1) != want:
                out.append(f"page 06 says Algorithm 1 is {said.group(1)} over {name}, its results {want} "
                           f"(paired gain {g['mean']:+.2f} %)")
    for s in re.finditer(r"[^.\n]*\blargest gain\b(?:[^.\n]|\.(?=\d))*", text):
        if not re.search(r"[+-]\d|\b(?:below|above)\b", s.group(0)):
            out.append(f"page 06 gives a largest gain without its sign: {s.group(0).strip()[:160]!r}")
    own = re.search(r"Along LLM-CRDT's own flights[^\n]*?more than M compete in (\d+\.\d) %", text)
    rb = (r06 or {}).get("rb_contention_llm_crdt")
    if not own:
        out.append("page 06 does not count the RB contention along LLM-CRDT's own flights")
    elif rb and own.group(1) != f"{100 * rb['share_contended']:.1f}":
        out.append(f"page 06 says more than M compete in {own.group(1)} % of LLM-CRDT's slots, its results "
                   f"{100 * rb['share_contended']:.1f} %")
    return out


RULES_HEADER = ["rule or verdict", "meaning"]
RULES_WORDS = ("Student-t half-width", "n - 1 degrees of freedom", "critics undetermined", "at plateau")


def rules_table_problems(found: dict, page: str) -> list[str]:
    """Issue 32, class 8 (the verdict rules unclear): the claims page holds the rules table, which
    says that ± is a Student-t half-width with n − 1 degrees of freedom, what "at plateau" and
    "critics undetermined" mean, and gives each verdict a row."""
    from uavdc_core.report.verdicts import NOT_TESTED

    if page != CLAIMS_PAGE:
        return []
    rows = table_rows(found, RULES_HEADER)
    if not rows:
        return [f"the claims page has no rules table (columns {' | '.join(RULES_HEADER)})"]
    said = " ".join(c for r in rows for c in (r["rule or verdict"], r["meaning"])).replace("−", "-")
    out = [f"the rules table does not say {w!r}" for w in RULES_WORDS if w not in said]
    labels = {r["rule or verdict"] for r in rows}
    return out + [f"the rules table has no row for the verdict {v!r}" for v in VERDICTS
                  if ("not tested" if v == NOT_TESTED else v) not in labels]


# The sweeps of paper Fig. 5, as the claims rows name them, and the page of each.
SWEEP_PAGES = {"device-count": "generated/04_system_settings_n_devices",
               "data-amount": "generated/04_system_settings_d_max",
               "azimuth": "generated/04_system_settings_omega_max", "height": "generated/04_system_settings_height"}
# A sweep named in a row; its second group where the row says it is shown there, not judged.
SWEEP_NAMED = re.compile(r"\bthe (device-count|data-amount|azimuth|height) sweep\b(?: \(paper Fig\. 5 \([a-d]\)\))?"
                         r"( \([^()]*\bnot judged\b[^()]*\))?")


def row_page_problems(found: dict, page: str, claims: dict | None) -> list[str]:
    """Issue 32, class 9 (a row judged on one page but placed on another): each claims row links to
    the page the claims page's results (``claims``) put it on, and every sweep its ours and note
    columns judge (not those "not judged" there) is the sweep of that page."""
    placed = {r["claim"].translate(STRAIGHT): f"generated/{r['page']}" for r in (claims or {}).get("rows", [])
              if r.get("page")}
    out = []
    for row in table_rows(found, CLAIMS_HEADER):
        claim, there = row["claim"].translate(STRAIGHT), linked_page(row["href"], page)
        if claim in placed and there != placed[claim]:
            out.append(f"{claim[:60]!r} links to {there}, the claims page places it on {placed[claim]}")
        # a sweep is judged by a row unless its own parenthesis or its clause (up to the next "; ") says it is not
        for col in ("ours", "note"):
            out += [f"{claim[:60]!r} sits on {there} but its {col} judges the {m.group(1)} sweep, on "
                    f"{SWEEP_PAGES[m.group(1)]}" for clause in row[col].split("; ") for m in SWEEP_NAMED.finditer(clause)
                    if not m.group(2) and "not judged" not in clause and SWEEP_PAGES[m.group(1)] != there]
    return out


DT_FAMILY = {"DT": "dt", "LLM-DT": "llm_dt", "LLM-CRDT": "llm_crdt"}
PARAMETER_PAGES = ("generated/03_offline_comparison", "generated/07_lora_rank", "generated/08_context_and_backbone")


def _count(cell: str) -> int | None:
    return int(cell.replace(",", "")) if re.fullmatch(r"\d[\d,]*", cell) else None


def _at_zero_layers(sizes: dict[int, float]) -> float | None:
    """Where a line through the sizes of a backbone cut to each depth (millions, {layers: size})
    meets zero layers: about the token-embedding table where the sizes count it, about 0 where not;
    None from fewer than two depths."""
    if len(sizes) < 2:
        return None
    (n1, x1), (n2, x2) = min(sizes.items()), max(sizes.items())
    return x1 - n1 * (x2 - x1) / (n2 - n1)


def parameter_count_problems(found: dict, page: str, r03: dict | None, r07: dict | None) -> list[str]:
    """Issue 32, class 10 (parameter counts include the token-embedding table, which a DT never
    reads): on page 03 each decision transformer's counts, and on page 07 each rank's parameters
    used, are the results' (``r03``, ``r07``) and below the trained backbone's own count with its
    table (page 07's results); on page 08 the cut backbones' sizes, in its text and its backbone
    table, leave the table out (across depths they meet zero layers near 0, not near the table;
    one depth: not the trained backbone's count with it); on these pages "…M parameters" is never
    the backbone with its table."""
    text, out = found["text"].translate(STRAIGHT), []
    counts = next(iter(((r07 or {}).get("trained_counts") or {}).values()), None)
    same = r07 and r03 and all((r07.get("backbone") or {}).get(k) == (r03.get("backbone") or {}).get(k)
                               for k in ("name", "n_layers"))
    with_table = counts["backbone"] if counts and (page != "generated/03_offline_comparison" or same) else None

    def against(what: str, cell: str, want: int | None) -> list[str]:
        n = _count(cell)
        if n is None:
            return [f"{what} is not a count: {cell!r}"]
        return ([f"{what} {cell} counts the token-embedding table: the trained backbone alone, with its table, "
                 f"has {with_table:,}"] if with_table and n >= with_table else []) + \
               ([f"{what} {cell} is not the results' {want:,}"] if want is not None and n != want else [])

    if page == "generated/03_offline_comparison":
        rows = table_rows(found, ["method", "trainable", "total", "trainable (%)"])
        if not rows:
            out.append("page 03 has no parameters table (method | trainable | total | trainable (%))")
        elif "leaves out its backbone's token-embedding table" not in text:
            out.append("page 03 does not say that a decision transformer's total leaves out the token-embedding table")
        for row in rows:
            if row["method"] not in DT_FAMILY:
                continue   # the MLP methods have no backbone
            s = ((r03 or {}).get("methods") or {}).get(DT_FAMILY[row["method"]]) or {}
            for col, key in (("trainable", "n_trainable"), ("total", "n_total")):
                out += against(f"{row['method']}'s {col} count", row[col], s.get(key))
    if page == "generated/07_lora_rank":
        for table in found.get("tables", []):
            head = table[0]["cells"] if table else []
            if head[:1] != ["rank"] or "params used" not in head:
                continue
            for row in table[1:]:
                cells = dict(zip(head, row["cells"]))
                rank = "full" if cells["rank"] == "full fine-tuning" else cells["rank"].removeprefix("r = ")
                s = ((r07 or {}).get("efficiency") or {}).get(rank) or {}
                out += against(f"rank {cells['rank']}'s parameters used", cells["params used"], s.get("n_total"))
                if rank == "full" and cells.get("trainable (% of used)") not in (None, "100.00"):
                    out.append(f"full fine-tuning trains {cells['trainable (% of used)']} % of the parameters it uses, "
                               "not 100 %: the share counts the token-embedding table")
    if page == "generated/08_context_and_backbone":
        m = re.search(r"cut to its first (.*?) of (?:its )?\d+ layers \(not counting its token-embedding table of "
                      r"([\d.]+)M", text)
        # "its first layer (3.5M parameters) or 2 layers (7.1M parameters)": a bare "layer" is one
        said = {int(n or 1): float(x) for n, x in re.findall(r"(?:(\d+) )?layers? \(([\d.]+)M parameters\)",
                                                              m.group(1))} if m else {}
        if not said:
            out.append("page 08 does not give the cut backbones' sizes without the token-embedding table")
        shown = {}
        for row in table_rows(found, ["backbone", "#params, ours", "#layers", "hidden size", "#heads", "weights here",
                                      "#params, the paper"]):
            cut = re.fullmatch(r"SmolLM2, its first (?:(\d+) layers|layer) \(of \d+(?: layers)?\)(?::.*)?", row["backbone"])
            size = re.fullmatch(r"([\d.]+)M", row["#params, ours"])
            if cut and size:
                shown[int(cut.group(1) or 1)] = float(size.group(1))
        table = float(m.group(2)) if m else counts["token_embeddings"] / 1e6 if counts else None
        trained = ((r07 or {}).get("backbone") or {}).get("n_layers")
        for where, sizes in (("text", said), ("backbone table", shown)):
            zero = _at_zero_layers(sizes)
            if table and zero is not None and zero > table / 2:
                out.append(f"page 08's {where} counts the token-embedding table in the cut backbones' sizes "
                           f"({', '.join(f'{n} layer(s): {x:g}M' for n, x in sizes.items())}: {zero:.1f}M at zero "
                           f"layers, the table {table:g}M)")
            elif zero is None and with_table and trained in sizes and round(sizes[trained]) == round(with_table / 1e6):
                out.append(f"page 08's {where} gives {sizes[trained]:g}M for {trained} layer(s): the backbone with its "
                           f"token-embedding table ({with_table:,})")
    if with_table and page in PARAMETER_PAGES:
        out += [f"{x.group(0)!r}: the trained backbone's count with its token-embedding table: "
                f"…{_snippet(text, x.start())}…"
                for x in re.finditer(r"\b(\d+(?:\.\d+)?)M parameters\b", text)
                if round(float(x.group(1))) == round(with_table / 1e6)]
    return out


def cut_caption_problems(found: dict, folder: Path) -> list[str]:
    """Issue 32, class 11 (figures): a figure whose error bars are cut at the top of its panel (the
    marks that panel_scale draws, read from its SVG in ``folder``, the page's) says so in its caption,
    with their number."""
    from uavdc_core.report.panel_scale import CUT_GID

    out = []
    for fig in found.get("figures", []):
        for src in fig["srcs"]:
            svg = folder / src
            if svg.suffix != ".svg" or not svg.is_file():
                continue
            n, said = svg.read_text().count(f'id="{CUT_GID}"'), re.search(r"(\d+) error bars? reach", fig["caption"])
            if n and not (said and "cut" in fig["caption"]):
                out.append(f"{n} error bar(s) of {src} are cut at the top of the panel, its caption does not say so: "
                           f"{fig['caption'][:100]!r}")
            elif said and int(said.group(1)) != n:
                out.append(f"the caption of {src} says {said.group(1)} error bar(s) are cut, the figure marks {n}")
    return out


# Wording a page must never have (issue 32, class 11).
BAD_WORDING = [r"this build runs this build's system", r"(?<![\d.,])1 layers\b", r"\bfirst 1 or \d+ layers\b",
               # a behaviour agent at step 0 has one name, "the untrained SAC agent" (review 22, B22-4: it had five)
               r"\buntrained (?:SAC|TD3)\b(?! agent)", r"\b(?:SAC|TD3) untrained\b", r"\buntrained (?:actor|policy)\b",
               r"\b(?:SAC|TD3)'s actor before any update",
               # a gain in % has one form, its interval's ends, as the leads give it (review 21, B21-1)
               r"[+−-]\d+(?:\.\d+)? ± \d+(?:\.\d+)? %",
               # the gain's formula has one form, "100 × the ratio of the means, less 100" (review 25, B25-1)
               r"ratio of the (?:two )?means[^.;)]* − 1\) × 100"]
LONG_NOTE, NOTE_REPEATS = 200, 3


def wording_problems(found: dict) -> list[str]:
    """Issue 32, class 11 (wording): no "this build runs this build's system", no "1 layers", and no
    note (or clause of one, between semicolons) of more than 200 characters said in more than 3
    claims rows of one page: what such a note explains is said once, in the rules table."""
    text = found["text"].translate(STRAIGHT)
    out = [f"{m.group(0)!r}: …{_snippet(text, m.start())}…" for p in BAD_WORDING for m in re.finditer(p, text)]
    seen: dict[str, int] = {}
    for row in table_rows(found, CLAIMS_HEADER):
        for part in {row["note"], *row["note"].split("; ")}:
            if len(part) > LONG_NOTE:
                seen[part] = seen.get(part, 0) + 1
    repeated = [p for p, n in seen.items() if n > NOTE_REPEATS]
    return out + [f"a note of {len(p)} characters said in {seen[p]} rows: {p[:120]!r}…" for p in repeated
                  if not any(p != q and p in q for q in repeated)]   # a clause of a note said whole: the note


LONG_CELL = 600
"""Review 17, B17-3: a claims row's "ours" cell longer than this (characters) reads as one buried chain unless it
opens with the reading its verdict rests on and folds the rest beneath (:data:`~uavdc_core.report.verdicts.FULL_READING`)."""


def fold_problems(found: dict) -> list[str]:
    """Issue 32, class 12 (what the book learned, at a glance): no claims row's "ours" cell over :data:`LONG_CELL`
    characters without its lead and fold."""
    return [f"{row['claim'][:60]!r}: its ours cell runs {len(row['ours'])} characters in one chain, with no lead "
            f"and no fold ({FULL_READING!r})" for row in table_rows(found, CLAIMS_HEADER)
            if len(row["ours"]) > LONG_CELL and FULL_READING not in row["ours"]]


# -- review 6, item 19: a negative number's sign is the true minus, in the text and in the tables ---------
HYPHEN_SIGN = re.compile(r"(?<![\w\-])-\.?\d+(?:[.,]\d+)*")
"""A hyphen-minus as a number's sign: before a digit (or ".5"), not after a letter, a digit or another
hyphen, so that a range ("5-10"), a date, "GPT-2", "seed-0", "8.79e-04" or "tbl-p04-a" is no sign."""


def minus_sign_problems(found: dict) -> list[str]:
    """Review 6, item 19: every negative number in a page's prose and tables (each text node the
    in-page script keeps: code, cell outputs and math left out) is written with the true minus
    (U+2212), as the book's means and intervals are; "-7.9" beside "(−7.9 to +12.7 %)" fails."""
    text = "\n".join(found.get("prose") or [])
    return [f"a hyphen-minus as a sign (the book writes −): {m.group(0)!r} in …{_snippet(text, m.start())}…"
            for m in HYPHEN_SIGN.finditer(text)]


# -- review 4, item 3: a gain's sign against the paired difference it is the mean of ------------------
SWEEP_KEYS = {"device-count": "n_devices", "data-amount": "d_max", "azimuth": "omega_max", "height": "height"}
FOREST_SWEEPS = {"devices": "n_devices", "data amount": "d_max", "azimuth": "omega_max", "height": "height"}
SIGNED = r"[+−-]\d+(?:\.\d+)?"
# A point as the claims rows name it: "N = 10", "D_max = 20 MB", "ω_max = 1.0 rad", "H = 100 m".
POINT = re.compile(r"\b(N|D_max|ω_max|H) = (\d+(?:\.\d+)?)")
SWEEP_GAIN = re.compile(r"the (device-count|data-amount|azimuth|height) sweep \(paper Fig\. 5 \([a-d]\)\), "
                        r"LLM-CRDT over (DT|the strongest other method at each point)(?: \(([^)]*)\))?,? "
                        r"(?:paired by seed|per seed): ")
MAIN_GAIN = re.compile(rf"LLM-CRDT [\d.]+ ± [\d.]+ vs the strongest other method \(([^)]+)\) [\d.]+ ± [\d.]+(?: MB/J)?, "
                       rf"the [\w -]*?gain ({SIGNED}) %")   # "the paired gain", review 4's "the mean per-seed gain"


def _number(s: str) -> float:
    return float(s.replace("−", "-"))


def _at(per_point: dict, value: float) -> dict | None:
    """The summary of a sweep's results at ``value``, whatever its key ("20.0", "20")."""
    return next((s for k, s in (per_point or {}).items() if np.isclose(float(k), value)), None)


def _differences(a: dict | None, b: dict | None) -> list[float] | None:
    """Each training seed's difference a_i − b_i of two summaries with per-seed values (same seeds, in order)."""
    va, vb = (a or {}).get("values"), (b or {}).get("values")
    return list(np.subtract(va, vb)) if va and vb and len(va) == len(vb) else None


def sweep_pair(results: dict, sweep: str, value: float, over: str) -> tuple[dict, dict] | None:
    """LLM-CRDT's and its reference's summaries at one point of a sweep page's results: over DT,
    over a method by its label ("SAC"), or over "benchmarks": the other method of highest mean there."""
    from uavdc_core.pipeline.registry import LABELS

    methods = (results.get(f"04_system_settings_{sweep}") or {}).get("methods") or {}
    here = {m: s for m, per in methods.items() if (s := _at(per, value)) is not None}
    if "llm_crdt" not in here:
        return None
    keys = {v: k for k, v in LABELS.items()}
    ref = (max((m for m in here if m != "llm_crdt"), key=lambda m: here[m]["mean"], default=None)
           if over == "benchmarks" else keys.get(over, over.lower()))
    return (here["llm_crdt"], here[ref]) if ref in here else None


def _sweep_clause(clause: str, results: dict) -> list[tuple[str, float, list[float] | None]]:
    """The gains a sweep clause of a claims row states (each "+37.0 % (ω_max = 0.8 rad)"), each with
    the paired differences per seed of its pair at its point."""
    m = SWEEP_GAIN.search(clause)
    sweep = SWEEP_KEYS[m.group(1)]
    refs = {p: w for w, p in re.findall(r"([\w+-]+) at (\S+ = [\d.]+)", m.group(3) or "")}   # "SAC at D_max = 20"
    out = []
    for g in re.finditer(rf"({SIGNED}) % \(((?:N|D_max|ω_max|H) = [\d.]+)", clause[m.end():]):
        over = "DT" if m.group(2) == "DT" else refs.get(g.group(2), "benchmarks")
        pair = sweep_pair(results, sweep, float(POINT.search(g.group(2)).group(2)), over)
        out.append((f"{g.group(1)} % ({g.group(2)}) over {over}", _number(g.group(1)),
                    _differences(*pair) if pair else None))
    return out


def stated_gains(ours: str, results: dict) -> list[tuple[str, float, list[float] | None]]:
    """Every gain in % that the "ours" cell of a claims row states for one method over another, each
    with the per-seed differences of the same pair in the results (None where they record none): a
    sweep's points, the main comparison's paired gain, Algorithm 1's over each baseline, each LoRA
    rank's over r = 0, and the "per seed" gains that follow one of them (its pair's seeds)."""
    from uavdc_core.pipeline.registry import LABELS
    from uavdc_core.report.plotting import SCHEDULER_NAMES

    out, last, sweep, algorithm_1 = [], None, None, False
    r03, r06, r07 = (results.get(k) or {} for k in ("03_offline_comparison", "06_scheduler_comparison", "07_lora_rank"))
    for clause in ours.split("; "):
        got: list = []
        # the scheduler row names each baseline in its own clause: "… gain: +2.4 ± 10.3 % over random: …; +0.3 ± …"
        opens = any(w in clause.translate(STRAIGHT) for w in ("Algorithm 1's gain per seed: ", "Algorithm 1's paired gain: "))
        algorithm_1 = opens or (algorithm_1 and re.match(rf"{SIGNED} ± [\d.]+ % over ", clause) is not None)
        if SWEEP_GAIN.search(clause):
            got, sweep = _sweep_clause(clause, results), SWEEP_GAIN.search(clause)
        elif m := MAIN_GAIN.search(clause):
            ref = {v: k for k, v in LABELS.items()}.get(m.group(1))
            d = _differences((r03.get("methods") or {}).get("llm_crdt"), (r03.get("methods") or {}).get(ref))
            got = [(f"LLM-CRDT over {m.group(1)}: {m.group(2)} %", _number(m.group(2)), d)]
        elif algorithm_1:
            paired = (r06.get("table_i_paired") or {}).get("llm_crdt") or {}
            got = [(f"Algorithm 1 over {name}: {g} %", _number(g),
                    ((paired.get(s) or {}).get("difference") or {}).get("values"))
                   for s, name in SCHEDULER_NAMES.items()
                   for g in re.findall(rf"({SIGNED}) ± [\d.]+ % over {re.escape(name)}\b", clause)]
        elif "per seed over r = 0" in clause or "paired gain over r = 0" in clause:
            e = r07.get("efficiency") or {}
            got = [(f"{k} over r = 0: {g} %", _number(g),
                    _differences(e.get("full" if k.startswith("full") else k.removeprefix("r = ")), e.get("0")))
                   for k, g in re.findall(rf"(full fine-tuning|r = \d+): ({SIGNED}) %", clause)]
        elif (p := re.search(r"interval at ((?:N|D_max|ω_max|H) = [\d.]+)", clause)) and sweep and last:
            over = "DT" if sweep.group(2) == "DT" else "benchmarks"
            pair = sweep_pair(results, SWEEP_KEYS[sweep.group(1)], float(POINT.search(p.group(1)).group(2)), over)
            last = ("at " + p.group(1), _differences(*pair) if pair else None)
        elif (s := re.match(rf"per seed(?:, each seed.s own gain over the same seed.s model:)? ((?:{SIGNED} %(?:, )?)+)",
                            clause.translate(STRAIGHT))) and last:   # review 5: each seed's own gain, named
            out += [(f"per seed {last[0]}, seed {i}: {g} %", _number(g), [last[1][i]] if last[1] else None)
                    for i, g in enumerate(re.findall(SIGNED, s.group(1))) if last[1] and i < len(last[1])]
        if got:
            out += got
            last = (got[-1][0], got[-1][2])
    return out


def _sign(x: float) -> int:
    return int(np.sign(x))


SVG_NS = {"svg": "http://www.w3.org/2000/svg"}
XLINK = "{http://www.w3.org/1999/xlink}href"


def _svg_tree(path: Path):
    """A matplotlib SVG as an element tree that keeps its comments (matplotlib writes each text as one)."""
    import xml.etree.ElementTree as ET
    return ET.fromstring(path.read_text(), parser=ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))


def _comments(el) -> str:
    import xml.etree.ElementTree as ET
    return "\n".join(c.text.strip() for c in el.iter() if c.tag is ET.Comment)


def forest_dots(svg: Path) -> dict[str, int]:
    """Each row of the forest plot (its y tick's text: label and point) with the side of the zero line
    on which its dot, our gain's mean (the figure's one round marker), lies: +1, −1 or 0."""
    root, g = _svg_tree(svg), "{http://www.w3.org/2000/svg}g"
    ticks = {kind: {float(t.find(".//svg:use", SVG_NS).get(kind)): _comments(t) for t in root.iter(g)
                    if re.fullmatch(f"{'x' if kind == 'x' else 'y'}tick_\\d+", t.get("id", ""))} for kind in ("x", "y")}
    zero = next((x for x, label in ticks["x"].items() if label == "0"), None)
    round_marks = {p.get("id") for p in root.iter("{http://www.w3.org/2000/svg}path") if " C " in (p.get("d") or "")}
    out = {}
    for axes in (a for a in root.iter(g) if a.get("id", "").startswith("axes_")):
        for line in (c for c in axes if c.get("id", "").startswith("line2d_")):
            for use in line.iter("{http://www.w3.org/2000/svg}use"):
                y = float(use.get("y"))
                row = next((label for t, label in ticks["y"].items() if abs(t - y) < 0.5), None)
                if use.get(XLINK, "").lstrip("#") in round_marks and row and zero is not None:
                    out[row] = _sign(round(float(use.get("x")) - zero, 1))
    return out


def forest_gains(found: dict, folder: Path, results: dict) -> list[tuple[str, float, list[float] | None]]:
    """The landing page's summary figure: the side of zero of each row's dot (as ±1), and each gain its
    caption gives for a row ("LLM-CRDT over DT, devices: +215.5 %"), each with the per-seed differences
    of the row's pair at the row's point (from the figure's row labels)."""
    from uavdc_core.report.plotting import SCHEDULER_NAMES

    src = next((s for f in found.get("figures", []) for s in f["srcs"] if s.endswith(FOREST)), None)
    dots = forest_dots(folder / src) if src and (folder / src).is_file() else {}
    r06 = ((results.get("06_scheduler_comparison") or {}).get("table_i_paired") or {}).get("llm_crdt") or {}
    names = {v: k for k, v in SCHEDULER_NAMES.items()}

    def pair(label: str, where: str) -> list[float] | None:
        m, p = re.match(r"LLM-CRDT over (DT|the benchmarks), (\w+(?: amount)?)", label), POINT.search(where)
        if m and p and m.group(2) in FOREST_SWEEPS:
            ab = sweep_pair(results, FOREST_SWEEPS[m.group(2)], float(p.group(2)), m.group(1).removeprefix("the "))
            return _differences(*ab) if ab else None
        s = re.match(r"\(over ([\w-]+)", where)
        return ((r06.get(names.get(s.group(1)) or "") or {}).get("difference") or {}).get("values") if s else None

    rows = {row.split("\n")[0]: row.split("\n", 1)[-1] for row in dots}
    out = [(f"the summary figure's dot for {row!r}", float(side), pair(*row.split("\n", 1)))
           for row, side in dots.items() if "\n" in row]
    out += [(f"the summary figure's label {row!r}: {name} {g} %", _number(g),
             ((r06.get(names[name]) or {}).get("difference") or {}).get("values"))
            for row in dots for name, g in re.findall(rf"({'|'.join(map(re.escape, names))}) ({SIGNED}) %", row)]
    caption = next((f["caption"] for f in found.get("figures", []) if src in f["srcs"]), "")
    cut = re.search(r"Cut at the axis \(arrow\): (.*?)\.(?: |$)", caption)
    for part in (cut.group(1).split("); ") if cut else []):
        if m := re.match(rf"(.+?)(?: \(the same models\))?: ({SIGNED}) %", part):
            labels = re.split(r" and (?=LLM-CRDT|Algorithm)", m.group(1))   # rows of the same models, named together
            out += [(f"the summary figure's caption: {label}: {m.group(2)} %", _number(m.group(2)),
                     pair(label, rows.get(label, ""))) for label in labels]
    return out


def gain_sign_problems(found: dict, page: str, folder: Path, results: dict[str, dict | None]) -> list[str]:
    """Review 4, item 3 (a gain whose sign is not its paired difference's): every gain in % that a
    claims row of any page (the landing and the claims page's tables among them) or the landing page's
    summary figure (its dots, its labels, its caption) shows for one method over another has the sign
    of the mean paired difference, each seed's model against the same seed's, of the same pair at the
    same point in the build's results (``results``, by page): a gain of +3.1 % where the pair's paired
    difference is −0.021 MB/J fails (a mean of per-seed ratios). A gain printed as ±0.0, or a pair the
    results record no seeds of, is not judged."""
    stated = [g for row in table_rows(found, CLAIMS_HEADER) for g in stated_gains(row["ours"], results)]
    if page == INTRO:
        stated += forest_gains(found, folder, results)
    out = []
    for what, gain, diffs in stated:
        if diffs and _sign(gain) and _sign(float(np.mean(diffs))) != _sign(gain):
            out.append(f"{what}: its sign is not the paired difference's ({float(np.mean(diffs)):+.4f} MB/J, per seed "
                       + ", ".join(f"{d:+.4f}" for d in diffs) + ")")
    return out


# -- review 4, items 13 and 27: a system point, a share, an axis without its unit ---------------------
# Each swept parameter with a unit (Table I's; N has none) as a page writes it: plain, in the browser's
# rendering of its math (𝐷 max), or in a figure's mathtext ($D_{\max}$).
POINT_SYMBOLS = {"d_max": r"(?:D_max|\$D_\{\\max\}\$|𝐷\s*max)", "omega_max": r"(?:ω_max|\$\\omega_\{\\max\}\$|𝜔\s*max)",
                 "height": r"(?:(?<![\w$\\])H|\$H\$|𝐻)"}
NUMBER = r"\d+(?:\.\d+)?"
UNIT_NAMED = re.compile(r"\bthe (device-count|data-amount|azimuth|height) sweep\b[^\n]*")
DATA_UNITS = re.compile(r"\b(MB|Mbit|MByte)\b")
# A cut bar's point in a caption's note that is a bare number: "LLM-DT, 20: 0.782" (a share without its %).
BARE_CUT_POINT = re.compile(r"(?<=[:;] )((?:[A-Z][\w+-]*)(?: \([^)]*\))?, )(\d+(?:\.\d+)?): \d+\.\d+")


def _units(sweep: str, data_unit: str) -> set[str]:
    from uavdc_core.report.rules import POINT_UNITS
    return {POINT_UNITS[sweep].strip()} | ({data_unit} if sweep == "d_max" else set())


def unit_less_points(text: str, sweep: str, data_unit: str) -> list[str]:
    """The points of ``sweep`` that ``text`` names as "H = 60" without their unit ("H = 60 m"); the
    end of an expression ("R_max = H tan ω_max = 155.7 m") is no point."""
    units = "|".join(map(re.escape, _units(sweep, data_unit)))
    return [f"{text[m.start():m.end()]!r}: …{_snippet(text, m.start())}…".replace("\n", " ")
            for m in re.finditer(rf"{POINT_SYMBOLS[sweep]}\s*=\s*{NUMBER}(?![\d.])", text)
            if not re.match(rf"\s*(?:{units})(?!\w)", text[m.end():])
            and not re.search(r"(?:tan|\u2061)\s*$", text[max(0, m.start() - 8):m.start()])]


def unit_less_lists(text: str, sweep: str, values: list[float], data_unit: str) -> list[str]:
    """The lists of ``sweep``'s own points ("at 0.8, 1.0", "(at 60.0, 100.0)") in ``text`` that leave a
    point without its unit ("at 0.8 rad, 1.0 rad")."""
    units = "|".join(map(re.escape, _units(sweep, data_unit)))
    item = rf"{NUMBER}(?:\s*(?:{units})(?!\w))?"
    out = []
    for m in re.finditer(rf"\bat ({item}(?:(?:, | and | or ){item})*)(?![\d.])(?!\s*[A-Za-z%])", text):
        points = re.findall(rf"({NUMBER})(\s*(?:{units}))?", m.group(1))
        if all(any(np.isclose(float(v), x) for x in values) for v, _ in points) and not all(u for _, u in points):
            out.append(f"{m.group(0)!r}: …{_snippet(text, m.start())}…".replace("\n", " "))
    return out


def svg_axis_labels(svg: Path) -> list[str]:
    """The label of each axis of a matplotlib SVG (its text, which matplotlib writes as a comment);
    tick labels, titles and legends left out."""
    g = "{http://www.w3.org/2000/svg}g"
    return [_comments(t) for axis in _svg_tree(svg).iter(g) if axis.get("id", "").startswith("matplotlib.axis")
            for t in axis if t.tag == g and t.get("id", "").startswith("text_")]


def unit_problems(found: dict, page: str, folder: Path, values: dict[str, list[float]], data_unit: str) -> list[str]:
    """Review 4, items 13 and 27 (a point without its unit): in a page's text, its tables and captions
    among it, and in the text of its SVG figures, a point of a swept parameter is written with Table I's
    unit ("H = 60 m", "D_max = 20 MB", "ω_max = 1.0 rad"; N has none), and so is each point of a list of
    a sweep's own points (``values``) on that sweep's page or after a claims note's "the height sweep":
    "at 0.8, 1.0" fails; a table column headed by the bare symbol holds no bare numbers; a caption's cut
    bar names no bare-number point ("LLM-DT, 20: 0.782"); and every axis label that writes the data
    unit writes the build's (``data_unit``, "Mbit"), not the paper's "MB" (the text and tables may)."""
    text, out = found["text"].translate(STRAIGHT), []
    svgs = [folder / s for f in found.get("figures", []) for s in f["srcs"]
            if s.endswith(".svg") and (folder / s).is_file()]
    texts = [text] + [_comments(_svg_tree(s)) for s in svgs]
    for sweep in POINT_SYMBOLS:
        out += [f"a point without its unit: {x}" for t in texts
                for x in unit_less_points(t, sweep, data_unit)]
        spans = [text] if page == f"generated/04_system_settings_{sweep}" else \
            [m.group(0) for m in UNIT_NAMED.finditer(text) if SWEEP_KEYS[m.group(1)] == sweep]
        out += [f"a list of points without their unit: {x}" for t in spans
                for x in unit_less_lists(t, sweep, values.get(sweep) or [], data_unit)]
        for table in found.get("tables", []):
            head = table[0]["cells"] if table else []
            out += [f"a column headed {h!r} without the unit of its points ({_units(sweep, data_unit)})"
                    for j, h in enumerate(head) if re.fullmatch(rf"\s*{POINT_SYMBOLS[sweep]}\s*", h)
                    and any(re.fullmatch(NUMBER, r["cells"][j]) for r in table[1:] if j < len(r["cells"]))]
    for f in found.get("figures", []):
        out += [f"a cut bar's point without its unit: {m.group(0)!r}" for m in BARE_CUT_POINT.finditer(f["caption"])]
    for svg in svgs:
        out += [f"the axis label {label!r} of {svg.name} writes the data unit {u}, the build's axes {data_unit}"
                for label in svg_axis_labels(svg) for u in DATA_UNITS.findall(label) if u != data_unit]
    return out


def sweep_values(results: dict[str, dict | None]) -> dict[str, list[float]]:
    """Each system sweep's points, as its page's results (``results``, by page) record them."""
    return {s: [float(v) for v in r.get("values") or []] for s in POINT_SYMBOLS
            if (r := results.get(f"04_system_settings_{s}"))}


def defect_class_problems(found: dict, page: str, folder: Path, results: dict[str, dict | None],
                          data_unit: str) -> list[str]:
    """The checks of issue 32's defect classes on one page; ``results``: the build's results files by
    page; ``data_unit``: the data unit the build's axes write (:func:`uavdc_core.report.plotting.data_unit`)."""
    return (ceiling_audit_problems(found, page, results.get("09_claims")) + up_to_problems(found)
            + scheduler_findings_problems(found, page, results.get("06_scheduler_comparison"))
            + rules_table_problems(found, page) + row_page_problems(found, page, results.get("09_claims"))
            + parameter_count_problems(found, page, results.get("03_offline_comparison"), results.get("07_lora_rank"))
            + cut_caption_problems(found, folder) + wording_problems(found) + fold_problems(found)
            + gain_sign_problems(found, page, folder, results) + minus_sign_problems(found)
            + unit_problems(found, page, folder, sweep_values(results), data_unit))


def problems(found: dict, profile: str, notebook_page: bool, page: str = "", table_i: bool = True) -> list[str]:
    out = content_problems(found, page, table_i)
    for pattern in FORBIDDEN:
        hits = [m.group(0) for m in re.finditer(pattern, found["text"])]
        if hits:
            i = re.search(pattern, found["text"]).start()
            out.append(f"{len(hits)}× {pattern!s} in the visible text, e.g. …{found['text'][max(0, i - 60):i + 60]!r}…")
    if found["uncaptioned"]:
        out.append(f"{len(found['uncaptioned'])} of {found['images']} figures without a caption")
    if found["n_wide"]:
        out.append(f"{found['n_wide']} elements wider than the content column, e.g. {found['wide'][:3]}")
    if not any(f"{profile} profile" in a for a in found["admonitions"]):
        out.append(f"no banner naming the {profile} profile")
    return out


def check_book(root: Path, html_root: Path, profile: str, results: Path | None = None) -> dict[str, list[str]]:
    """Every page of the book at ``root`` as rendered in ``html_root``; ``results``: the build's results
    folder of ``profile`` (default: ``$UAVDC_RESULTS``), against which the landing page's numbers are read."""
    from uavdc_core import load_profile
    from uavdc_core.report.pages import is_table_i
    from uavdc_core.report.plotting import data_unit
    from uavdc_core.report.results import results_dir

    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    table_i = is_table_i(load_profile(profile).system)
    unit = data_unit(load_profile(profile).system.data_unit_bits)
    folder = results or results_dir(profile)
    files = {name: folder / f"{name}.json" for name in ("03_offline_comparison", "06_scheduler_comparison",
                                                         "07_lora_rank", "09_claims")
             + tuple(f"04_system_settings_{s}" for s in SWEEP_KEYS.values())}
    loaded = {name: json.loads(f.read_text()) if f.is_file() else None for name, f in files.items()}
    claims = loaded["09_claims"]
    report = {}
    for page in toc_pages(root):
        html = html_root / f"{page}.html"
        assert html.is_file(), f"{page} produced no HTML"
        found = inspect(html, browser)
        report[page] = problems(found, profile, page.startswith("generated/0"), page, table_i)
        report[page] += findings_problems(found, page, claims)
        report[page] += defect_class_problems(found, page, html.parent, loaded, unit)
        if page == INTRO:
            report[page] += chapter_problems(found, toc_pages(root)[1:]) + forest_problems(found)
            report[page] += intro_problems(found, profile, loaded["03_offline_comparison"])
    return report


@pytest.mark.slow
def test_every_page_reads_clean_in_a_browser(smoke_book):
    assert chromium(), f"Chromium is missing: {INSTALL}"
    root = smoke_book[0]
    report = check_book(root, root / "_build" / "html", "smoke", smoke_book[1])
    bad = {page: p for page, p in report.items() if p}
    assert not bad, json.dumps(bad, indent=1, ensure_ascii=False)


def test_the_checks_catch_what_they_look_for(tmp_path):
    """The in-page script finds a raw repr, an uncaptioned figure, a too-wide element and a missing
    banner on a page built to have each."""
    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    page = tmp_path / "page.html"
    page.write_text("<html><body><article class='bd-article' style='width:600px'>"
                    "<p>PosixPath('/x/results/smoke/01.json') and llm_crdt</p>"
                    "<img src='a.svg' width='10' height='10'>"
                    "<figure><img src='b.svg' width='10' height='10'><figcaption>Fig. 1</figcaption></figure>"
                    "<div style='width:900px'>wide</div>"
                    "<div class='admonition'>Built at the cpu profile</div>"
                    "</article></body></html>")
    found = inspect(page, browser)
    p = problems(found, "smoke", True)
    assert found["images"] == 2 and len(found["uncaptioned"]) == 1
    assert any("PosixPath" in x for x in p) and any("llm_crdt" in x for x in p)
    assert any("wider than the content column" in x for x in p)
    assert any("no banner naming the smoke profile" in x for x in p)
    assert not problems({**found, "text": "LLM-CRDT", "uncaptioned": [], "n_wide": 0,
                         "admonitions": ["Table II — smoke profile"]}, "smoke", True)


def page_reader(tmp_path: Path):
    """A function that writes a page of the given body into ``tmp_path`` and returns what the browser reads there."""
    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    page = tmp_path / "page.html"

    def found(body: str) -> dict:
        page.write_text(f"<html><body><article class='bd-article' style='width:900px'>{body}</article></body></html>")
        return inspect(page, browser)
    return found


def test_the_content_checks_catch_what_they_look_for(tmp_path):
    """Each check of what a page says (issue 23) fails on a page built to break it, read by the
    browser as a reader gets it, and passes once the page is mended."""
    found = page_reader(tmp_path)

    row = ("<table><tr><th>claim</th><th>verdict</th><th>note</th></tr><tr><td><p>Below 40 %</p></td>"
           "<td><p><span>not tested</span></p></td><td><p>{note}</p></td></tr></table>")
    bad = found("<p>The schedulers at Table I’s system (Fig. 7; see Fig. 10.1).</p>"
                "<p>The totals differ by a constant −5 parameters.</p><table><tr><td>r = 0</td><td>+5</td></tr></table>"
                + row.format(note="no fraction below 40 %"))
    p = content_problems(bad, "generated/06_scheduler_comparison", table_i=False)
    assert any(x.startswith("says \"at Table I's system\"") for x in p)
    assert [x.split(" without")[0] for x in p if "without 'paper'" in x] == ["'Fig. 7'"]   # not the book's 10.1
    landing = found("<figure><img src='x.svg' width='10' height='10'><figcaption><p><span class='caption-number'>Fig. 1 "
                    "</span><span class='caption-text'>The paper’s claims against ours.</span></p></figcaption></figure>"
                    "<p>As Fig. 1 shows.</p>")
    assert [x.split(" without")[0] for x in content_problems(landing, INTRO, True) if "without 'paper'" in x] == ["'Fig. 1'"]
    assert any("names no profile and cost" in x for x in p)
    assert any("constant −5 is in no table cell" in x for x in p)
    assert any("without its own verdict" in x for x in p)
    good = found("<p>The schedulers at this build’s system (the paper’s Fig. 7; Paper Fig. 8; book Fig. 6.1).</p>"
                 "<p>The totals differ by a constant +5 parameters.</p><table><tr><td>r = 0</td><td>+5</td></tr></table>"
                 + row.format(note="tested at profile full: 695 jobs, 65.0 core-hours still to run"))
    assert not content_problems({**good, "admonitions": ["This page’s verdict — smoke profile"]},
                                "generated/06_scheduler_comparison", table_i=False)
    # At Table I's system the words are true.
    assert not any(x.startswith("says") for x in content_problems(bad, "generated/06_x", table_i=True))

    both = {"text": "The studies run at smaller budgets than the main comparison. The studies run at the main "
                    "comparison’s budgets (no overrides).".replace("’", "'"), "admonitions": ["This page’s verdict"]}
    assert any("says both" in x for x in content_problems(both, "generated/05_dataset_quality", True))

    landing = "Built at profile smoke (CPU family AVX2, decision transformers in fp32)."
    p = content_problems({"text": landing, "admonitions": []}, INTRO, True)
    assert {x.split("name ")[-1] for x in p} == {"the CPU cores", "the CPU family", "the seeds",
                                                 "the evaluation episodes", "the backbone and its depth"}
    landing += (" Machine: 2 CPU cores of family AVX2. The main comparison trains 2 seeds (0, 1); every model is "
                "scored on 2 fixed evaluation episodes. Backbone: SmolLM2-135M-Instruct, its first 1 of 30 layers.")
    assert not content_problems({"text": landing, "admonitions": []}, INTRO, True)

    repro = {"text": "Rebuild: make book PROFILE=smoke", "admonitions": []}
    assert len(content_problems(repro, "generated/reproducibility", True)) == 4



def test_the_reference_and_intro_checks_catch_what_they_look_for(tmp_path):
    """An unresolved cross-reference on any page, a chapter number typed or linked to another page,
    and a number of the landing page that is not the build's profile's or results' each fail, read by
    the browser from a page built to have them, and pass once the page is mended."""
    from uavdc_core import load_profile
    from uavdc_core.learn.crdt import DTConfig

    found = page_reader(tmp_path)

    raw = found("<p>Stitching is in tbl-p03-paired; the probe in <span>fig-p03-sac-n</span>; "
                "and {numref}`tbl-p03-ask`.</p>")
    assert len([x for x in content_problems(raw, "generated/03_offline_comparison", True)
                if x.startswith("an unresolved cross-reference")]) == 4  # the role and its label
    assert not [x for x in content_problems(found("<p>Stitching is in Table 3.7 (tbl_p03 is no label).</p>"),
                                            "generated/03_offline_comparison", True) if "unresolved" in x]

    chapters = toc_pages(ROOT)[1:]
    azimuth = chapters.index("generated/04_system_settings_omega_max") + 1
    bad = found(f"<p>The studies of chapters 4–8; <a href='06_scheduler_comparison.html'>chapter {azimuth}</a> "
                "flies the main comparison's LLM-CRDT.</p>")
    p = chapter_problems(bad, chapters)
    assert any("leads to generated/06_scheduler_comparison" in x for x in p)
    assert {x.split(" is named")[0] for x in p if "without a link" in x} == {"chapter 4", "chapter 8"}
    first, last = (chapters.index(f"generated/{x}") + 1 for x in ("04_system_settings_n_devices", "08_context_and_backbone"))
    good = found(f"<p>The studies of chapters <a href='04_system_settings_n_devices.html'>{first}</a>–"
                 f"<a href='08_context_and_backbone.html'>{last}</a>; <a href='06_scheduler_comparison.html#x'>chapter "
                 f"{chapters.index('generated/06_scheduler_comparison') + 1}</a> flies it.</p>")
    assert not chapter_problems(good, chapters)

    results = {"methods": {"sac_n": {"mean": 0.2909, "low": -0.32, "high": 0.90}},
               "reference": {"random": {"mean": 0.1651, "low": 0.02, "high": 0.31}}}
    static = found("<p>DT is trained 1600 steps, LLM-DT and LLM-CRDT 3200. SAC-N stays below the random policy "
                   "at every budget. The normalised form of the critic term (<code>dt.lam_mode: normalised</code>).</p>")
    p = intro_problems(static, "smoke", results)
    assert any("does not state the DT family's step budgets" in x for x in p)
    assert any("does not set SAC-N beside the random policy" in x for x in p)
    assert any("stays below the random policy where" in x for x in p)
    assert any("says lam_mode normalised, the profile literal" in x for x in p)
    wrong = found("<p>At this build DT trains 1,600 steps, LLM-DT 3,200 and LLM-CRDT 3,200. At this build SAC-N "
                  "scores 0.280 ± 0.611 MB/J and the random policy 0.165 ± 0.145 MB/J.</p>")
    p = intro_problems(wrong, "smoke", results)
    assert any("step budgets ('1,600', '3,200', '3,200') are not the profile's" in x for x in p)
    assert any("SAC-N and random ('0.280', '0.165') are not page 03's ('0.291', '0.165')" in x for x in p)
    steps = [f"{load_profile('smoke').section('dt', DTConfig, variant=m).steps:,}" for m in ("dt", "llm_dt", "llm_crdt")]
    mended = found(f"<p>At this build DT trains {steps[0]} steps, LLM-DT {steps[1]} and LLM-CRDT {steps[2]}. At this "
                   "build SAC-N scores 0.291 ± 0.611 MB/J and the random policy 0.165 ± 0.145 MB/J: the two intervals "
                   "overlap. The form of the critic term (<code>dt.lam_mode</code>: literal at this build).</p>")
    assert not intro_problems(mended, "smoke", results)


def test_the_findings_and_summary_figure_checks_catch_what_they_look_for(tmp_path):
    """A page with claims that does not end with "What this page found", or gives a verdict other
    than the claims page's, and a landing page without its summary figure, or with one that does not
    load, each fail, read by the browser from a page built to have them, and pass once mended."""
    found = page_reader(tmp_path)
    page = "generated/06_scheduler_comparison"
    claim = "The optimal scheduler beats the baselines (by up to 55 %)"
    claims = {"rows": [{"page": "06_scheduler_comparison", "claim": claim, "verdict": "inconclusive"},
                       {"page": "06_scheduler_comparison", "claim": "context", "verdict": "measured"}]}
    section = "<h2>9.5. What this page found</h2><ul><li><strong>{c}</strong> — {v}: our gain +1.0 %.</li></ul>"
    missing = found("<h1>Schedulers</h1><h2>Algorithm 1</h2><p>The optimal scheduler.</p>")
    assert any("does not end with a 'What this page found' section" in x for x in findings_problems(missing, page, claims))
    last = found(section.format(c=claim, v="inconclusive") + "<h2>Afterwards</h2>")
    assert any("does not end with" in x for x in findings_problems(last, page, claims))
    wrong = found("<h1>Schedulers</h1>" + section.format(c=claim, v="held"))
    assert any("says 'held'" in x for x in findings_problems(wrong, page, claims))
    other = found("<h1>Schedulers</h1>" + section.format(c="Another claim", v="inconclusive"))
    assert any("does not give the claim" in x for x in findings_problems(other, page, claims))
    good = found("<h1>Schedulers</h1>" + section.format(c=claim, v="inconclusive"))
    assert not findings_problems(good, page, claims)
    # a chapter without claims still ends with what it found (page 02 and the claims page had none)
    assert any("the chapter does not end with" in x for x in findings_problems(missing, "generated/02_x", claims))
    assert not findings_problems(good, "generated/02_x", claims)
    assert not findings_problems(missing, "generated/reproducibility", claims)   # not a chapter
    # a claim with an apostrophe, curled on the page by smartquotes; and the longer of two verdicts
    # that share their start
    quoted = {"rows": [{"page": "06_scheduler_comparison", "claim": "The slot's matching", "verdict": NO_EFFECT}]}
    curled = found("<h1>Schedulers</h1>" + section.format(c="The slot\u2019s matching", v=NO_EFFECT))
    assert not findings_problems(curled, page, quoted)
    assert any("says 'did not hold'" in x for x in findings_problems(
        found("<h1>Schedulers</h1>" + section.format(c="The slot\u2019s matching", v="did not hold")), page, quoted))

    assert forest_problems(found("<p>No figure.</p>")) == ["the landing page has no summary figure (forest.svg)"]
    broken = found("<figure><img src='forest.svg'><figcaption>Fig. 1</figcaption></figure>")
    assert any("did not load or has no size" in x for x in forest_problems(broken))
    (tmp_path / "forest.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg' width='200' height='100'>"
                                         "<rect width='200' height='100' fill='grey'/></svg>")
    assert not forest_problems(found("<figure><img src='forest.svg'><figcaption>Fig. 1</figcaption></figure>"))


def _claims_table(*rows: tuple[str, str, str, str, str, str]) -> str:
    """A claims table as the book renders it: (claim, its link, the paper, ours, verdict, note) per row."""
    body = "".join(f"<tr><td><a href='{href}'>{claim}</a></td><td>{paper}</td><td>{ours}</td><td>{verdict}</td>"
                   f"<td>{note}</td></tr>" for claim, href, paper, ours, verdict, note in rows)
    head = "".join(f"<th>{h}</th>" for h in CLAIMS_HEADER)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def test_the_ceiling_audit_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 1: a number the audit rules out only as a mean, said to be out of reach of any
    flight, a sweeping "no flight can reach" that names no number, a wrong count, or an audit row
    whose note says more or less than its results, each fail; the build's own wording passes."""
    from uavdc_core.report.audit import MEAN_OF_EPISODES, SINGLE_EPISODE

    found = page_reader(tmp_path)
    r32, r24, r0 = (f"LLM-CRDT, LoRA rank r = {r} (Table II)" for r in (32, 24, 0))
    claims = {"rows": [{"claim": f"Ceiling audit: {w}", "page": "01_system_model", "above_ceiling": a}
                       for w, a in ((r32, SINGLE_EPISODE), (r24, MEAN_OF_EPISODES), (r0, ""))]}
    bad = found(f"<p>A finding about the paper itself. 2 of the efficiencies the paper reports lie above the ceiling "
                f"of its own Table I system ({r32}; {r24}): no flight of that system can reach them. The paper’s "
                "Table II numbers are out of reach of any flight.</p>")
    p = ceiling_audit_problems(bad, INTRO, claims)
    assert any(f"puts {r24!r} out of reach of any flight" in x for x in p)
    assert not any(f"puts {r32!r}" in x for x in p)
    assert any("without naming which" in x for x in p)
    assert any("says 2 of the paper's efficiencies" in x for x in p)
    assert any("does not give the ceiling audit's finding" in x for x in ceiling_audit_problems(
        found("<p>The paper’s numbers.</p>"), INTRO, claims))
    good = found(f"<p>A finding about the paper itself. 1 of the efficiencies the paper reports lies above the "
                 f"efficiency ceiling of all but 3.5 % of the episodes its own Table I system draws ({r32}: 2.4632 "
                 "MB/J): fewer than 5 % of single draws of its data reach it: ruled out at the one-sided 5 % level "
                 "even for a single draw. "
                 f"{r24} lies above the expected ceiling too, but 38.0 % of single draws reach it, 5 % or more: ruled "
                 "out only as a mean over enough episodes.</p>")
    assert not ceiling_audit_problems(good, INTRO, claims)

    single = "1.80 per-episode SDs above the expected ceiling: it rules the number out even for a single episode"
    mean = "0.31 per-episode SDs above the expected ceiling; a mean over 30 or more episodes has one this high"
    below = "below the expected ceiling: it rules nothing out"
    row = lambda w, note: (f"Ceiling audit: {w}", "01_system_model.html#ceiling", "2.4 MB/J", "103.5 %",  # noqa: E731
                           "measured", note)
    wrong = found(_claims_table(row(r32, mean), row(r24, single), row(r0, "0.5 per-episode SDs above it")))
    p = ceiling_audit_problems(wrong, CLAIMS_PAGE, claims)
    assert any(f"{r32!r} (above the ceiling for {SINGLE_EPISODE!r}) does not say" in x for x in p)
    assert any(f"{r24!r} (above the ceiling for {MEAN_OF_EPISODES!r}) says" in x for x in p)
    assert any(f"{r24!r} does not say it rules out only a mean" in x for x in p)
    assert any(f"{r0!r} is below the expected ceiling" in x for x in p)
    assert not ceiling_audit_problems(found(_claims_table(row(r32, single), row(r24, mean), row(r0, below))),
                                      CLAIMS_PAGE, claims)


def test_the_up_to_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 2: a bare "up to 156.2 %" in our columns fails; with our range over every
    point beside it, it passes; the paper's "up to" in the claim and the paper's columns is its own."""
    found = page_reader(tmp_path)
    claim = ("LLM-CRDT up to 36.7 % more efficient than DT (the abstract)", "#", "up to 36.7 % (the abstract)")
    bad = found(_claims_table((*claim, "the device-count sweep, LLM-CRDT over DT per seed: up to 156.2 % (N = 20), "
                                       "2 points; the paper’s 29.5 % lies below our interval", "held",
                               "per point: above 1 (of 2 points); up to +12.0 % over SAC")))
    p = up_to_problems(bad)
    assert [x.split(" without")[0].split(": ")[-1] for x in p] == ["ours says 'up to 156.2 %'",
                                                                    "note says 'up to +12.0 %'"]
    good = found(_claims_table((*claim, "the device-count sweep, LLM-CRDT over DT per seed: up to 164.8 %, from −9.0 % "
                                        "(N = 10) to +164.8 % (N = 20), 2 points", "held", "per point: above 1, below 1")))
    assert not up_to_problems(good)


def test_the_scheduler_findings_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 6: page 06 without Algorithm 1's gap to each baseline, with a sign its
    results do not have, with an unsigned largest gain, or without the contention on LLM-CRDT's own
    flights fails; the build's wording passes."""
    found = page_reader(tmp_path)
    r06 = {"table_i_paired": {"llm_crdt": {s: {"gain_pct": {"mean": g, "ci95": 1.0}} for s, g in
                                           (("random", 13.53), ("data_aware", -6.11), ("gain_aware", 0.01))}},
           "rb_contention_llm_crdt": {"share_contended": 0.0}}
    hidden = found("<p>Algorithm 1 gains 3.5 % over random and 0.1 % over remaining-data-aware.</p>"
                   "<p>The largest gain of Algorithm 1 over a baseline scheduler: 2.4 %.</p>")
    p = scheduler_findings_problems(hidden, SCHEDULER_PAGE, r06)
    assert sum("does not say whether Algorithm 1 lies above or below" in x for x in p) == 3
    assert any("largest gain without its sign" in x for x in p)
    assert any("does not count the RB contention along LLM-CRDT's own flights" in x for x in p)
    said = ("<p>With LLM-CRDT flying, Algorithm 1 against each baseline: over random: <strong>above</strong> (+0.006 MB/J), "
            "over remaining-data-aware: <strong>{data}</strong> (+0.001 MB/J), over channel-gain-aware: <strong>within ±5 "
            "%</strong> (+0.000 MB/J).</p><p>Along LLM-CRDT’s own flights (160 slots) a slot covers 0.4 on "
            "average; more than M compete in <strong>{share} %</strong> of them.</p><p>Over random +0.1 to +2.4 % "
            "(above it at every value). The largest gain of Algorithm 1 over a baseline scheduler: <strong>+2.4 "
            "%</strong>.</p>")
    p = scheduler_findings_problems(found(said.format(data="above", share="5.0")), SCHEDULER_PAGE, r06)
    assert any("is above over remaining-data-aware, its results below" in x for x in p)
    assert any("compete in 5.0 % of LLM-CRDT's slots, its results 0.0 %" in x for x in p) and len(p) == 2
    good = found(said.format(data="below", share="0.0"))
    assert not scheduler_findings_problems(good, SCHEDULER_PAGE, r06)
    assert not scheduler_findings_problems(hidden, "generated/05_dataset_quality", r06)  # page 06's own check


def test_the_rules_table_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 8: a claims page without its rules table, or with one that does not say what
    ± and "at plateau" mean or leaves a verdict out, fails; a full table passes."""
    from uavdc_core.report.verdicts import NOT_TESTED

    found = page_reader(tmp_path)
    assert rules_table_problems(found("<p>Verdicts.</p>"), CLAIMS_PAGE) == [
        "the claims page has no rules table (columns rule or verdict | meaning)"]
    head = "<table><tr><th>rule or verdict</th><th>meaning</th></tr>{}</table>"
    tr = "<tr><td>{}</td><td>{}</td></tr>".format
    verdicts = "".join(tr("not tested" if v == NOT_TESTED else v, "what it means") for v in VERDICTS[1:])
    thin = found(head.format(tr("the ± of every row", "a 95 % interval") + verdicts))
    p = rules_table_problems(thin, CLAIMS_PAGE)
    assert {x.split("say ")[-1] for x in p if "does not say" in x} == {repr(w) for w in RULES_WORDS}
    assert any("no row for the verdict 'held'" in x for x in p)
    full = found(head.format(
        tr("the ± of every row", "a 95 % Student-t half-width over the n training seeds, t × s / √n with n − 1 degrees "
                                 "of freedom") + tr("held", "every comparison goes its way") + verdicts
        + tr("“at plateau” (the budget check)", "the change from half to full budget lies inside ±5 %")
        + tr("“critics undetermined”", "the same test on LLM-CRDT’s critics")))
    assert not rules_table_problems(full, CLAIMS_PAGE)


def test_the_row_page_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 9: a claims row that links to another page than the claims page places it on,
    or whose note judges the sweep of another page, fails; the sweeps it shows "for comparison, not
    judged by this row" do not."""
    found = page_reader(tmp_path)
    abstract = "LLM-CRDT up to 36.7 % more efficient than DT (the abstract)"
    claims = {"rows": [{"claim": abstract, "page": "04_system_settings_omega_max"}]}
    ours = ("the azimuth sweep (paper Fig. 5 (c)), LLM-CRDT over DT per seed: from +47.5 % (ω_max = 0.8) to +194.0 % "
            "(ω_max = 1.0); the device-count sweep (paper Fig. 5 (a)) (for comparison, not judged by this row): from "
            "+194.0 % (N = 20) to "
            "+215.1 % (N = 10)")
    note = "not at plateau in the {} sweep (paper Fig. 5 ({})): LLM-CRDT, DT"
    row = lambda href, sweep, panel: (abstract, href, "36.7 %", ours, "not tested",  # noqa: E731
                                      note.format(sweep, panel))
    judged_elsewhere = found(_claims_table(row("04_system_settings_omega_max.html", "device-count", "a")))
    assert row_page_problems(judged_elsewhere, CLAIMS_PAGE, claims) == [
        f"{abstract!r} sits on generated/04_system_settings_omega_max but its note judges the device-count sweep, on "
        "generated/04_system_settings_n_devices"]
    placed_elsewhere = found(_claims_table(row("04_system_settings_n_devices.html", "device-count", "a")))
    p = row_page_problems(placed_elsewhere, CLAIMS_PAGE, claims)
    assert any("links to generated/04_system_settings_n_devices, the claims page places it on generated/04_system_"
               "settings_omega_max" in x for x in p)
    assert any("its ours judges the azimuth sweep" in x for x in p)
    good = found(_claims_table(row("04_system_settings_omega_max.html", "azimuth", "c")))
    assert not row_page_problems(good, CLAIMS_PAGE, claims)
    on_its_page = found(_claims_table(row("#", "azimuth", "c")))   # a study page's own verdict table
    assert not row_page_problems(on_its_page, "generated/04_system_settings_omega_max", claims)
    # a clause that says its sweeps are shown, not judged, judges none of them (review 15, B15-12's links)
    pointed = ("LLM-CRDT 0.250 vs SAC 0.270 MB/J; across the sweeps, below on every seed at ω_max = 0.8 rad, on the "
               "azimuth sweep and the height sweep pages (shown there, not judged in this row); LLM-CRDT − LLM-DT +0.000")
    main = {"rows": [{"claim": "LLM-CRDT beats every benchmark", "page": "03_offline_comparison"}]}
    shown = found(_claims_table(("LLM-CRDT beats every benchmark", "03_offline_comparison.html", "yes", pointed,
                                 "held", "")))
    assert not row_page_problems(shown, CLAIMS_PAGE, main)
    judged = found(_claims_table(("LLM-CRDT beats every benchmark", "03_offline_comparison.html", "yes",
                                  pointed.replace(" (shown there, not judged in this row)", ""), "held", "")))
    assert len(row_page_problems(judged, CLAIMS_PAGE, main)) == 2   # the azimuth and the height sweep
    assert row_page_problems(on_its_page, "generated/04_system_settings_height", claims)


def test_the_fold_check_catches_a_long_chain_without_its_lead(tmp_path):
    """Review 17, B17-3: a claims row's long "ours" chain fails unless it opens with its lead and folds the rest; the
    page's script opens the fold, so the other checks read the whole chain."""
    found = page_reader(tmp_path)
    chain = "; ".join(f"LLM-CRDT − LLM-DT at N = {n} paired +0.000 ± 0.001 MB/J: within ±5 %" for n in range(10, 20))
    row = lambda ours: ("LLM-CRDT over DT across device counts", "#", "29.5 %", ours, "not tested", "")  # noqa: E731
    long = found(_claims_table(row(chain)))
    assert len(chain) > LONG_CELL and fold_problems(long)
    folded = found(_claims_table(row(f"the lead <details><summary>{FULL_READING}</summary>{chain}</details>")))
    assert not fold_problems(folded)
    assert "N = 19 paired" in table_rows(folded, CLAIMS_HEADER)[0]["ours"]   # read open
    assert not fold_problems(found(_claims_table(row(chain[:300]))))


def test_the_parameter_count_check_catches_what_it_looks_for(tmp_path):
    """Issue 32, class 10: a decision transformer counted with its backbone's token-embedding table
    (page 03's "31,906,947 trainable (100 %)", page 07's parameters used and its full fine-tuning's
    share, page 08's "32M parameters" for one block) fails; the counts without it pass."""
    found = page_reader(tmp_path)
    backbone = {"name": "smollm2", "n_layers": 1}
    r03 = {"backbone": backbone, "methods": {"dt": {"n_trainable": 3_595_395, "n_total": 3_595_395},
                                             "llm_dt": {"n_trainable": 116_163, "n_total": 3_656_835}}}
    r07 = {"backbone": backbone, "trained_counts": {"0": {"backbone": 31_852_224, "token_embeddings": 28_311_552}},
           "efficiency": {"0": {"n_total": 3_618_053}, "full": {"n_total": 3_618_053}}}
    params = ("<p>{caption}</p><table><tr><th>method</th><th>trainable</th><th>total</th><th>trainable (%)</th></tr>"
              "<tr><td>BC</td><td>7,107</td><td>7,107</td><td>100.00</td></tr>"
              "<tr><td>DT</td><td>{dt}</td><td>{dt}</td><td>100.00</td></tr>"
              "<tr><td>LLM-DT</td><td>116,163</td><td>3,656,835</td><td>3.18</td></tr></table>")
    p = parameter_count_problems(found(params.format(caption="Parameters of each trained model.", dt="31,906,947")),
                                 "generated/03_offline_comparison", r03, r07)
    assert {x.split(" 31,906,947")[0] for x in p if "counts the token-embedding table" in x} == {
        "DT's trainable count", "DT's total count"}
    assert any("is not the results' 3,595,395" in x for x in p)
    assert any("does not say that a decision transformer's total leaves out" in x for x in p)
    said = "A decision transformer’s total leaves out its backbone’s token-embedding table, which it never reads."
    assert not parameter_count_problems(found(params.format(caption=said, dt="3,595,395")),
                                        "generated/03_offline_comparison", r03, r07)

    ranks = ("<table><tr><th>rank</th><th>ours (MB/J)</th><th>params used</th><th>trainable (% of used)</th></tr>"
             "<tr><td>r = 0</td><td>0.294 ± 0.236</td><td>{used}</td><td>2.14</td></tr><tr><td>full fine-tuning</td>"
             "<td>0.078 ± 0.485</td><td>3,618,053</td><td>{share}</td></tr></table>")
    p = parameter_count_problems(found(ranks.format(used="31,929,605", share="11.33")), "generated/07_lora_rank",
                                 r03, r07)
    assert any(x.startswith("rank r = 0's parameters used 31,929,605 counts the token-embedding table") for x in p)
    assert any("full fine-tuning trains 11.33 %" in x for x in p)
    assert not parameter_count_problems(found(ranks.format(used="3,618,053", share="100.00")),
                                        "generated/07_lora_rank", r03, r07)

    text = ("<p>SmolLM2-135M cut to its first {} of its 30 layers (not counting its token-embedding table of 28.3M, "
            "which the DT never reads).</p>").format
    head = "".join(f"<th>{h}</th>" for h in ("backbone", "#params, ours", "#layers", "hidden size", "#heads",
                                               "weights here", "#params, the paper"))
    row = ("<tr><td>SmolLM2, its first {2} (of 30): pre-trained, frozen and LoRA-adapted</td><td>{1}M</td><td>{0}</td>"
           "<td>576</td><td>9</td><td>yes</td><td>–</td></tr>").format
    first = {1: "layer", 2: "2 layers"}
    cuts = lambda a, b: f"<table><tr>{head}</tr>{row(1, a, first[1])}{row(2, b, first[2])}</table>"  # noqa: E731
    page08 = "generated/08_context_and_backbone"
    p = parameter_count_problems(found(text("layer (32M parameters) or 2 layers (35.4M parameters)") + cuts(32, 35)), page08,
                                 r03, r07)
    assert any(x.startswith("page 08's text counts the token-embedding table") for x in p)
    assert any(x.startswith("page 08's backbone table counts the token-embedding table") for x in p)
    assert any(x.startswith("'32M parameters': the trained backbone's count with its token-embedding table") for x in p)
    one = found(text("layer (3.5M parameters)") + f"<table><tr>{head}</tr>{row(1, 32, first[1])}</table>")   # one depth
    assert [x.split(" for 1")[0] for x in parameter_count_problems(one, page08, r03, r07)] == [
        "page 08's backbone table gives 32M"]
    assert any("does not give the cut backbones' sizes" in x for x in parameter_count_problems(
        found("<p>SmolLM2-135M cut to its first 1 or 2 of 30 layers.</p>" + cuts(3.5, 7.1)), page08, r03, r07))
    good = found(text("layer (3.5M parameters) or 2 layers (7.1M parameters)") + cuts(3.5, 7.1))
    assert not parameter_count_problems(good, page08, r03, r07)

def test_the_figure_and_wording_checks_catch_what_they_look_for(tmp_path):
    """Issue 32, class 11: a figure with cut error bars whose caption does not say so (or miscounts
    them), "this build runs this build's system", "SmolLM2, 1 layers", and one long note said in
    more than three rows of a page each fail; the mended page passes."""
    from uavdc_core.report.panel_scale import CUT_GID

    found = page_reader(tmp_path)
    mark = f"<g id='{CUT_GID}'><path d='M 0 -3 L -3 3 L 3 3 z'/></g>".replace("'", '"')
    (tmp_path / "cut.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg' width='200' height='100'>"
                                      f"<rect width='200' height='100' fill='grey'/>{mark}{mark}</svg>")
    (tmp_path / "whole.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg' width='200' height='100'>"
                                        "<rect width='200' height='100' fill='grey'/></svg>")
    figure = "<figure><img src='{}' width='200' height='100'><figcaption><p>Fig. 3.1 {}</p></figcaption></figure>".format
    silent = found(figure("cut.svg", "Energy efficiency of each method.") + figure("whole.svg", "Training curves."))
    assert [x.split(" are cut")[0] for x in cut_caption_problems(silent, tmp_path)] == ["2 error bar(s) of cut.svg"]
    said = "Energy efficiency. {} error bars reach above the panel and are cut at its top (marked ▲)."
    miscounted = found(figure("cut.svg", said.format(3)))
    assert cut_caption_problems(miscounted, tmp_path) == [
        "the caption of cut.svg says 3 error bar(s) are cut, the figure marks 2"]
    assert not cut_caption_problems(found(figure("cut.svg", said.format(2)) + figure("whole.svg", "Curves.")), tmp_path)

    cost = ("tested at profile full (695 jobs, 65.0 core-hours): the jobs and core-hours that the profile’s whole book "
            "still has to run in this cache, as uavdc jobs plan --profile full prints them, counting every page of the "
            "book and not only the jobs this claim needs")
    assert len(cost) > LONG_NOTE
    note = f"not at plateau in the main comparison: DT; {cost}"
    rows = [(f"Claim {i}", "#", "yes", "–", "not tested", note) for i in range(NOTE_REPEATS + 1)]
    bad = found("<p>This caption says this build runs this build’s system; the legend says SmolLM2, 1 layers; the "
                "banner says its first 1 or 2 layers (of 30).</p>" + _claims_table(*rows))
    p = wording_problems(bad)
    assert {x.split(":")[0] for x in p if not x.startswith("a note")} == {
        "\"this build runs this build's system\"", "'1 layers'", "'first 1 or 2 layers'"}
    assert [x.split(":")[0] for x in p if x.startswith("a note")] == [f"a note of {len(note)} characters said in 4 rows"]
    other = [(f"Claim {i}", "#", "yes", "–", "not tested", f"not at plateau in the dataset study: BC (at {i} %); {cost}")
             for i in range(NOTE_REPEATS + 1)]   # notes that differ, the long clause they share repeated
    assert [x.split(":")[0] for x in wording_problems(found(_claims_table(*other))) if x.startswith("a note")] == [
        f"a note of {len(cost)} characters said in 4 rows"]
    good = found("<p>This caption names this build’s system once; the legend says SmolLM2, 1 layer and SmolLM2, 2 "
                 "layers, of 11 layers; its first layer or first 2 layers (of 30).</p>" + _claims_table(*rows[:NOTE_REPEATS]))
    assert not wording_problems(good)
    names = ["the untrained SAC actor", "SAC untrained (step 0)", "the untrained SAC's 0.307", "an untrained actor flew it",
             "SAC's actor before any update", "the untrained policy",   # review 22's names of one agent (B22-4)
             "a gain of +0.3 ± 11.5 % over",                            # and the old form of a gain (B21-1)
             "in % ((the ratio of the means over training seeds − 1) × 100)"]   # and of its formula (B25-1)
    assert [len(wording_problems(found(f"<p>Against {n}.</p>"))) for n in names] == [1] * len(names)
    assert not wording_problems(found("<p>Against the untrained SAC agent (step 0: its actor before any update); "
                                      "untrained TD3 agent (step 0), the untrained SAC agent's 0.307; +0.3 % (−11.2 to "
                                      "+11.8 %) over it, within ±5 %; 0.307 ± 0.172 MB/J.</p>"))


def test_the_minus_sign_check_catches_what_it_looks_for(tmp_path):
    """Review 6, item 19: a hyphen-minus as a sign in the text (an interval, a target, an action
    box) and in a table's cells (a per-seed column) fails, each once; ranges, dates, names with a
    number ("GPT-2", "seed-0"), an exponent, a label, code, a cell's output and math do not; the
    mended page passes."""
    found = page_reader(tmp_path)
    bad = found("<p>95 % interval -7.9 to +12.7 % (target -3), actions in [-1, 1]</p>"
                "<table><tr><th>per seed</th><th>mean</th></tr><tr><td>-0.208, +0.1</td><td>−0.211 ± 0.034</td></tr>"
                "<tr><td>-.5</td><td>0.1</td></tr></table>")
    assert [x.split("'")[1] for x in minus_sign_problems(bad)] == ["-7.9", "-3", "-1", "-0.208", "-.5"]
    fine = ("<p>Figs. 4-6, 5-10 slots, 2024-01-02, GPT-2 and SmolLM2-135M, the seed-0 dataset, 8.79e-04, "
            "tbl-p04-a, <code>--profile -1</code></p><pre>x = -1</pre><div class='cell_input'><p>y = -2</p></div>"
            "<span class='math notranslate nohighlight'>\\(-1 \\le a \\le 1\\)</span>"
            "<table><tr><td>−7.9 to +12.7 %</td><td>−0.208, −0.213</td></tr></table>")
    assert not minus_sign_problems(found(fine)), minus_sign_problems(found(fine))


def _forest_svg(path: Path, data_gain: float, other: str) -> None:
    """The landing page's summary figure, drawn by the build's own code, with two rows: LLM-CRDT over the
    benchmarks at D_max = 20 MB at ``data_gain`` %, and Algorithm 1 over random, its label giving
    ``other`` for the remaining-data-aware baseline."""
    from matplotlib.figure import Figure
    from uavdc_core.report.forest import ForestRow, plot_forest
    from uavdc_core.report.verdicts import NOT_TESTED

    rows = [ForestRow("c1", "LLM-CRDT over the benchmarks, data amount", "04_system_settings_d_max", "D_max = 20 MB",
                      {"mean": data_gain, "ci95": 40.0, "low": data_gain - 40, "high": data_gain + 40, "n": 2}, 25.0,
                      NOT_TESTED),
            ForestRow("c2", "Algorithm 1 over a baseline scheduler", "06_scheduler_comparison",
                      f"over random; over remaining-data-aware {other}", {"mean": 2.4, "ci95": 10.0, "low": -7.6,
                                                                           "high": 12.4, "n": 2}, 55.0, NOT_TESTED)]
    fig = Figure(figsize=(6.5, 2.4))
    plot_forest(fig.add_subplot(), rows)
    fig.savefig(path)


def test_the_gain_sign_check_catches_what_it_looks_for(tmp_path):
    """Review 4, item 3: a gain shown as +3.1 % (a mean of per-seed ratios) where the pair's paired
    difference is below zero fails, in a claims row (the main comparison, a sweep's points, a seed, a
    scheduler, a LoRA rank) and in the landing page's summary figure (its dot, its label, its caption);
    the same rows with the paired difference's sign pass, and ±0.0 is not judged."""
    found = page_reader(tmp_path)
    crdt, sac = {"mean": 0.250, "values": [0.141, 0.358]}, {"mean": 0.270, "values": [0.320, 0.220]}   # −0.179, +0.138
    results = {"03_offline_comparison": {"methods": {"llm_crdt": crdt, "sac": sac}},
               "04_system_settings_d_max": {"methods": {"llm_crdt": {"20.0": crdt, "30.0": crdt},
                                                        "sac": {"20.0": sac, "30.0": sac},
                                                        "dt": {"20.0": {"mean": 0.09, "values": [0.05, 0.13]}}}},
               "06_scheduler_comparison": {"table_i_paired": {"llm_crdt": {
                   "random": {"difference": {"values": [0.008, 0.004]}},
                   "data_aware": {"difference": {"values": [0.001, 0.002]}}}}},
               "07_lora_rank": {"efficiency": {"0": {"values": [0.28, 0.31]}, "full": {"values": [0.12, 0.04]}}}}
    ours = ("LLM-CRDT 0.250 ± 1.382 vs the strongest other method (SAC) 0.270 ± 0.626 MB/J, the paired gain {g} % (95 % interval "
            "−100.0 to +735.6 %); per seed −55.9 %, {s} %",
            "the data-amount sweep (paper Fig. 5 (b)), LLM-CRDT over the strongest other method at each point (SAC at "
            "D_max = 20 MB, SAC at D_max = 30 MB), paired by seed: from {g30} % (D_max = 30 MB) to {g} % "
            "(D_max = 20 MB), 2 points; the paper’s 25 % lies inside our 95 % interval at D_max = 20 MB (−100.0 to "
            "+735.6 %); per seed −55.9 %, {s} %",
            "LLM-CRDT flying, Algorithm 1’s gain per seed: {r} ± 10.3 % over random, +0.0 ± 11.5 % over "
            "remaining-data-aware",
            "per seed over r = 0, against the paper’s gain over r = 0 (its Table II, GPT-2): full fine-tuning: {f} % "
            "(95 % interval −100.0 to +171.6 %)")
    caption = ("<figure><img src='forest.svg'><figcaption><p>Fig. 1 Our paired gains. Cut at the axis (arrow): "
               "LLM-CRDT over the benchmarks, data amount: {g} % (95 % interval −100.0 to +735.6 %).</p></figcaption>"
               "</figure>")

    def page(g: str, g30: str, s: str, r: str, f: str, other: str) -> dict:
        _forest_svg(tmp_path / "forest.svg", _number(g), other)
        rows = [(f"Claim {i}", "#", "yes", o.format(g=g, g30=g30, s=s, r=r, f=f), "not tested", "") for i, o in
                enumerate(ours)]
        return found(caption.format(g=g) + _claims_table(*rows))

    bad = gain_sign_problems(page("+3.1", "+2.2", "−62.2", "−2.4", "+73.7", "−0.3 %"), INTRO, tmp_path, results)
    assert {x.split(":")[0] for x in bad} == {
        "LLM-CRDT over SAC", "per seed LLM-CRDT over SAC", "+3.1 % (D_max = 20) over SAC",
        "+2.2 % (D_max = 30) over SAC",
        "per seed at D_max = 20, seed 1", "Algorithm 1 over random", "full fine-tuning over r = 0",
        "the summary figure's dot for 'LLM-CRDT over the benchmarks, data amount\\n(D_max = 20 MB)",
        "the summary figure's label 'Algorithm 1 over a baseline scheduler\\n(over random; over remaining-data-aware "
        "−0.3 %)", "the summary figure's caption"}, bad
    assert bad[0].endswith("its sign is not the paired difference's (-0.0205 MB/J, per seed -0.1790, +0.1380)")
    good = page("−7.6", "−8.2", "+62.2", "+2.4", "−73.7", "+0.3 %")
    assert not gain_sign_problems(good, INTRO, tmp_path, results)
    assert len(stated_gains(table_rows(good, CLAIMS_HEADER)[1]["ours"], results)) == 4   # every gain of the row read


def test_every_baseline_of_the_scheduler_row_is_read():
    """The scheduler row gives Algorithm 1's paired gain over each baseline in a clause of its own
    ("; " between them, as the claims page writes it since review 11): the gain check reads all three,
    not only the first, and judges a wrong sign on the second."""
    def paired(*values):
        return {"difference": {"values": list(values)}}
    results = {"06_scheduler_comparison": {"table_i_paired": {"llm_crdt": {
        "random": paired(0.008, 0.004), "data_aware": paired(0.001, 0.002), "gain_aware": paired(-0.001, -0.002)}}}}
    ours = ("Algorithm 1’s paired gain: +2.4 ± 10.3 % over random: undecided, per seed +5.95 %, +1.12 %: above on 1 "
            "of 2 seeds; {d} ± 11.5 % over remaining-data-aware: undecided, per seed −1.07 %, +0.84 %: level on every "
            "seed (each seed's own gain inside ±5 %); −0.3 ± 11.5 % over channel-gain-aware: undecided; the paper’s 55 % lies above "
            "our 95 % interval over random, the baseline it beats by most at this point (−7.9 to +12.7 %)")
    got = stated_gains(ours.format(d="+0.3"), results)
    assert [(w, d) for w, _, d in got] == [
        ("Algorithm 1 over random: +2.4 %", [0.008, 0.004]), ("Algorithm 1 over remaining-data-aware: +0.3 %", [0.001, 0.002]),
        ("Algorithm 1 over channel-gain-aware: −0.3 %", [-0.001, -0.002])], got
    wrong = [w for w, g, d in stated_gains(ours.format(d="−0.3"), results) if _sign(g) != _sign(float(np.mean(d)))]
    assert wrong == ["Algorithm 1 over remaining-data-aware: −0.3 %"], wrong


def test_the_unit_check_catches_what_it_looks_for(tmp_path):
    """Review 4, items 13 and 27: a point of a sweep without its unit ("H = 60", "ω_max=1.0", a table's
    "𝜔max = 1", a column headed "H" of bare numbers), a list of a sweep's points without theirs ("at 0.8,
    1.0" after a note's "the azimuth sweep", "TD3 at 60.0, 100.0" on the height page), a cut bar's bare
    share ("LLM-DT, 20: 0.782"), a bare point in a figure's text and an axis label in the paper's "MB"
    where the build's axes write Mbit each fail; the same page with its units passes, and so do
    "R_max = H tan ω_max = 155.7 m", "N = 20" and "at 60 slots"."""
    from matplotlib.figure import Figure

    found = page_reader(tmp_path)
    values = {"omega_max": [0.8, 1.0], "height": [60.0, 100.0, 150.0], "d_max": [20.0, 30.0]}

    def figure(ylabel: str, legend: str, share: str) -> str:
        fig = Figure(figsize=(3, 2))
        ax = fig.add_subplot()
        ax.plot([60, 100], [0.1, 0.2], label=legend)
        ax.set(xlabel="flight height $H$ (m)", ylabel=ylabel, title="D_max = 20 MB")
        ax.legend()
        fig.savefig(tmp_path / "axes.svg")
        return ("<figure><img src='axes.svg'><figcaption><p>Fig. 8.2 Cut at its top; the upper ends of their intervals "
                f"(MB/J): LLM-DT, {share}: 0.782; LLM-CRDT, 100 %: 1.632.</p></figcaption></figure>")

    body = ("<p>At H = {h}, 45.4 % below SAC; at ω_max={w} the gain is −7.6 %; N = 20 devices; the coverage radius "
            "𝑅<sub>max</sub> = 𝐻 tan \u2061 𝜔<sub>max</sub> = 155.7 m. TD3 at 60 slots; TD3 at {hs};</p>"
            "<table><tr><th>setting</th><th>DT</th></tr><tr><td>𝜔<sub>max</sub> = {w1}</td><td>0.092</td></tr></table>"
            "<table><tr><th>{col}</th><th>DT</th></tr><tr><td>60</td><td>0.052</td></tr></table>")
    note = "not at plateau in the azimuth sweep (paper Fig. 5 (c)): LLM-CRDT (at {0}, {1}), DT (at {0}, {1})"
    bad = found(figure("energy efficiency (MB/J)", "H = 60", "20") + _claims_table(
        ("Claim", "#", "36.7 %", "–", "not tested", note.format("0.8", "1.0")))
        + body.format(h="60", w="1.0", hs="60.0, 100.0, 150.0", w1="1", col="H"))
    p = unit_problems(bad, "generated/04_system_settings_height", tmp_path, values, "Mbit")
    assert sorted(x.split(": ")[1].split(" …")[0] for x in p if x.startswith("a point without")) == [
        "'H = 60'", "'H = 60'", "'ω_max=1.0'", "'𝜔max = 1'"], p   # the text's, the legend's, the text's, the table's
    assert [x.split(": ")[1].split(" …")[0] for x in p if x.startswith("a list")] == [
        "'at 0.8, 1.0'", "'at 0.8, 1.0'", "'at 60.0, 100.0, 150.0'"]   # the note's azimuth lists, the page's own
    assert any(x.startswith("a column headed 'H' without the unit") for x in p)
    assert [x.split(": ", 1)[1] for x in p if x.startswith("a cut bar")] == ["'LLM-DT, 20: 0.782'"]
    assert [x.split(" of ")[0] for x in p if x.startswith("the axis label")] == [
        "the axis label 'energy efficiency (MB/J)'"]
    assert len(p) == 10, p
    on_claims = unit_problems(bad, CLAIMS_PAGE, tmp_path, values, "Mbit")   # the note's lists, not the height page's
    assert [x.split(": ")[1].split(" …")[0] for x in on_claims if x.startswith("a list")] == ["'at 0.8, 1.0'"] * 2

    good = found(figure("energy efficiency (Mbit/J)", "H = 60 m", "20 %") + _claims_table(
        ("Claim", "#", "36.7 %", "–", "not tested", note.format("ω_max = 0.8 rad", "ω_max = 1.0 rad")))
        + body.format(h="60 m", w="1.0 rad", hs="60 m, 100 m, 150 m", w1="1.0 rad", col="H (m)"))
    assert not unit_problems(good, "generated/04_system_settings_height", tmp_path, values, "Mbit")
    assert not unit_problems(good, CLAIMS_PAGE, tmp_path, values, "Mbit")


def test_the_landing_page_is_filled_from_the_build(tmp_path, monkeypatch):
    """book/intro.md leaves no placeholder unfilled, states the profile's budgets and numbers its
    chapter references from book/pages.yml; an unknown fact or page stops the build."""
    from uavdc_core.report import book

    results = tmp_path / "results" / "smoke"
    results.mkdir(parents=True)
    golden = next(d for d in sorted((ROOT / "tests" / "golden" / "smoke").iterdir()) if d.is_dir())
    shutil.copy(golden / "03_offline_comparison.json", results)
    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path / "results"))
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "cache"))
    pages = book.load_pages(ROOT / "book" / "pages.yml")
    text = book.fill_intro((ROOT / book.INTRO_TEMPLATE).read_text(), book.intro_facts("smoke", pages), pages, ROOT)
    assert "{{" not in text and "}}" not in text
    # each chapter's card carries the chapter's own number and title (review 4, item 14), and no card
    # holds links of its own that its stretched link would cover (item 5)
    assert ":::{grid-item-card} 1. The system model and the optimal scheduler\n" in text
    assert ":::{grid-item-card} 6. Energy efficiency against the maximum azimuth angle\n" in text
    for card in text.split(":::{grid-item-card}")[1:]:
        assert "{doc}" not in card.split("\n:::")[0], card
    assert "DT trains 20 steps, LLM-DT 20 and LLM-CRDT 20" in text and "`dt.lam_mode`: literal" in text
    n = book.chapter_numbers(pages)
    assert n["06_scheduler_comparison"] == 9 and n["04_system_settings_omega_max"] == 6
    assert f"{{doc}}`chapter 9 </generated/06_scheduler_comparison>` flies" in text
    assert "chapters {doc}`4 </generated/04_system_settings_n_devices>`–{doc}`11 </generated/08_" in text
    for bad in ("{{no_such_fact}}", "{{chapter:99_no_such_page}}", "{{title:99_no_such_page}}"):
        with pytest.raises(KeyError):
            book.fill_intro(bad, {}, pages)


if __name__ == "__main__":
    html_root, profile = Path(sys.argv[1]), sys.argv[2]
    rep = check_book(ROOT, html_root.resolve(), profile)
    for page, p in rep.items():
        print(f"{page}: {len(p)} problem(s)")
        for x in p:
            print("   -", x[:400])

"""The built book as a reader sees it, in a real browser (issue 11): Debian's headless Chromium
loads every page of the smoke book, and a small script in the page reports its visible text, its
figures and anything wider than the content column.

    python tests/test_book_browser.py _build/html cpu     # the same checks on any built book
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from uavdc_core.report.verdicts import NO_EFFECT, VERDICTS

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
  var pre = document.createElement('pre'); pre.id = '__uavdc_check';
  pre.textContent = JSON.stringify({text: art.innerText, rows: rows, links: links, loaded: loaded, headings: headings, captions: captions, wide: wide.slice(0, 20), n_wide: wide.length,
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
    """A page with claims (the claims page's results ``claims``) ends with "What this page found",
    which gives each of its claims with the claims page's verdict."""
    rows = [r for r in (claims or {}).get("rows", []) if f"generated/{r['page']}" == page and r["verdict"] != "measured"]
    if not rows:
        return []
    heads, text = found.get("headings", []), found["text"]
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
    from uavdc_core.report.results import results_dir

    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    table_i = is_table_i(load_profile(profile).system)
    r09 = (results or results_dir(profile)) / "09_claims.json"
    claims = json.loads(r09.read_text()) if r09.is_file() else None
    report = {}
    for page in toc_pages(root):
        html = html_root / f"{page}.html"
        assert html.is_file(), f"{page} produced no HTML"
        found = inspect(html, browser)
        report[page] = problems(found, profile, page.startswith("generated/0"), page, table_i)
        report[page] += findings_problems(found, page, claims)
        if page == INTRO:
            report[page] += chapter_problems(found, toc_pages(root)[1:]) + forest_problems(found)
            r03 = (results or results_dir(profile)) / "03_offline_comparison.json"
            report[page] += intro_problems(found, profile, json.loads(r03.read_text()) if r03.is_file() else None)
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
    assert not findings_problems(missing, "generated/01_system_model", claims)  # a page without claims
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
    text = book.fill_intro((ROOT / book.INTRO_TEMPLATE).read_text(), book.intro_facts("smoke", pages), pages)
    assert "{{" not in text and "}}" not in text
    assert "DT trains 20 steps, LLM-DT 20 and LLM-CRDT 20" in text and "`dt.lam_mode`: literal" in text
    n = book.chapter_numbers(pages)
    assert n["06_scheduler_comparison"] == 9 and n["04_system_settings_omega_max"] == 6
    assert f"{{doc}}`chapter 9 </generated/06_scheduler_comparison>` flies" in text
    assert "chapters {doc}`4 </generated/04_system_settings_n_devices>`–{doc}`11 </generated/08_" in text
    for bad in ("{{no_such_fact}}", "{{chapter:99_no_such_page}}"):
        with pytest.raises(KeyError):
            book.fill_intro(bad, {}, pages)


if __name__ == "__main__":
    html_root, profile = Path(sys.argv[1]), sys.argv[2]
    rep = check_book(ROOT, html_root.resolve(), profile)
    for page, p in rep.items():
        print(f"{page}: {len(p)} problem(s)")
        for x in p:
            print("   -", x[:400])

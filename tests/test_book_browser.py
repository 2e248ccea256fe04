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
  var pre = document.createElement('pre'); pre.id = '__uavdc_check';
  pre.textContent = JSON.stringify({text: art.innerText, rows: rows, wide: wide.slice(0, 20), n_wide: wide.length,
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
STUDY_PAGES = ("generated/04_", "generated/05_", "generated/06_", "generated/07_", "generated/08_")


def _snippet(text: str, i: int) -> str:
    return repr(text[max(0, i - 60):i + 60])


def content_problems(found: dict, page: str, table_i: bool) -> list[str]:
    """What a page says against what it measured (issue 23): each check one class of defect a
    program can see in the text a reader gets."""
    text, out = found["text"].replace("’", "'"), []  # the book sets curly apostrophes
    if not table_i:
        for m in TABLE_I_CLAIM.finditer(text):
            out.append(f"says {m.group(0)!r} at a profile whose system is not Table I's: …{_snippet(text, m.start())}…")
    for m in PAPER_FIGURE.finditer(text):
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
    if page == "book/intro":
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


def check_book(root: Path, html_root: Path, profile: str) -> dict[str, list[str]]:
    from uavdc_core import load_profile
    from uavdc_core.report.pages import is_table_i

    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    table_i = is_table_i(load_profile(profile).system)
    report = {}
    for page in toc_pages(root):
        html = html_root / f"{page}.html"
        assert html.is_file(), f"{page} produced no HTML"
        report[page] = problems(inspect(html, browser), profile, page.startswith("generated/0"), page, table_i)
    return report


@pytest.mark.slow
def test_every_page_reads_clean_in_a_browser(smoke_book):
    assert chromium(), f"Chromium is missing: {INSTALL}"
    root = smoke_book[0]
    report = check_book(root, root / "_build" / "html", "smoke")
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


def test_the_content_checks_catch_what_they_look_for(tmp_path):
    """Each check of what a page says (issue 23) fails on a page built to break it, read by the
    browser as a reader gets it, and passes once the page is mended."""
    browser = chromium()
    assert browser, f"Chromium is missing: {INSTALL}"
    page = tmp_path / "page.html"

    def found(body: str) -> dict:
        page.write_text(f"<html><body><article class='bd-article' style='width:900px'>{body}</article></body></html>")
        return inspect(page, browser)

    row = ("<table><tr><th>claim</th><th>verdict</th><th>note</th></tr><tr><td><p>Below 40 %</p></td>"
           "<td><p><span>not tested</span></p></td><td><p>{note}</p></td></tr></table>")
    bad = found("<p>The schedulers at Table I’s system (Fig. 7; see Fig. 10.1).</p>"
                "<p>The totals differ by a constant −5 parameters.</p><table><tr><td>r = 0</td><td>+5</td></tr></table>"
                + row.format(note="no fraction below 40 %"))
    p = content_problems(bad, "generated/06_scheduler_comparison", table_i=False)
    assert any(x.startswith("says \"at Table I's system\"") for x in p)
    assert [x.split(" without")[0] for x in p if "without 'paper'" in x] == ["'Fig. 7'"]   # not the book's 10.1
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
    p = content_problems({"text": landing, "admonitions": []}, "book/intro", True)
    assert {x.split("name ")[-1] for x in p} == {"the CPU cores", "the CPU family", "the seeds",
                                                 "the evaluation episodes", "the backbone and its depth"}
    landing += (" Machine: 2 CPU cores of family AVX2. The main comparison trains 2 seeds (0, 1); every model is "
                "scored on 2 fixed evaluation episodes. Backbone: SmolLM2-135M-Instruct, its first 1 of 30 layers.")
    assert not content_problems({"text": landing, "admonitions": []}, "book/intro", True)

    repro = {"text": "Rebuild: make book PROFILE=smoke", "admonitions": []}
    assert len(content_problems(repro, "generated/reproducibility", True)) == 4


if __name__ == "__main__":
    html_root, profile = Path(sys.argv[1]), sys.argv[2]
    rep = check_book(ROOT, html_root, profile)
    for page, p in rep.items():
        print(f"{page}: {len(p)} problem(s)")
        for x in p:
            print("   -", x[:400])

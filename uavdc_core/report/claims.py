"""The paper's claims (abstract and Section V) checked against the results files of the book.

Each claim becomes one row: the paper's figure, ours with its interval, and a verdict:

* ``held`` -- every comparison the claim makes goes its way with disjoint 95 % intervals (for an
  "up to" claim: at least one sweep value does, and none goes against it);
* ``did not hold`` -- at least one comparison goes against the claim with disjoint intervals (or,
  for a claim of equality, the intervals are disjoint);
* ``inconclusive`` -- the intervals overlap: at this profile's seeds and budgets the data cannot
  tell the claim from its opposite. Overlapping intervals never show that two numbers are equal:
  a claim of equality holds only when the whole interval of the difference (|a - b| plus both
  half-widths) lies within ``EQUAL_MARGIN`` of the reference (an equivalence test), and is
  inconclusive when the intervals overlap but are wider than that;
* ``not tested at this profile`` -- a results file it needs is missing, the profile's grid lacks the
  points the claim's shape needs (no fraction below 40 %, no K beyond 20), or a model it compares
  is not shown to be at its plateau (page 03's budget check, which also covers the studies when
  they run at the main comparison's budgets; studies at smaller budgets have none). Such a row
  still shows what was measured, and names the profile that would judge the claim and its cost
  (:func:`where_tested`, from the plan of ``uavdc jobs plan``).

Verdicts judge the direction of a claim (who beats whom, where a curve peaks); magnitudes are laid
side by side for the reader to compare. An interval from a single seed is unknown, never zero.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)


import functools
from typing import Callable, NamedTuple

import numpy as np

from . import pages
from . import paper as _paper
from .results import load_results

__all__ = ["claims_table", "VERDICTS", "EQUAL_MARGIN", "verdict_badge", "claims_markdown"]

VERDICTS = ("held", "did not hold", "inconclusive", "not tested at this profile", "measured")
HELD, NOT_HELD, INCONCLUSIVE, NOT_TESTED, MEASURED = VERDICTS
EQUAL_MARGIN = 0.05
"""A claim of equality holds when the difference's whole interval is within 5 % of the reference."""

# The badge (sphinx-design) of each verdict.
_BADGE = {HELD: "bdg-success", NOT_HELD: "bdg-danger", INCONCLUSIVE: "bdg-warning",
          NOT_TESTED: "bdg-muted", MEASURED: "bdg-info"}


def verdict_badge(verdict: str) -> str:
    text = "not tested" if verdict == NOT_TESTED else verdict
    return f"{{{_BADGE[verdict]}}}`{text}`"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def claims_markdown(rows: list[dict], only_claims: bool = False, caption: str | None = None,
                    name: str | None = None) -> str:
    """The claims x verdict table (MyST), each verdict a badge and each claim linked to the page
    that measures it. ``only_claims`` leaves out our own context rows (verdict ``measured``)."""
    from .pages import doc_link
    shown = [r for r in rows if not (only_claims and r["verdict"] == MEASURED)]
    lines = ["| claim | the paper | ours | verdict | note |", "|:--|:--|:--|:--|:--|"]
    for r in shown:
        if r.get("ref"):  # a label inside the page (the ceiling's derivation on page 01)
            claim = f"{{ref}}`{_cell(r['claim'])} <{r['ref']}>`"
        elif r.get("page"):
            claim = doc_link(r["page"], _cell(r["claim"]))
        else:
            claim = _cell(r["claim"])
        lines.append(f"| {claim} | {_cell(r['paper'])} | {_cell(r['ours'])} | {verdict_badge(r['verdict'])} | "
                     f"{_cell(r['note']) or '–'} |")
    body = "\n".join(lines)
    if caption is None:
        return body
    return f":::{{table}} {caption}\n:name: tbl-{name or 'claims'}\n:align: left\n\n{body}\n:::\n"


def _fmt(s: dict | None) -> str:
    if not s:
        return "–"
    ci = s.get("ci95")
    return f"{s['mean']:.3f}" + ("" if ci is None or (isinstance(ci, float) and np.isnan(ci)) else f" ± {ci:.3f}")


def _overlap(a: dict, b: dict) -> bool:
    """Whether the two 95 % intervals overlap (an unknown interval, from one seed, overlaps all)."""
    ca, cb = a.get("ci95"), b.get("ci95")
    if any(c is None or not np.isfinite(c) for c in (ca, cb)):
        return True
    return abs(a["mean"] - b["mean"]) <= ca + cb


def _compare(a: dict, b: dict) -> int:
    """+1 if a is above b with disjoint 95 % intervals, -1 if below, 0 if they overlap."""
    return 0 if _overlap(a, b) else (1 if a["mean"] > b["mean"] else -1)


def _verdict(outcomes: list[int], need: str = "all") -> str:
    """A claim's verdict from its comparisons (each :func:`_compare` of claimed-better vs worse):
    any against -> did not hold; all (``need="all"``) or any (``need="some"``, an "up to" claim)
    in favour -> held; else inconclusive."""
    if not outcomes:
        return NOT_TESTED
    if any(o < 0 for o in outcomes):
        return NOT_HELD
    favour = all(o > 0 for o in outcomes) if need == "all" else any(o > 0 for o in outcomes)
    return HELD if favour else INCONCLUSIVE


def _label(m: str) -> str:
    from ..pipeline.experiments import LABELS
    return LABELS.get(m, m)


def _labels(ms) -> str:
    return ", ".join(_label(m) for m in ms)


def _equal(a: dict, b: dict) -> str:
    """The verdict of a claim that ``a`` equals ``b`` (see the module's docstring)."""
    if not _overlap(a, b):
        return NOT_HELD
    ca, cb = a.get("ci95"), b.get("ci95")
    if any(c is None or not np.isfinite(c) for c in (ca, cb)):
        return INCONCLUSIVE
    return HELD if abs(a["mean"] - b["mean"]) + ca + cb <= EQUAL_MARGIN * abs(b["mean"]) else INCONCLUSIVE


def _row(claim: str, paper: str, ours: str, verdict: str | None, note: str = "", page: str = "") -> dict[str, str]:
    return {"claim": claim, "paper": paper, "ours": ours, "verdict": verdict or NOT_TESTED, "note": note,
            "page": page}


def _gain(a: float, b: float) -> float:
    return 100.0 * (a / b - 1.0) if b > 0 else float("nan")


_WORD = {1: "above (disjoint intervals)", 0: "overlapping", -1: "below (disjoint intervals)"}


def _ceiling_rows(r01: dict | None, r03: dict | None, r07: dict | None) -> list[dict[str, str]]:
    """The paper audited against its own model: each efficiency the paper reports as a share of the
    ceiling of its Table I system (total data / (delta * min_v P(v)), page 01) on our evaluation
    episodes. A number above the ceiling cannot come from the system the text describes."""
    ceiling = (r01 or {}).get("table1_ceiling")
    paper: dict[str, float] = {}
    if r03 and r03.get("paper", {}).get("llm_crdt") is not None:
        paper["LLM-CRDT at the default setting (Table II, r = 16)"] = r03["paper"]["llm_crdt"]
    for r, v in ((r07 or {}).get("paper") or {}).items():
        if r != "16":
            paper[f"LLM-CRDT, LoRA {'full fine-tuning' if r == 'full' else f'rank r = {r}'} (Table II)"] = v[0]
    if not ceiling or not paper:
        return [_row("The paper's efficiencies against the ceiling of its own Table I", "–", "–", None,
                     "page 01 or the pages that quote the paper's numbers have not run", "01_system_model")]
    rows = []
    for what, v in paper.items():
        share = v / ceiling["mean"]
        above_all = v > ceiling["max"]
        note = ("above the ceiling of every evaluation episode: the system Table I describes cannot reach it, so the "
                "paper's number needs another energy model, metric or data draw than its text states"
                if above_all else
                "above the mean ceiling, within the per-episode range: only the episodes with the most data could "
                "reach it, with every slot at the minimum power" if share > 1 else
                "below the ceiling")
        rows.append(_row(f"Ceiling audit: {what}", f"{v:g} MB/J",
                         f"{100 * share:.1f} % of the ceiling {ceiling['mean']:.3f} MB/J "
                         f"(per episode {ceiling['min']:.2f}–{ceiling['max']:.2f})", MEASURED, note,
                         "01_system_model")
                    | {"ref": "ceiling", "above_ceiling": "every episode" if above_all else "mean" if share > 1 else ""})
    return rows


class Missing(Exception):
    """A results file a claim needs has not been written at this profile (its page has not run)."""


class StaleResults(ValueError):
    """Two results files of one profile come from different commits, profile settings, CPU families
    or precisions (:mod:`uavdc_core.provenance`)."""


class Results:
    """The results files of one profile, each read once, all from the same commit, settings, CPU
    family and precision: a file written otherwise than the first one read is
    an error naming the stale page and how to rebuild it, never a silent mix."""

    def __init__(self, profile: str):
        self.profile = profile
        self._pages: dict[str, dict | None] = {}
        self._origin: tuple[str, dict] | None = None

    def get(self, page: str) -> dict | None:
        if page not in self._pages:
            r = load_results(page, self.profile)
            if r is not None:
                self._check_origin(page, r)
            self._pages[page] = r
        return self._pages[page]

    def sections(self) -> dict | None:
        """The profile sections the results were written with (None for files without them)."""
        return next((r.get("profile_sections") for r in self._pages.values() if r and r.get("profile_sections")), None)

    def __getitem__(self, page: str) -> dict:
        r = self.get(page)
        if r is None:
            raise Missing(page)
        return r

    def _check_origin(self, page: str, r: dict) -> None:
        if self._origin is None:
            self._origin = (page, r)
            return
        first, f = self._origin
        for field in ("commit", "profile_sections", "cpu_family", "dt_precision"):
            a, b = f.get(field), r.get(field)
            if a is not None and b is not None and a != b:
                what = {"commit": f"commit {str(b)[:12]} against {str(a)[:12]}",
                        "profile_sections": "other profile settings",
                        "cpu_family": f"CPU family {b} against {a}",
                        "dt_precision": f"DT precision {b} against {a}"}[field]
                raise StaleResults(f"results of profile {self.profile!r} are mixed: {page} was written with {what} "
                                   f"than {first}; rebuild the book (make book PROFILE={self.profile}) so that every "
                                   "page comes from one commit, one CPU family and one precision")


# Each claim of the paper: its text, the paper's figure, the page that measures it, and a function
# of the results that returns (ours, verdict, note, gaps). A claim function reads the keys its pages
# write: a renamed key is a KeyError that stops the claims page, never a quiet "not tested". Where
# the build cannot judge a claim, its function still says what was measured (ours) and returns the
# verdict None with the reason, and ``gaps`` names what a profile that tests it must have:
# "grid" (the points the claim's shape needs), "overrides" (no smaller study budgets) or "plateau"
# (other budgets than this profile's).
Judgement = tuple[str, "str | None", str, frozenset]


class Claim(NamedTuple):
    text: str
    paper: str
    page: str
    fn: Callable[[Results], Judgement]
    study: bool
    """Judged on a study's models (chapters 4-8), not on the main comparison's."""
    grid: "Callable[[dict], str | None] | None"
    """Why a study grid ({"fractions": [...], "lora_ranks": [...], ...}, as a StudyConfig names
    them) cannot test the claim's shape, or None where it can."""


CLAIMS: list[Claim] = []


def claim(text: str, paper: str, page: str, study: bool = False, grid: Callable[[dict], str | None] | None = None):
    def register(fn: Callable[[Results], Judgement]) -> Callable[[Results], Judgement]:
        CLAIMS.append(Claim(text, paper, page, fn, study, grid))
        return fn
    return register


_NONE: frozenset = frozenset()


def _budget_gap(r: Results, res: dict, methods, where: str, study: bool = True) -> tuple[str | None, frozenset]:
    """Why the models a claim compares are not shown to be at their plateau (None if they are), and
    what a profile that tests the claim must have. A study is judged on its own budget check, point
    by point (:func:`uavdc_core.pipeline.studies.budget_checks`): page 03's says only that the main
    comparison's models are at their plateau, not that a model on a tenth of the data or at another
    context length is."""
    budget = res.get("budget_check")
    if budget is None and study and res.get("profile_sections") is not None:
        if (res["profile_sections"].get("studies") or {}).get("overrides"):
            return ("the studies run at smaller budgets than the main comparison (`studies.overrides`) and have no "
                    "budget check, so their models are not shown to be at their plateau"), frozenset({"overrides"})
    if not budget:
        return (f"{where} has no budget check at this profile: its models are not shown to be at their plateau",
                frozenset({"overrides" if study else "plateau"}))
    bad = [_label(m) + (f" (at {', '.join(budget[m]['not_at_plateau'])})" if budget.get(m, {}).get("not_at_plateau") else "")
           for m in methods if not budget.get(m, {}).get("at_plateau")]
    if bad:
        return f"not at plateau at this profile's budget ({where}): {', '.join(bad)}", frozenset({"plateau"})
    return None, _NONE


def _untested(ours: str, reason: str, gaps: frozenset) -> Judgement:
    return ours, None, reason, gaps


# The page that measures each claim (a link from the claims table to it).
_SWEEP_NAME = {"n_devices": "device-count sweep (paper Fig. 5 (a))", "d_max": "data-amount sweep (paper Fig. 5 (b))",
               "omega_max": "azimuth sweep (paper Fig. 5 (c))", "height": "height sweep (paper Fig. 5 (d))"}


@claim("LLM-CRDT beats every benchmark", "yes (paper Figs. 4 and 5)", "03_offline_comparison")
def beats_all(r: Results) -> Judgement:
    r03 = r["03_offline_comparison"]
    m = r03["methods"]
    others = {k: v for k, v in m.items() if k != "llm_crdt"}
    outcomes = {k: _compare(m["llm_crdt"], v) for k, v in others.items()}
    critic_effect = (r03.get("paired") or {}).get("llm_crdt-llm_dt")
    if critic_effect is not None and "llm_dt" in outcomes:  # the same seeds: judged on the paired difference
        outcomes["llm_dt"] = _sign(critic_effect)
    best = max(others, key=lambda k: others[k]["mean"])
    ours = f"LLM-CRDT {_fmt(m['llm_crdt'])} vs the best other ({_label(best)}) {_fmt(others[best])}"
    if critic_effect is not None:
        ours += f"; LLM-CRDT − LLM-DT per seed {_fmt(critic_effect)}"
    budget = r03.get("budget_check")
    gap, gaps = _budget_gap(r, r03, m, "the offline comparison", study=False)
    if gap:
        # Not judged; what the methods at their plateau show is still worth a line.
        at = {k: o for k, o in outcomes.items() if budget[k].get("at_plateau")} if budget else {}
        if at and budget["llm_crdt"].get("at_plateau"):
            gap += (f"; against the methods at their plateau it would be {_verdict(list(at.values()))} "
                    f"(LLM-CRDT against {', '.join(f'{_label(k)}: {_WORD[o]}' for k, o in at.items())})")
        return _untested(ours, gap, gaps)
    above = [k for k, o in outcomes.items() if o < 0]
    return (ours, _verdict(list(outcomes.values())), f"significantly above LLM-CRDT: {_labels(above)}" if above else "",
            _NONE)


def _sign(d: dict) -> int:
    """+1 / -1 when a paired difference's 95 % interval lies above / below zero, else 0."""
    ci = d.get("ci95")
    if ci is None or not np.isfinite(ci):
        return 0
    return 1 if d["mean"] - ci > 0 else (-1 if d["mean"] + ci < 0 else 0)


@claim("Critic regularisation helps: LLM-CRDT above LLM-DT", "yes (paper Figs. 4-6, Table II)",
       "03_offline_comparison")
def critic_helps(r: Results) -> Judgement:
    """Judged on LLM-CRDT - LLM-DT of the same training seed (page 03): the same data, segments and
    backbone, so the difference is the critic's alone; both models and the critics at plateau."""
    r03 = r["03_offline_comparison"]
    d = (r03.get("paired") or {}).get("llm_crdt-llm_dt")
    if d is None:
        return _untested("–", "page 03 measured no paired difference", _NONE)
    ours = f"LLM-CRDT − LLM-DT per seed {_fmt(d)}"
    critic = (r03.get("budget_check") or {}).get("llm_crdt", {}).get("critic")
    if critic is not None:
        ours += f"; critics {critic['status']}"
    gap, gaps = _budget_gap(r, r03, ["llm_crdt", "llm_dt"], "the offline comparison", study=False)
    if gap:
        return _untested(ours, gap, gaps)
    o = _sign(d)
    return ours, _verdict([o]), {1: "", 0: "the paired interval contains zero", -1: "the critic lowers the score"}[o], _NONE


def _gain_over_dt(r: Results, sweep_names: list[str]) -> Judgement:
    sweeps = {s: r[f"04_system_settings_{s}"] for s in sweep_names}
    gains = {(s, v): g for s, res in sweeps.items() for v, g in res["gain_over_dt_pct"].items() if g is not None}
    if not gains:
        return _untested("–", "no sweep value has both LLM-CRDT and DT", frozenset({"grid"}))
    (s_best, v_best), g_best = max(gains.items(), key=lambda kv: kv[1])
    symbol = {"n_devices": "N", "d_max": "D_max", "omega_max": "ω_max", "height": "H"}
    ours = f"up to {g_best:.1f} % ({symbol[s_best]} = {v_best}" + (f", the {_SWEEP_NAME[s_best]})" if len(sweeps) > 1 else ")")
    if len(sweeps) > 1 and "omega_max" in sweeps:  # where the paper puts its 36.7 %
        ours += "; on the azimuth sweep: up to " + f"{max(g for (s, _), g in gains.items() if s == 'omega_max'):.1f} %"
    for s, res in sweeps.items():
        gap, gaps = _budget_gap(r, res, ["llm_crdt", "dt"], f"the {_SWEEP_NAME[s]}")
        if gap:
            return _untested(ours, gap, gaps)
    outcomes = [_compare(res["methods"]["llm_crdt"][v], res["methods"]["dt"][v])
                for res in sweeps.values() for v in res["methods"]["llm_crdt"]]
    return (ours, _verdict(outcomes, "some"),
            f"sweep values with disjoint intervals: {sum(o != 0 for o in outcomes)} of {len(outcomes)}", _NONE)


@claim(f"LLM-CRDT up to {_paper.MAX_GAIN_OVER_DT_PCT:g} % more efficient than DT (the abstract)",
       f"{_paper.MAX_GAIN_OVER_DT_PCT:g} % (the abstract, over DT; Section V-B puts it on the azimuth sweep, paper "
       "Fig. 5 (c), as a gain “than the benchmarks”)", "04_system_settings_omega_max", study=True)
def gain_over_dt_all(r: Results) -> Judgement:
    return _gain_over_dt(r, ["n_devices", "d_max", "omega_max", "height"])


@claim("LLM-CRDT over DT across device counts", f"{_paper.GAIN_OVER_DT_PCT['n_devices']:g} % (paper Fig. 5 (a))",
       "04_system_settings_n_devices", study=True)
def gain_over_dt_devices(r: Results) -> Judgement:
    return _gain_over_dt(r, ["n_devices"])


@claim("LLM-CRDT over DT across maximum data amounts",
       f"{_paper.GAIN_OVER_DT_PCT['d_max']:g} % (paper Fig. 5 (b), as a gain “than the benchmarks”)",
       "04_system_settings_d_max", study=True)
def gain_over_dt_data(r: Results) -> Judgement:
    return _gain_over_dt(r, ["d_max"])


@claim("LLM-CRDT over DT across heights", f"{_paper.GAIN_OVER_DT_PCT['height']:g} % (paper Fig. 5 (d))",
       "04_system_settings_height", study=True)
def gain_over_dt_height(r: Results) -> Judgement:
    return _gain_over_dt(r, ["height"])


@claim("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC", "03_offline_comparison")
def theorem1(r: Results) -> Judgement:
    r03 = r["03_offline_comparison"]
    m, b = r03["methods"], r03["behaviour_dataset"]
    ours = f"DT {_fmt(m['dt'])} vs the SAC dataset's episodes {_fmt(b)} (SAC, last checkpoint: {_fmt(m['sac'])})"
    gap, gaps = _budget_gap(r, r03, ["dt"], "the offline comparison", study=False)
    if gap:
        return _untested(ours, gap, gaps)
    verdict = _equal(m["dt"], b)
    bound = abs(m["dt"]["mean"] - b["mean"]) + (m["dt"].get("ci95") or float("nan")) + (b.get("ci95") or float("nan"))
    note = {NOT_HELD: "the intervals are disjoint: DT is " + ("above" if m["dt"]["mean"] > b["mean"] else "below")
                      + " its behaviour data",
            HELD: f"the difference is within {100 * EQUAL_MARGIN:.0f} % of the behaviour data's return, "
                  "interval included",
            INCONCLUSIVE: f"the intervals overlap, but the difference could be as large as {bound:.3f} MB/J "
                          f"({100 * bound / b['mean']:.0f} % of the behaviour data's return; equal would need "
                          f"{100 * EQUAL_MARGIN:.0f} %): overlap does not show equality"}[verdict]
    return ours, verdict, note, _NONE


@claim("LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC", "yes (paper Fig. 6 (b))",
       "05_dataset_quality", study=True)
def td3_dataset(r: Results) -> Judgement:
    r05 = r["05_dataset_quality"]
    q = r05["quality"]
    ours = (f"TD3: {_fmt(q['td3']['llm_crdt'])}; SAC: {_fmt(q['sac']['llm_crdt'])}; LLM-DT(SAC) "
            f"{_fmt(q['sac']['llm_dt'])}; DT(SAC) {_fmt(q['sac']['dt'])}")
    gap, gaps = _budget_gap(r, r05, ["llm_crdt", "llm_dt", "dt"], "the dataset study")
    if gap:
        return _untested(ours, gap, gaps)
    same = _overlap(q["td3"]["llm_crdt"], q["sac"]["llm_crdt"])
    beats = [_compare(q["td3"]["llm_crdt"], q["sac"][m]) for m in ("llm_dt", "dt")]
    return (ours, NOT_HELD if not same else _verdict(beats),
            ("its TD3 and SAC intervals overlap" if same else "its TD3 and SAC intervals are disjoint")
            + "; on TD3 against LLM-DT and DT on SAC: "
            + ", ".join(f"{_label(m)} {_WORD[o]}" for m, o in zip(("llm_dt", "dt"), beats)), _NONE)


def _pct(fs) -> str:
    return ", ".join(f"{100 * float(f):.0f} %" for f in fs)


def _grid_low(g: dict) -> str | None:
    fr = sorted(float(f) for f in g["fractions"])
    low = [f for f in fr if f < 0.4]
    if len(low) > 1:
        return None
    return (f"its shares of the dataset ({_pct(fr)}) cannot test " + ("the claim" if not low else "DT's stall")
            + " “below 40 %”: that needs two shares below 40 %")


@claim("Below 40 % of the data DT stalls while the LLM variants do not", "yes (paper Fig. 6 (c))", "05_dataset_quality",
       study=True, grid=_grid_low)
def low_data(r: Results) -> Judgement:
    r05 = r["05_dataset_quality"]
    qn = r05["quantity"]
    ours = "; ".join(f"{100 * float(f):.0f} %: DT {qn[f]['dt']['mean']:.3f}, LLM-DT {qn[f]['llm_dt']['mean']:.3f}, "
                     f"LLM-CRDT {qn[f]['llm_crdt']['mean']:.3f}" for f in qn)
    no_grid = _grid_low({"fractions": list(qn)})
    low = sorted((f for f in qn if float(f) < 0.4), key=float)
    if not low:
        return _untested(ours, no_grid, frozenset({"grid"}))
    gap, gaps = _budget_gap(r, r05, ["llm_crdt", "llm_dt", "dt"], "the dataset study")
    if gap:
        return _untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({"grid"} if no_grid else set()))
    # the LLM variants against DT of the same seed on the same share, where page 05 paired them
    paired = (r05.get("paired") or {}).get("quantity") or {}
    outcomes = [_sign(paired[f][f"{m}-dt"]) if f"{m}-dt" in paired.get(f, {}) else _compare(qn[f][m], qn[f]["dt"])
                for f in low for m in ("llm_dt", "llm_crdt")]
    if len(low) > 1:  # DT rising across the low shares with disjoint intervals goes against its stall
        outcomes.append(-1 if _compare(qn[low[-1]]["dt"], qn[low[0]]["dt"]) > 0 else 0)
    note = (f"the LLM variants against DT at {_pct(low)}"
            + (f"; judged without DT's stall: {no_grid}" if no_grid else
               f"; DT from {_pct(low[:1])} to {_pct(low[-1:])}: {_WORD[_compare(qn[low[-1]]['dt'], qn[low[0]]['dt'])]}"))
    return ours, _verdict(outcomes), note, frozenset({"grid"}) if no_grid else _NONE


def _system_of(res: dict) -> str:
    sections = res.get("profile_sections")
    return f"at {pages.system_words(sections.get('system') or {})}" if sections else "at the main comparison's system"


@claim(f"The optimal scheduler beats the baselines (by up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} %)",
       f"up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} % (paper Fig. 7)", "06_scheduler_comparison")
def scheduler(r: Results) -> Judgement:
    # Judged at the main comparison's system, where the flight policy is the main comparison's
    # LLM-CRDT with its budget check, on Algorithm 1 - each baseline of the same model on the same
    # episodes (paired per training seed); the sweep's gains are shown beside it.
    r06 = r["06_scheduler_comparison"]
    paired = r06["table_i_paired"]["llm_crdt"]
    sweep = [g for d in r06["gain_pct"].values() for g in d.values() if g is not None]
    ours = (f"{_system_of(r06)}, LLM-CRDT flying, Algorithm 1's gain per seed: "
            + ", ".join(f"{_fmt_pct(g['gain_pct'])} over {s.replace('_', '-')}" for s, g in paired.items()))
    gap, gaps = _budget_gap(r, r["03_offline_comparison"], ["llm_crdt"], "the offline comparison", study=False)
    if gap:
        return _untested(ours, gap, gaps)
    outcomes = [_sign(g["difference"]) for g in paired.values()]
    contention = r06.get("rb_contention")
    return (ours, _verdict(outcomes),
            f"baselines whose paired difference lies above zero: {sum(o > 0 for o in outcomes)} of {len(outcomes)}; "
            f"the device-count sweep (its own models, not judged): {min(sweep):+.1f} % to {max(sweep):+.1f} %"
            + (f"; more covered devices than RBs in {100 * contention['share_contended']:.1f} % of the planner's "
               "slots" if contention else ""), _NONE)


def _fmt_pct(s: dict | None) -> str:
    if not s:
        return "–"
    ci = s.get("ci95")
    return f"{s['mean']:+.1f}" + ("" if ci is None or not np.isfinite(ci) else f" ± {ci:.1f}") + " %"


def _rank(k: str | int) -> int | str:
    return k if k == "full" else int(k)


def _grid_lora(g: dict) -> str | None:
    ranks = [_rank(k) for k in g["lora_ranks"]]
    ints = [k for k in ranks if k != "full"]
    missing = ([] if 0 in ints and "full" in ranks and any(k > 0 for k in ints) else
               ["rank 0, full fine-tuning and a small rank"])
    if 16 not in ints or not any(k > 16 for k in ints):
        missing.append("r = 16 and a rank above it, for “little gain beyond r = 16”")
    shown = ", ".join("full" if k == "full" else str(k) for k in ranks)
    return f"its ranks ({shown}) cannot test the whole claim: it needs {' and '.join(missing)}" if missing else None


_T2 = _paper.TABLE_II


@claim("A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16",
       f"r=0 {_T2[0].efficiency:.2f}, r=16 {_T2[16].efficiency:.2f}, full {_T2['full'].efficiency:.2f} MB/J "
       "(paper Table II, GPT-2)",
       "07_lora_rank", study=True, grid=_grid_lora)
def lora(r: Results) -> Judgement:
    r07 = r["07_lora_rank"]
    e = r07["efficiency"]
    small = [k for k in e if k not in ("0", "full")]
    ours = ", ".join(f"r={k} {_fmt(e[k])}" for k in e)
    no_grid = _grid_lora({"lora_ranks": list(e)})
    if "0" not in e or "full" not in e or not small:
        return _untested(ours, no_grid, frozenset({"grid"}))
    gap, gaps = _budget_gap(r, r07, ["llm_crdt"], "the LoRA-rank study")
    if gap:
        return _untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({"grid"} if no_grid else set()))
    best = max(small, key=lambda k: e[k]["mean"])
    outcomes = [_compare(e[best], e["0"]), _compare(e[best], e["full"])]
    beyond = [e[k]["mean"] for k in small if int(k) > 16]
    little = None if "16" not in e or not beyond else _gain(max(beyond), e["16"]["mean"]) < 5.0
    return (ours, NOT_HELD if little is False else _verdict(outcomes),
            f"best small rank: r = {best}; " + (f"judged on its first half only: {no_grid}" if little is None else
                                                "less than 5 % gain beyond r = 16" if little else
                                                "5 % or more gain beyond r = 16"), frozenset({"grid"}) if no_grid else _NONE)


def _grid_context(g: dict) -> str | None:
    ks, ls = sorted(int(k) for k in g["context_lens"]), sorted(int(n) for n in g["backbone_layers"])
    missing = ([] if len(ls) > 1 else ["two backbone depths"]) + ([] if len(ks) > 1 else ["two context lengths"])
    if 20 not in ks or not any(k > 20 for k in ks):
        missing.append("K = 20 and a K above it, for “saturating near K = 20”")
    return (f"its grid (depths {', '.join(map(str, ls))}; K = {', '.join(map(str, ks))}) cannot test the whole claim: "
            f"it needs {' and '.join(missing)}") if missing else None


@claim("Larger backbones and longer contexts help, saturating near K = 20", "yes (paper Fig. 8)",
       "08_context_and_backbone", study=True, grid=_grid_context)
def backbone_context(r: Results) -> Judgement:
    r08 = r["08_context_and_backbone"]
    eff = {(int(v["layers"]), int(v["context_len"])): v for v in r08["smollm2"]}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    no_grid = _grid_context({"context_lens": ks, "backbone_layers": layers})
    if len(layers) < 2 or len(ks) < 2:
        return _untested("–", no_grid, frozenset({"grid"}))
    k_ref = 20 if 20 in ks else ks[-1]
    mean_k = {k: np.mean([eff[(n, k)]["mean"] for n in layers]) for k in ks}
    ours = (f"{layers[0]}→{layers[-1]} layers at K={k_ref}: {eff[(layers[0], k_ref)]['mean']:.3f}→"
            f"{eff[(layers[-1], k_ref)]['mean']:.3f}; mean over depths by K: "
            + ", ".join(f"{k}: {v:.3f}" for k, v in mean_k.items()))
    gap, gaps = _budget_gap(r, r08, ["llm_crdt"], "the context and backbone study")
    if gap:
        return _untested(ours, gap + (f"; {no_grid}" if no_grid else ""), gaps | ({"grid"} if no_grid else set()))
    bigger = _compare(eff[(layers[-1], k_ref)], eff[(layers[0], k_ref)])
    rising = [_compare(eff[(n, k_ref)], eff[(n, ks[0])]) for n in layers]
    after = [k for k in ks if k > k_ref]
    flat = all(abs(_gain(mean_k[k], mean_k[k_ref])) < 5.0 for k in after) if after else None
    return (ours, NOT_HELD if flat is False else _verdict([bigger] + rising),
            f"the deepest backbone against the shallowest: {_WORD[bigger]}; K = {k_ref} against K = {ks[0]}, "
            f"per depth: {', '.join(_WORD[o] for o in rising)}; "
            + (f"judged without its saturation: {no_grid}" if flat is None else
               f"{'flat' if flat else 'not flat'} (within 5 %) beyond K = {k_ref}"),
            frozenset({"grid"}) if no_grid else _NONE)


def _grid_height(g: dict) -> str | None:
    hs = list(g["height"])
    return None if len(hs) > 2 else (f"its heights ({', '.join(f'{float(h):g} m' for h in hs)}) cannot test a rise and "
                                     "a fall: that needs three heights or more")


def _shape(vals: list[str], means: list[float]) -> str:
    """The shape of a curve in words (of the means alone; the verdict reads the intervals)."""
    peak = int(np.argmax(means))
    if peak == 0:
        return f"LLM-CRDT's mean is highest at the lowest height, H = {vals[0]}: it falls from there"
    if peak == len(vals) - 1:
        return f"LLM-CRDT's mean is highest at the greatest height, H = {vals[-1]}: it rises throughout"
    return f"LLM-CRDT's mean rises from H = {vals[0]} to its peak at H = {vals[peak]}, then falls to H = {vals[-1]}"


@claim("Efficiency rises then falls with height", "yes (paper Fig. 5 (d))", "04_system_settings_height",
       study=True, grid=_grid_height)
def height(r: Results) -> Judgement:
    res = r["04_system_settings_height"]
    h = res["methods"]["llm_crdt"]
    vals = list(h)
    ours = ", ".join(f"H={v}: {_fmt(h[v])}" for v in vals)
    no_grid = _grid_height({"height": vals})
    if no_grid:
        return _untested(ours, no_grid, frozenset({"grid"}))
    means = [h[v]["mean"] for v in vals]
    shape = _shape(vals, means)
    gap, gaps = _budget_gap(r, res, ["llm_crdt"], "the height sweep")
    if gap:
        return _untested(ours, f"{shape}; but {gap}", gaps)
    peak = int(np.argmax(means))
    interior = 0 < peak < len(vals) - 1
    # Interior peak: it must stand above both ends. Peak at an end: it goes against the claim if
    # it stands above every other value.
    outcomes = ([_compare(h[vals[peak]], h[vals[0]]), _compare(h[vals[peak]], h[vals[-1]])] if interior
                else [-1 if all(_compare(h[vals[peak]], h[v]) > 0 for v in vals if v != vals[peak]) else 0])
    return ours, _verdict(outcomes), shape, _NONE


# -- where a claim this build cannot judge would be judged -----------------------------------------
CANDIDATES = ("cpu", "full", "paper")
"""The built-in profiles a reader could build instead, cheapest first."""
_BUDGETS = ("behaviour", "dataset", "baselines", "dt")
"""The sections that hold a profile's training budgets."""


def plan_cost(profile: str) -> tuple[int, float] | None:
    """Jobs and core-hours still to run for the whole book at ``profile`` in this cache, as
    ``uavdc jobs plan`` prints them (None for a profile that cannot be planned here)."""
    return _plan_cost(profile, str(_cache_root()))


def _cache_root():
    from ..cache import cache_root
    return cache_root()


@functools.lru_cache(maxsize=None)
def _plan_cost(profile: str, _root: str) -> tuple[int, float] | None:
    from ..pipeline import jobs
    try:
        total = jobs.plan(jobs.book_graph(profile))[-1]
    except (ValueError, FileNotFoundError):
        return None
    return int(total["jobs"]), float(total["core_hours"])


def _cost_words(profile: str, cost: Callable[[str], tuple[int, float] | None]) -> str:
    c = cost(profile)
    how = f"`uavdc jobs plan --profile {profile}`"
    return (f"{c[0]:,} jobs, {c[1]:,.1f} core-hours still to run in this cache ({how})" if c else
            f"its cost: {how}")


def _tests(c: Claim, name: str, gaps: frozenset, current: dict | None) -> bool:
    """Whether the built-in profile ``name`` fills every gap that keeps this build from judging ``c``."""
    from ..pipeline.studies import study_config
    from ..profiles import load_profile

    prof = load_profile(name)
    sc = study_config(prof)
    if (c.study or "overrides" in gaps) and sc.overrides:
        return False
    if "grid" in gaps and c.grid is not None and c.grid(sc.to_dict()):
        return False
    if "plateau" in gaps and current is not None:
        sections = prof.to_dict()["sections"]
        return any(sections.get(k) != current.get(k) for k in _BUDGETS)
    return True


def where_tested(c: Claim, gaps: frozenset, profile: str, current: dict | None,
                 cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> str:
    """The sentence a claim this build cannot judge (fully) ends with: the first built-in profile
    that would judge it, and what that profile costs."""
    for name in CANDIDATES:
        if name != profile and _tests(c, name, gaps, current):
            return f"tested at profile {name}: {_cost_words(name, cost)}"
    return "no built-in profile tests it: a profile with other budgets or points would"


def _not_run(what: str, profile: str, cost: Callable[[str], tuple[int, float] | None]) -> str:
    return f"{what} at this profile: make book PROFILE={profile} runs it, {_cost_words(profile, cost)}"


def judge(c: Claim, results: Results, cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> dict[str, str]:
    """One claim's row; "not tested" only for a page that has not run, a point the profile does not
    measure, or a model not at its plateau, and then the row names the profile that tests it."""
    try:
        ours, verdict, note, gaps = c.fn(results)
    except Missing as e:
        ours, verdict, gaps, note = "–", None, _NONE, _not_run(f"page {e} has not run", results.profile, cost)
    else:
        if gaps:
            note = f"{note}; {where_tested(c, gaps, results.profile, results.sections(), cost)}"
    return _row(c.text, c.paper, ours, verdict, note, c.page)


def _context_rows(r03: dict | None) -> list[dict[str, str]]:
    """Our own rows, not claims of the paper: where each method stands."""
    if not r03:
        return [_row("Each method's share of the upper bound; LLM-CRDT against the planner", "–", "–", None,
                     "page 03_offline_comparison has not run", "03_offline_comparison")]
    bound = r03["upper_bound"]
    rows = [_row(f"{_label(m)}: share of the efficiency upper bound", "–",
                 f"{100 * s['mean'] / bound:.1f} % of {bound:.3f} MB/J", MEASURED, "", "03_offline_comparison")
            for m, s in r03["methods"].items()]
    planner = r03["reference"]["planner"]
    rows.append(_row("LLM-CRDT against the full-knowledge planner", "–",
                     f"LLM-CRDT {_fmt(r03['methods']['llm_crdt'])} vs planner {_fmt(planner)}", MEASURED,
                     "the planner reads device positions, hidden from the learned methods", "03_offline_comparison"))
    rnd = r03["reference"]["random"]
    side = {m: _compare(v, rnd) for m, v in r03["methods"].items()}
    names = lambda o: _labels(m for m, x in side.items() if x == o) or "none"  # noqa: E731
    rows.append(_row("Learned methods against the random policy", "–",
                     f"above: {names(1)}; below: {names(-1)}; overlapping: {names(0)} (random {_fmt(rnd)})",
                     MEASURED, "below the random policy, a method has not learned to fly at this profile's budget",
                     "03_offline_comparison"))
    return rows


def claims_table(profile: str, cost: Callable[[str], tuple[int, float] | None] = plan_cost) -> list[dict[str, str]]:
    """One row per claim of the paper (:data:`CLAIMS`), the ceiling audit and our own context rows,
    from ``results/<profile>/*``.

    :param cost: jobs and core-hours of a profile's whole book (default: :func:`plan_cost`, the
        plan of this cache), named by every claim this build cannot judge.
    """
    results = Results(profile)
    rows = [judge(c, results, cost) for c in CLAIMS]
    rows += _ceiling_rows(results.get("01_system_model"), results.get("03_offline_comparison"),
                          results.get("07_lora_rank"))
    rows += _context_rows(results.get("03_offline_comparison"))
    # A row that could not be measured says which build would measure it, and its cost.
    return [r if r["verdict"] != NOT_TESTED or "profile" in r["note"] else
            {**r, "note": _not_run(r["note"].removesuffix(" at this profile"), profile, cost)} for r in rows]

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
* ``not tested at this profile`` -- a results file it needs is missing, or a model it compares is
  not shown to be at its plateau (page 03's budget check; the studies have none at a CPU's budget).

Verdicts judge the direction of a claim (who beats whom, where a curve peaks); magnitudes are laid
side by side for the reader to compare. An interval from a single seed is unknown, never zero.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)


from typing import Callable

import numpy as np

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


class _NotAtPlateau(Exception):
    """A claim compares a model that more training might still change."""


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


def _need_plateau(budget: dict | None, methods, where: str) -> None:
    from ..pipeline.experiments import LABELS
    if not budget:
        raise _NotAtPlateau(f"{where} has no budget check at this profile: its models are not shown "
                            "to be at their plateau")
    bad = [LABELS.get(m, m) for m in methods if not budget.get(m, {}).get("at_plateau")]
    if bad:
        raise _NotAtPlateau(f"not at plateau at this profile's budget: {', '.join(bad)}")


def _row(claim: str, paper: str, ours: str, verdict: str | None, note: str = "", page: str = "") -> dict[str, str]:
    return {"claim": claim, "paper": paper, "ours": ours, "verdict": verdict or NOT_TESTED, "note": note,
            "page": page}


# The page that measures each claim (a link from the claims table to it).
_SWEEP_NAME = {"n_devices": "device-count sweep (Fig. 5 (a))", "d_max": "data-amount sweep (Fig. 5 (b))",
               "omega_max": "azimuth sweep (Fig. 5 (c))", "height": "height sweep (Fig. 5 (d))"}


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
                         "01_system_model") | {"ref": "ceiling"})
    return rows


class Missing(Exception):
    """A results file a claim needs has not been written at this profile (its page has not run)."""


class _NotMeasured(Exception):
    """The results hold no point the claim needs at this profile (e.g. no fraction below 40 %)."""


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


def _need(cond: bool, reason: str) -> None:
    if not cond:
        raise _NotMeasured(reason)


# Each claim of the paper: its text, the paper's figure, the page that measures it, and a function
# of the results that returns (ours, verdict, note). A claim function reads the keys its pages
# write: a renamed key is a KeyError that stops the claims page, never a quiet "not tested".
Judgement = tuple[str, str, str]
CLAIMS: list[tuple[str, str, str, Callable[[Results], Judgement]]] = []


def claim(text: str, paper: str, page: str):
    def register(fn: Callable[[Results], Judgement]) -> Callable[[Results], Judgement]:
        CLAIMS.append((text, paper, page, fn))
        return fn
    return register


@claim("LLM-CRDT beats every benchmark", "yes (Fig. 4, Fig. 5)", "03_offline_comparison")
def beats_all(r: Results) -> Judgement:
    r03 = r["03_offline_comparison"]
    m = r03["methods"]
    others = {k: v for k, v in m.items() if k != "llm_crdt"}
    outcomes = {k: _compare(m["llm_crdt"], v) for k, v in others.items()}
    budget = r03.get("budget_check")
    try:
        _need_plateau(budget, m, "the offline comparison")
    except _NotAtPlateau as e:
        # Not judged; what the methods at their plateau show is still worth a line.
        at = {k: o for k, o in outcomes.items() if budget[k].get("at_plateau")} if budget else {}
        if at and budget["llm_crdt"].get("at_plateau"):
            raise _NotAtPlateau(f"{e}; against the methods at their plateau it would be {_verdict(list(at.values()))} "
                                f"(LLM-CRDT against {', '.join(f'{_label(k)}: {_WORD[o]}' for k, o in at.items())})"
                                ) from None
        raise
    best = max(others, key=lambda k: others[k]["mean"])
    above = [k for k, o in outcomes.items() if o < 0]
    return (f"LLM-CRDT {_fmt(m['llm_crdt'])} vs the best other ({_label(best)}) {_fmt(others[best])}",
            _verdict(list(outcomes.values())), f"significantly above LLM-CRDT: {_labels(above)}" if above else "")


def _gain_over_dt(r: Results, sweep_names: list[str]) -> Judgement:
    sweeps = {s: r[f"04_system_settings_{s}"] for s in sweep_names}
    for s, res in sweeps.items():
        _need_plateau(res.get("budget_check"), ["llm_crdt", "dt"], f"the {_SWEEP_NAME[s]}")
    gains = [g for res in sweeps.values() for g in res["gain_over_dt_pct"].values() if g is not None]
    _need(bool(gains), "no sweep value has both LLM-CRDT and DT")
    outcomes = [_compare(res["methods"]["llm_crdt"][v], res["methods"]["dt"][v])
                for res in sweeps.values() for v in res["methods"]["llm_crdt"]]
    return (f"up to {float(np.nanmax(gains)):.1f} % (max over the sweep values)", _verdict(outcomes, "some"),
            f"sweep values with disjoint intervals: {sum(o != 0 for o in outcomes)} of {len(outcomes)}")


@claim(f"LLM-CRDT up to {_paper.MAX_GAIN_OVER_DT_PCT:g} % more efficient than DT",
       f"{_paper.MAX_GAIN_OVER_DT_PCT:g} % (Fig. 5)", "04_system_settings_height")
def gain_over_dt_all(r: Results) -> Judgement:
    return _gain_over_dt(r, ["n_devices", "d_max", "omega_max", "height"])


@claim("LLM-CRDT over DT across device counts", f"{_paper.GAIN_OVER_DT_PCT['n_devices']:g} % (Fig. 5 (a))",
       "04_system_settings_n_devices")
def gain_over_dt_devices(r: Results) -> Judgement:
    return _gain_over_dt(r, ["n_devices"])


@claim("LLM-CRDT over DT across heights", f"{_paper.GAIN_OVER_DT_PCT['height']:g} % (Fig. 5 (d))",
       "04_system_settings_height")
def gain_over_dt_height(r: Results) -> Judgement:
    return _gain_over_dt(r, ["height"])


@claim("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC", "03_offline_comparison")
def theorem1(r: Results) -> Judgement:
    r03 = r["03_offline_comparison"]
    m, b = r03["methods"], r03["behaviour_dataset"]
    _need_plateau(r03.get("budget_check"), ["dt"], "the offline comparison")
    verdict = _equal(m["dt"], b)
    bound = abs(m["dt"]["mean"] - b["mean"]) + (m["dt"].get("ci95") or float("nan")) + (b.get("ci95") or float("nan"))
    note = {NOT_HELD: "the intervals are disjoint: DT is " + ("above" if m["dt"]["mean"] > b["mean"] else "below")
                      + " its behaviour data",
            HELD: f"the difference is within {100 * EQUAL_MARGIN:.0f} % of the behaviour data's return, "
                  "interval included",
            INCONCLUSIVE: f"the intervals overlap, but the difference could be as large as {bound:.3f} MB/J "
                          f"({100 * bound / b['mean']:.0f} % of the behaviour data's return; equal would need "
                          f"{100 * EQUAL_MARGIN:.0f} %): overlap does not show equality"}[verdict]
    return (f"DT {_fmt(m['dt'])} vs the SAC dataset's episodes {_fmt(b)} (SAC, last checkpoint: {_fmt(m['sac'])})",
            verdict, note)


@claim("LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC", "yes (Fig. 6 (b))",
       "05_dataset_quality")
def td3_dataset(r: Results) -> Judgement:
    r05 = r["05_dataset_quality"]
    q = r05["quality"]
    _need_plateau(r05.get("budget_check"), ["llm_crdt", "llm_dt", "dt"], "the dataset study")
    same = _overlap(q["td3"]["llm_crdt"], q["sac"]["llm_crdt"])
    beats = [_compare(q["td3"]["llm_crdt"], q["sac"][m]) for m in ("llm_dt", "dt")]
    return (f"TD3: {_fmt(q['td3']['llm_crdt'])}; SAC: {_fmt(q['sac']['llm_crdt'])}; LLM-DT(SAC) "
            f"{_fmt(q['sac']['llm_dt'])}; DT(SAC) {_fmt(q['sac']['dt'])}",
            NOT_HELD if not same else _verdict(beats),
            ("its TD3 and SAC intervals overlap" if same else "its TD3 and SAC intervals are disjoint")
            + "; on TD3 against LLM-DT and DT on SAC: "
            + ", ".join(f"{_label(m)} {_WORD[o]}" for m, o in zip(("llm_dt", "dt"), beats)))


@claim("Below 40 % of the data DT stalls while the LLM variants do not", "yes (Fig. 6 (c))", "05_dataset_quality")
def low_data(r: Results) -> Judgement:
    r05 = r["05_dataset_quality"]
    qn = r05["quantity"]
    _need_plateau(r05.get("budget_check"), ["llm_crdt"], "the dataset study")
    low = [f for f in qn if float(f) < 0.4]
    _need(bool(low), "no fraction below 40 % at this profile")
    outcomes = [_compare(qn[f][m], qn[f]["dt"]) for f in low for m in ("llm_dt", "llm_crdt")]
    return ("; ".join(f"{100 * float(f):.0f} %: DT {qn[f]['dt']['mean']:.3f}, LLM-DT {qn[f]['llm_dt']['mean']:.3f}, "
                      f"LLM-CRDT {qn[f]['llm_crdt']['mean']:.3f}" for f in low), _verdict(outcomes), "")


@claim(f"The optimal scheduler beats the baselines (by up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} %)",
       f"up to {_paper.SCHEDULER_MAX_GAIN_PCT:g} % (Fig. 7)", "06_scheduler_comparison")
def scheduler(r: Results) -> Judgement:
    # Judged at Table I's system, where the flight policy is the main comparison's LLM-CRDT with
    # its budget check; the sweep's gains, from study-budget models, are shown beside it.
    r06 = r["06_scheduler_comparison"]
    _need_plateau(r["03_offline_comparison"].get("budget_check"), ["llm_crdt"], "the offline comparison")
    t1 = r06["table_i"]
    outcomes = [_compare(t1["optimal"]["llm_crdt"], t1[s]["llm_crdt"]) for s in t1 if s != "optimal"]
    gains = r06["table_i_gain_pct"]["llm_crdt"]
    sweep = [g for d in r06["gain_pct"].values() for g in d.values() if g is not None]
    contention = r06.get("rb_contention")
    return ("at Table I's system, LLM-CRDT flying: " + ", ".join(f"{g:+.1f} % over {s.replace('_', '-')}"
                                                                  for s, g in gains.items()),
            _verdict(outcomes),
            f"baselines beaten with disjoint intervals: {sum(o > 0 for o in outcomes)} of {len(outcomes)}; "
            f"the device-count sweep (study budgets, not judged): {min(sweep):+.1f} % to {max(sweep):+.1f} %"
            + (f"; more covered devices than RBs in {100 * contention['share_contended']:.1f} % of the planner's "
               "slots" if contention else ""))


@claim("A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16", "Table II",
       "07_lora_rank")
def lora(r: Results) -> Judgement:
    r07 = r["07_lora_rank"]
    e = r07["efficiency"]
    _need_plateau(r07.get("budget_check"), ["llm_crdt"], "the LoRA-rank study")
    small = [k for k in ("8", "16", "24", "32") if k in e]
    _need("0" in e and "full" in e and bool(small), "the study has no rank 0, full fine-tuning or small rank")
    best = max(small, key=lambda k: e[k]["mean"])
    outcomes = [_compare(e[best], e["0"]), _compare(e[best], e["full"])]
    beyond = [e[k]["mean"] for k in ("24", "32") if k in e]
    little = None if "16" not in e or not beyond else _gain(max(beyond), e["16"]["mean"]) < 5.0
    t2 = _paper.TABLE_II
    return (f"r=0 {_fmt(e['0'])}, best small {e[best]['mean']:.3f}, full {_fmt(e['full'])} (the paper: r=0 "
            f"{t2[0].efficiency:.2f}, r=16 {t2[16].efficiency:.2f}, full {t2['full'].efficiency:.2f})",
            NOT_HELD if little is False else _verdict(outcomes),
            f"best small rank: r = {best}; " + ("gain beyond r = 16 not measured" if little is None else
                                                "less than 5 % gain beyond r = 16" if little else
                                                "5 % or more gain beyond r = 16"))


@claim("Larger backbones and longer contexts help, saturating near K = 20", "yes (Fig. 8)", "08_context_and_backbone")
def backbone_context(r: Results) -> Judgement:
    r08 = r["08_context_and_backbone"]
    _need_plateau(r08.get("budget_check"), ["llm_crdt"], "the context and backbone study")
    eff = {(int(v["layers"]), int(v["context_len"])): v for v in r08["smollm2"]}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    _need(len(layers) > 1 and len(ks) > 1, "the study has one backbone size or one context length")
    k_ref = 20 if 20 in ks else ks[-1]
    bigger = _compare(eff[(layers[-1], k_ref)], eff[(layers[0], k_ref)])
    mean_k = {k: np.mean([eff[(n, k)]["mean"] for n in layers]) for k in ks}
    rising = [_compare(eff[(n, k_ref)], eff[(n, ks[0])]) for n in layers]
    after = [k for k in ks if k > k_ref]
    flat = all(abs(_gain(mean_k[k], mean_k[k_ref])) < 5.0 for k in after) if after else None
    return (f"{layers[0]}→{layers[-1]} layers at K={k_ref}: {eff[(layers[0], k_ref)]['mean']:.3f}→"
            f"{eff[(layers[-1], k_ref)]['mean']:.3f}; mean over sizes by K: "
            + ", ".join(f"{k}: {v:.3f}" for k, v in mean_k.items()),
            NOT_HELD if flat is False else _verdict([bigger] + rising),
            f"the deepest backbone against the shallowest: {_WORD[bigger]}; K = {k_ref} against K = {ks[0]}, "
            f"per depth: {', '.join(_WORD[o] for o in rising)}; "
            + (f"nothing measured beyond K = {k_ref}" if flat is None else
               f"{'flat' if flat else 'not flat'} (within 5 %) beyond K = {k_ref}"))


@claim("Efficiency rises then falls with height", "yes (Fig. 5 (d))", "04_system_settings_height")
def height(r: Results) -> Judgement:
    res = r["04_system_settings_height"]
    h = res["methods"]["llm_crdt"]
    _need_plateau(res.get("budget_check"), ["llm_crdt"], "the height sweep")
    vals = list(h)
    _need(len(vals) > 2, "the height sweep has fewer than three values")
    means = [h[v]["mean"] for v in vals]
    peak = int(np.argmax(means))
    interior = 0 < peak < len(vals) - 1
    # Interior peak: it must stand above both ends. Peak at an end: it goes against the claim if
    # it stands above every other value.
    outcomes = ([_compare(h[vals[peak]], h[vals[0]]), _compare(h[vals[peak]], h[vals[-1]])] if interior
                else [-1 if all(_compare(h[vals[peak]], h[v]) > 0 for v in vals if v != vals[peak]) else 0])
    return ", ".join(f"H={v}: {_fmt(h[v])}" for v in vals), _verdict(outcomes), f"LLM-CRDT peaks at H = {vals[peak]}"


def judge(text: str, paper: str, page: str, fn: Callable[[Results], Judgement], results: Results) -> dict[str, str]:
    """One claim's row; "not tested" only for a page that has not run, a point the profile does not
    measure, or a model not at its plateau."""
    try:
        ours, verdict, note = fn(results)
    except Missing as e:
        ours, verdict, note = "–", None, (f"page {e} has not run at this profile (make book PROFILE="
                                          f"{results.profile})")
    except (_NotAtPlateau, _NotMeasured) as e:
        ours, verdict, note = "–", None, str(e)
    return _row(text, paper, ours, verdict, note, page)


def _context_rows(r03: dict | None) -> list[dict[str, str]]:
    """Our own rows, not claims of the paper: where each method stands."""
    if not r03:
        return [_row("Each method's share of the upper bound; LLM-CRDT against the planner", "–", "–", None,
                     "page 03_offline_comparison has not run at this profile", "03_offline_comparison")]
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


def claims_table(profile: str) -> list[dict[str, str]]:
    """One row per claim of the paper (:data:`CLAIMS`), the ceiling audit and our own context rows,
    from ``results/<profile>/*``."""
    results = Results(profile)
    rows = [judge(*c, results) for c in CLAIMS]
    rows += _ceiling_rows(results.get("01_system_model"), results.get("03_offline_comparison"),
                          results.get("07_lora_rank"))
    return rows + _context_rows(results.get("03_offline_comparison"))

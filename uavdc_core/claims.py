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


import numpy as np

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
    from .experiments import LABELS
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
    from .experiments import LABELS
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


def claims_table(profile: str) -> list[dict[str, str]]:
    """One row per claim of the paper, plus our own context rows, from ``results/<profile>/*``."""
    r03 = load_results("03_offline_comparison", profile)
    r05 = load_results("05_dataset_quality", profile)
    r06 = load_results("06_scheduler_comparison", profile)
    r07 = load_results("07_lora_rank", profile)
    r08 = load_results("08_context_and_backbone", profile)
    sweeps = {s: load_results(f"04_system_settings_{s}", profile) for s in ("n_devices", "d_max", "omega_max", "height")}
    rows: list[dict[str, str]] = []

    def guard(make, claim, paper, page):
        try:
            row = make()
        except (TypeError, KeyError, AttributeError):  # a results file this claim needs is missing
            row = _row(claim, paper, "–", None, "a results file it needs is missing")
        except _NotAtPlateau as e:
            row = _row(claim, paper, "–", None, str(e))
        return {**row, "page": page}

    def beats_all():
        m = r03["methods"]
        _need_plateau(r03.get("budget_check"), m, "the offline comparison")
        others = {k: v for k, v in m.items() if k != "llm_crdt"}
        best = max(others, key=lambda k: others[k]["mean"])
        outcomes = {k: _compare(m["llm_crdt"], v) for k, v in others.items()}
        above = [k for k, o in outcomes.items() if o < 0]
        return _row("LLM-CRDT beats every benchmark", "yes (Fig. 4, Fig. 5)",
                    f"LLM-CRDT {_fmt(m['llm_crdt'])} vs the best other ({_label(best)}) {_fmt(others[best])}",
                    _verdict(list(outcomes.values())),
                    f"significantly above LLM-CRDT: {_labels(above)}" if above else "")
    rows.append(guard(beats_all, "LLM-CRDT beats every benchmark", "yes (Fig. 4, Fig. 5)", "03_offline_comparison"))

    def gain_over_dt(sweep_names, claim, paper):
        def make():
            for s in sweep_names:
                _need_plateau(sweeps[s].get("budget_check"), ["llm_crdt", "dt"], f"the {_SWEEP_NAME[s]}")
            gains = [g for s in sweep_names for g in sweeps[s]["gain_over_dt_pct"].values() if g is not None]
            if not gains:
                raise KeyError(claim)
            best = float(np.nanmax(gains))
            outcomes = [_compare(sweeps[s]["methods"]["llm_crdt"][v], sweeps[s]["methods"]["dt"][v])
                        for s in sweep_names for v in sweeps[s]["methods"]["llm_crdt"]]
            return _row(claim, paper, f"up to {best:.1f} % (max over the sweep values)", _verdict(outcomes, "some"),
                        f"sweep values with disjoint intervals: {sum(o != 0 for o in outcomes)} of {len(outcomes)}")
        return guard(make, claim, paper, f"04_system_settings_{sweep_names[-1]}")

    rows.append(gain_over_dt(list(sweeps), "LLM-CRDT up to 36.7 % more efficient than DT", "36.7 % (Fig. 5)"))
    rows.append(gain_over_dt(["n_devices"], "LLM-CRDT over DT across device counts", "29.5 % (Fig. 5 (a))"))
    rows.append(gain_over_dt(["height"], "LLM-CRDT over DT across heights", "25 % (Fig. 5 (d))"))

    def theorem1():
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
        return _row("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC",
                    f"DT {_fmt(m['dt'])} vs the SAC dataset's episodes {_fmt(b)} (SAC, last checkpoint: "
                    f"{_fmt(m['sac'])})", verdict, note)
    rows.append(guard(theorem1, "DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC", "03_offline_comparison"))

    def td3_dataset():
        q = r05["quality"]
        _need_plateau(r05.get("budget_check"), ["llm_crdt", "llm_dt", "dt"], "the dataset study")
        same = _overlap(q["td3"]["llm_crdt"], q["sac"]["llm_crdt"])
        beats = [_compare(q["td3"]["llm_crdt"], q["sac"][m]) for m in ("llm_dt", "dt")]
        verdict = NOT_HELD if not same else _verdict(beats)
        return _row("LLM-CRDT on the weaker TD3 dataset matches itself on SAC and beats LLM-DT and DT on SAC",
                    "yes (Fig. 6 (b))",
                    f"TD3: {_fmt(q['td3']['llm_crdt'])}; SAC: {_fmt(q['sac']['llm_crdt'])}; LLM-DT(SAC) "
                    f"{_fmt(q['sac']['llm_dt'])}; DT(SAC) {_fmt(q['sac']['dt'])}", verdict,
                    ("its TD3 and SAC intervals overlap" if same else "its TD3 and SAC intervals are disjoint")
                    + "; on TD3 against LLM-DT and DT on SAC: "
                    + ", ".join(f"{_label(m)} {_WORD[o]}" for m, o in zip(("llm_dt", "dt"), beats)))
    rows.append(guard(td3_dataset, "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC",
                      "yes (Fig. 6 (b))", "05_dataset_quality"))

    def low_data():
        qn = r05["quantity"]
        _need_plateau(r05.get("budget_check"), ["llm_crdt"], "the dataset study")
        low = [f for f in qn if float(f) < 0.4]
        if not low:
            raise KeyError("no fraction below 40 %")
        outcomes = [_compare(qn[f][m], qn[f]["dt"]) for f in low for m in ("llm_dt", "llm_crdt")]
        ours = "; ".join(f"{100 * float(f):.0f} %: DT {qn[f]['dt']['mean']:.3f}, LLM-DT {qn[f]['llm_dt']['mean']:.3f}, "
                         f"LLM-CRDT {qn[f]['llm_crdt']['mean']:.3f}" for f in low)
        return _row("Below 40 % of the data DT stalls while the LLM variants do not", "yes (Fig. 6 (c))", ours,
                    _verdict(outcomes))
    rows.append(guard(low_data, "Below 40 % of the data DT stalls while the LLM variants do not", "yes (Fig. 6 (c))",
                      "05_dataset_quality"))

    def scheduler():
        # Judged at Table I's system, where the flight policy is the main comparison's LLM-CRDT with
        # its budget check; the sweep's gains, from study-budget models, are shown beside it.
        _need_plateau(r03.get("budget_check"), ["llm_crdt"], "the offline comparison")
        t1 = r06["table_i"]
        outcomes = [_compare(t1["optimal"]["llm_crdt"], t1[s]["llm_crdt"]) for s in t1 if s != "optimal"]
        gains = r06["table_i_gain_pct"]["llm_crdt"]
        sweep = [g for d in r06["gain_pct"].values() for g in d.values() if g is not None]
        return _row("The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 % (Fig. 7)",
                    "at Table I's system, LLM-CRDT flying: " + ", ".join(f"{g:+.1f} % over {s.replace('_', '-')}"
                                                                          for s, g in gains.items()),
                    _verdict(outcomes),
                    f"baselines beaten with disjoint intervals: {sum(o > 0 for o in outcomes)} of {len(outcomes)}; "
                    f"the device-count sweep (study budgets, not judged): {min(sweep):+.1f} % to {max(sweep):+.1f} %"
                    + (f"; more covered devices than RBs in {100 * r06['rb_contention']['share_contended']:.1f} % of "
                       "the planner's slots" if r06.get("rb_contention") else ""))
    rows.append(guard(scheduler, "The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 % (Fig. 7)",
                      "06_scheduler_comparison"))

    def lora():
        e = r07["efficiency"]
        _need_plateau(r07.get("budget_check"), ["llm_crdt"], "the LoRA-rank study")
        small = [r for r in ("8", "16", "24", "32") if r in e]
        if "0" not in e or "full" not in e or not small:
            raise KeyError("ranks")
        best = max(small, key=lambda r: e[r]["mean"])
        best_small = e[best]["mean"]
        outcomes = [_compare(e[best], e["0"]), _compare(e[best], e["full"])]
        beyond = [e[r]["mean"] for r in ("24", "32") if r in e]
        little = (None if "16" not in e or not beyond
                  else _gain(max(beyond), e["16"]["mean"]) < 5.0)
        return _row("A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16",
                    "r=0: 1.17, r=16: 2.30, full: 1.78 (Table II)",
                    f"r=0 {_fmt(e['0'])}, best small {best_small:.3f}, full {_fmt(e['full'])}",
                    NOT_HELD if little is False else _verdict(outcomes),
                    f"best small rank: r = {best}; "
                    + ("gain beyond r = 16 not measured" if little is None else
                       "less than 5 % gain beyond r = 16" if little else "5 % or more gain beyond r = 16"))
    rows.append(guard(lora, "A small LoRA rank beats freezing and full fine-tuning", "Table II", "07_lora_rank"))

    def backbone_context():
        _need_plateau(r08.get("budget_check"), ["llm_crdt"], "the context and backbone study")
        eff = {}
        for key, v in r08["efficiency"].items():  # "smollm2:<layers>|<K>"; the layer count is the size axis
            name, k = key.split("|")
            if name.startswith("smollm2:"):
                eff[(int(name.split(":")[1]), int(k))] = v
        layers = sorted({n for n, _ in eff})
        ks = sorted({k for _, k in eff})
        k_ref = 20 if 20 in ks else ks[-1]
        bigger = _compare(eff[(layers[-1], k_ref)], eff[(layers[0], k_ref)])
        mean_k = {k: np.mean([eff[(n, k)]["mean"] for n in layers]) for k in ks}
        rising = [_compare(eff[(n, k_ref)], eff[(n, ks[0])]) for n in layers]
        after = [k for k in ks if k > k_ref]
        flat = all(abs(_gain(mean_k[k], mean_k[k_ref])) < 5.0 for k in after) if after else None
        return _row("Larger backbones and longer contexts help, saturating near K = 20", "yes (Fig. 8)",
                    f"{layers[0]}→{layers[-1]} layers at K={k_ref}: {eff[(layers[0], k_ref)]['mean']:.3f}→"
                    f"{eff[(layers[-1], k_ref)]['mean']:.3f}; mean over sizes by K: "
                    + ", ".join(f"{k}: {v:.3f}" for k, v in mean_k.items()),
                    NOT_HELD if flat is False else _verdict([bigger] + rising),
                    f"the deepest backbone against the shallowest: {_WORD[bigger]}; K = {k_ref} against K = {ks[0]}, "
                    f"per depth: {', '.join(_WORD[o] for o in rising)}; "
                    + ("nothing measured beyond K = %d" % k_ref if flat is None else
                       f"{'flat' if flat else 'not flat'} (within 5 %) beyond K = {k_ref}"))
    rows.append(guard(backbone_context, "Larger backbones and longer contexts help, up to K = 20", "yes (Fig. 8)",
                      "08_context_and_backbone"))

    def height():
        h = sweeps["height"]["methods"]["llm_crdt"]
        _need_plateau(sweeps["height"].get("budget_check"), ["llm_crdt"], "the height sweep")
        vals = list(h)
        means = [h[v]["mean"] for v in vals]
        peak = int(np.argmax(means))
        interior = 0 < peak < len(vals) - 1
        # Interior peak: it must stand above both ends. Peak at an end: it goes against the claim
        # if it stands above every other value.
        outcomes = ([_compare(h[vals[peak]], h[vals[0]]), _compare(h[vals[peak]], h[vals[-1]])] if interior
                    else [-1 if all(_compare(h[vals[peak]], h[v]) > 0 for v in vals if v != vals[peak]) else 0])
        return _row("Efficiency rises then falls with height", "yes (Fig. 5 (d))",
                    ", ".join(f"H={v}: {_fmt(h[v])}" for v in vals), _verdict(outcomes),
                    f"LLM-CRDT peaks at H = {vals[peak]}")
    rows.append(guard(height, "Efficiency rises then falls with height", "yes (Fig. 5 (d))", "04_system_settings_height"))
    rows += _ceiling_rows(load_results("01_system_model", profile), r03, r07)

    # Our own context rows.
    if r03:
        bound = r03["upper_bound"]
        for m, s in r03["methods"].items():
            rows.append(_row(f"{_label(m)}: share of the efficiency upper bound", "–",
                             f"{100 * s['mean'] / bound:.1f} % of {bound:.3f} MB/J", MEASURED, "",
                             "03_offline_comparison"))
        planner = r03["reference"]["planner"]
        rows.append(_row("LLM-CRDT against the full-knowledge planner", "–",
                         f"LLM-CRDT {_fmt(r03['methods']['llm_crdt'])} vs planner {_fmt(planner)}",
                         MEASURED, "the planner reads device positions, hidden from the learned methods",
                         "03_offline_comparison"))
        rnd = r03["reference"]["random"]
        side = {m: _compare(v, rnd) for m, v in r03["methods"].items()}
        names = lambda o: _labels(m for m, x in side.items() if x == o) or "none"  # noqa: E731
        rows.append(_row("Learned methods against the random policy", "–",
                         f"above: {names(1)}; below: {names(-1)}; overlapping: {names(0)} (random {_fmt(rnd)})",
                         MEASURED, "below the random policy, a method has not learned to fly at this profile's budget",
                         "03_offline_comparison"))
    else:
        rows.append(_row("Each method's share of the upper bound; LLM-CRDT against the planner", "–", "–", None,
                         "a results file it needs is missing", "03_offline_comparison"))
    return rows

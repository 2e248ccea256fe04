"""The paper's claims (abstract and Section V) checked against the results files of the book.

Each claim becomes one row: the paper's figure, ours with its interval, and a verdict:

* ``held`` -- every comparison the claim makes goes its way with disjoint 95 % intervals (for an
  "up to" claim: at least one sweep value does, and none goes against it);
* ``did not hold`` -- at least one comparison goes against the claim with disjoint intervals (or,
  for a claim of equality, the intervals are disjoint);
* ``inconclusive`` -- the intervals overlap: at this profile's seeds and budgets the data cannot
  tell the claim from its opposite;
* ``not tested at this profile`` -- a results file it needs is missing, or a model it compares is
  not shown to be at its plateau (page 03's budget check; the studies have none at a CPU's budget).

Verdicts judge the direction of a claim (who beats whom, where a curve peaks); magnitudes are laid
side by side for the reader to compare. An interval from a single seed is unknown, never zero.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)


import numpy as np

from .results import load_results

__all__ = ["claims_table", "VERDICTS"]

VERDICTS = ("held", "did not hold", "inconclusive", "not tested at this profile", "measured")
HELD, NOT_HELD, INCONCLUSIVE, NOT_TESTED, MEASURED = VERDICTS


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


def _need_plateau(budget: dict | None, methods, where: str) -> None:
    from .experiments import LABELS
    if not budget:
        raise _NotAtPlateau(f"{where} has no budget check at this profile: its models are not shown "
                            "to be at their plateau")
    bad = [LABELS.get(m, m) for m in methods if not budget.get(m, {}).get("at_plateau")]
    if bad:
        raise _NotAtPlateau(f"not at plateau at this profile's budget: {', '.join(bad)}")


def _row(claim: str, paper: str, ours: str, verdict: str | None, note: str = "") -> dict[str, str]:
    return {"claim": claim, "paper": paper, "ours": ours, "verdict": verdict or NOT_TESTED, "note": note}


def _gain(a: float, b: float) -> float:
    return 100.0 * (a / b - 1.0) if b > 0 else float("nan")


def claims_table(profile: str) -> list[dict[str, str]]:
    """One row per claim of the paper, plus our own context rows, from ``results/<profile>/*``."""
    r03 = load_results("03_offline_comparison", profile)
    r05 = load_results("05_dataset_quality", profile)
    r06 = load_results("06_scheduler_comparison", profile)
    r07 = load_results("07_lora_rank", profile)
    r08 = load_results("08_context_and_backbone", profile)
    sweeps = {s: load_results(f"04_system_settings_{s}", profile) for s in ("n_devices", "d_max", "omega_max", "height")}
    rows: list[dict[str, str]] = []

    def guard(make, claim, paper):
        try:
            return make()
        except (TypeError, KeyError, AttributeError):  # a results file this claim needs is missing
            return _row(claim, paper, "–", None)
        except _NotAtPlateau as e:
            return _row(claim, paper, "–", None, str(e))

    def beats_all():
        m = r03["methods"]
        _need_plateau(r03.get("budget_check"), m, "the offline comparison")
        others = {k: v for k, v in m.items() if k != "llm_crdt"}
        best = max(others, key=lambda k: others[k]["mean"])
        outcomes = {k: _compare(m["llm_crdt"], v) for k, v in others.items()}
        above = [k for k, o in outcomes.items() if o < 0]
        return _row("LLM-CRDT beats every benchmark", "yes (Fig. offlineAlgs, sys_settings_EE)",
                    f"LLM-CRDT {_fmt(m['llm_crdt'])} vs best other ({best}) {_fmt(others[best])}",
                    _verdict(list(outcomes.values())),
                    f"significantly above LLM-CRDT: {', '.join(above)}" if above else "")
    rows.append(guard(beats_all, "LLM-CRDT beats every benchmark", "yes"))

    def gain_over_dt(sweep_names, claim, paper):
        def make():
            for s in sweep_names:
                _need_plateau(sweeps[s].get("budget_check"), ["llm_crdt", "dt"], f"the {s} sweep")
            gains = [g for s in sweep_names for g in sweeps[s]["gain_over_dt_pct"].values() if g is not None]
            if not gains:
                raise KeyError(claim)
            best = float(np.nanmax(gains))
            outcomes = [_compare(sweeps[s]["methods"]["llm_crdt"][v], sweeps[s]["methods"]["dt"][v])
                        for s in sweep_names for v in sweeps[s]["methods"]["llm_crdt"]]
            return _row(claim, paper, f"up to {best:.1f} % (max over the sweep values)", _verdict(outcomes, "some"),
                        f"sweep values with disjoint intervals: {sum(o != 0 for o in outcomes)} of {len(outcomes)}")
        return guard(make, claim, paper)

    rows.append(gain_over_dt(list(sweeps), "LLM-CRDT up to 36.7 % more efficient than DT", "36.7 %"))
    rows.append(gain_over_dt(["n_devices"], "LLM-CRDT over DT across device counts", "29.5 %"))
    rows.append(gain_over_dt(["height"], "LLM-CRDT over DT across heights", "25 %"))

    def theorem1():
        m, b = r03["methods"], r03["behaviour_dataset"]
        _need_plateau(r03.get("budget_check"), ["dt"], "the offline comparison")
        same = _overlap(m["dt"], b)
        return _row("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC",
                    f"DT {_fmt(m['dt'])} vs the SAC dataset's episodes {_fmt(b)} (SAC, last checkpoint: "
                    f"{_fmt(m['sac'])})", HELD if same else NOT_HELD,
                    "intervals overlap" if same else "")
    rows.append(guard(theorem1, "DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC"))

    def td3_dataset():
        q = r05["quality"]
        _need_plateau(r05.get("budget_check"), ["llm_crdt", "llm_dt", "dt"], "the dataset study")
        same = _overlap(q["td3"]["llm_crdt"], q["sac"]["llm_crdt"])
        beats = [_compare(q["td3"]["llm_crdt"], q["sac"][m]) for m in ("llm_dt", "dt")]
        verdict = NOT_HELD if not same else _verdict(beats)
        return _row("LLM-CRDT on the weaker TD3 dataset matches itself on SAC and beats LLM-DT and DT on SAC",
                    "yes (Fig. Data_QA b)",
                    f"TD3: {_fmt(q['td3']['llm_crdt'])}; SAC: {_fmt(q['sac']['llm_crdt'])}; LLM-DT(SAC) "
                    f"{_fmt(q['sac']['llm_dt'])}; DT(SAC) {_fmt(q['sac']['dt'])}", verdict,
                    f"matches (intervals overlap): {same}; above LLM-DT, DT on SAC (+1 disjoint above, "
                    f"0 overlap, -1 below): {beats}")
    rows.append(guard(td3_dataset, "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC", "yes"))

    def low_data():
        qn = r05["quantity"]
        _need_plateau(r05.get("budget_check"), ["llm_crdt"], "the dataset study")
        low = [f for f in qn if float(f) < 0.4]
        if not low:
            raise KeyError("no fraction below 40 %")
        outcomes = [_compare(qn[f][m], qn[f]["dt"]) for f in low for m in ("llm_dt", "llm_crdt")]
        ours = "; ".join(f"{100 * float(f):.0f} %: DT {qn[f]['dt']['mean']:.3f}, LLM-DT {qn[f]['llm_dt']['mean']:.3f}, "
                         f"LLM-CRDT {qn[f]['llm_crdt']['mean']:.3f}" for f in low)
        return _row("Below 40 % of the data DT stalls while the LLM variants do not", "yes (Fig. Data_QA c)", ours,
                    _verdict(outcomes))
    rows.append(guard(low_data, "Below 40 % of the data DT stalls while the LLM variants do not", "yes"))

    def scheduler():
        _need_plateau(r06.get("budget_check"), ["llm_crdt"], "the scheduler study")
        gains = [g for d in r06["gain_pct"].values() for g in d.values() if g is not None]
        res = r06["results"]
        outcomes = [_compare(res[v]["optimal"][ctrl], res[v][sched][ctrl])
                    for v in res for sched in res[v] if sched != "optimal" for ctrl in res[v][sched]]
        return _row("The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 %",
                    f"gains {min(gains):.1f} % to {max(gains):.1f} %", _verdict(outcomes, "some"),
                    f"comparisons (scheduler x value x controller) with disjoint intervals: "
                    f"{sum(o != 0 for o in outcomes)} of {len(outcomes)}")
    rows.append(guard(scheduler, "The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 %"))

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
                    "r=0: 1.17, r=16: 2.30, full: 1.78 (Table IV)",
                    f"r=0 {_fmt(e['0'])}, best small {best_small:.3f}, full {_fmt(e['full'])}",
                    NOT_HELD if little is False else _verdict(outcomes),
                    f"best small rank {best}; little gain beyond 16: {little}")
    rows.append(guard(lora, "A small LoRA rank beats freezing and full fine-tuning", "Table IV"))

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
        return _row("Larger backbones and longer contexts help, saturating near K = 20", "yes (Fig. LLMs_contextLen)",
                    f"{layers[0]}→{layers[-1]} layers at K={k_ref}: {eff[(layers[0], k_ref)]['mean']:.3f}→"
                    f"{eff[(layers[-1], k_ref)]['mean']:.3f}; mean over sizes by K: "
                    + ", ".join(f"{k}: {v:.3f}" for k, v in mean_k.items()),
                    NOT_HELD if flat is False else _verdict([bigger] + rising),
                    f"bigger (+1 disjoint above, 0 overlap, -1 below): {bigger}; longer, per size: {rising}; "
                    f"flat after K={k_ref}: {flat}")
    rows.append(guard(backbone_context, "Larger backbones and longer contexts help, up to K = 20", "yes"))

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
        return _row("Efficiency rises then falls with height", "yes (Fig. sys_settings_EE d)",
                    ", ".join(f"H={v}: {_fmt(h[v])}" for v in vals), _verdict(outcomes),
                    f"LLM-CRDT peaks at H = {vals[peak]}")
    rows.append(guard(height, "Efficiency rises then falls with height", "yes"))

    # Our own context rows.
    if r03:
        bound = r03["upper_bound"]
        for m, s in r03["methods"].items():
            rows.append({"claim": f"{m}: share of the efficiency upper bound", "paper": "–",
                         "ours": f"{100 * s['mean'] / bound:.1f} % of {bound:.3f}", "verdict": MEASURED, "note": ""})
        planner = r03["reference"]["planner"]
        rows.append({"claim": "LLM-CRDT against the full-knowledge planner", "paper": "–",
                     "ours": f"LLM-CRDT {_fmt(r03['methods']['llm_crdt'])} vs planner {_fmt(planner)}",
                     "verdict": MEASURED, "note": "the planner reads device positions, hidden from the learned methods"})
        rnd = r03["reference"]["random"]
        side = {m: _compare(v, rnd) for m, v in r03["methods"].items()}
        names = lambda o: ", ".join(m for m, x in side.items() if x == o) or "none"  # noqa: E731
        rows.append({"claim": "Learned methods against the random policy", "paper": "–",
                     "ours": f"above: {names(1)}; below: {names(-1)}; overlapping: {names(0)} (random {_fmt(rnd)})",
                     "verdict": MEASURED,
                     "note": "below the random policy, a method has not learned to fly at this profile's budget"})
    else:
        rows.append(_row("Each method's share of the upper bound; LLM-CRDT against the planner", "–", "–", None))
    return rows

"""The paper's claims (abstract and Section V) checked against the results files of the book.

Each claim becomes one row: the paper's figure, ours with its interval, and a verdict --
``held``, ``did not hold`` or ``not tested at this profile`` (a results file it needs is missing).
Verdicts judge the direction of a claim (who beats whom, where a curve peaks); magnitudes are laid
side by side for the reader to compare. "Overlap" means the two 95 % intervals overlap.
"""
from __future__ import annotations


import numpy as np

from .results import load_results

__all__ = ["claims_table", "VERDICTS"]

VERDICTS = ("held", "did not hold", "not tested at this profile", "measured")


def _fmt(s: dict | None) -> str:
    if not s:
        return "–"
    ci = s.get("ci95")
    return f"{s['mean']:.3f}" + ("" if ci is None or (isinstance(ci, float) and np.isnan(ci)) else f" ± {ci:.3f}")


def _overlap(a: dict, b: dict) -> bool:
    ca, cb = np.nan_to_num(a.get("ci95") or 0.0), np.nan_to_num(b.get("ci95") or 0.0)
    return abs(a["mean"] - b["mean"]) <= ca + cb


def _row(claim: str, paper: str, ours: str, held: bool | None, note: str = "") -> dict[str, str]:
    verdict = VERDICTS[2] if held is None else (VERDICTS[0] if held else VERDICTS[1])
    return {"claim": claim, "paper": paper, "ours": ours, "verdict": verdict, "note": note}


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
        except (TypeError, KeyError):  # a results file this claim needs is missing
            return _row(claim, paper, "–", None)

    def beats_all():
        m = r03["methods"]
        others = {k: v for k, v in m.items() if k != "llm_crdt"}
        best = max(others, key=lambda k: others[k]["mean"])
        held = m["llm_crdt"]["mean"] > others[best]["mean"]
        return _row("LLM-CRDT beats every benchmark", "yes (Fig. offlineAlgs, sys_settings_EE)",
                    f"LLM-CRDT {_fmt(m['llm_crdt'])} vs best other ({best}) {_fmt(others[best])}", held,
                    "intervals overlap" if _overlap(m["llm_crdt"], others[best]) else "")
    rows.append(guard(beats_all, "LLM-CRDT beats every benchmark", "yes"))

    def gain_over_dt(sweep_names, claim, paper):
        def make():
            gains = [g for s in sweep_names for g in sweeps[s]["gain_over_dt_pct"].values() if g is not None]
            if not gains:
                raise KeyError(claim)
            best = float(np.nanmax(gains))
            return _row(claim, paper, f"up to {best:.1f} % (max over the sweep values)", best > 0)
        return guard(make, claim, paper)

    rows.append(gain_over_dt(list(sweeps), "LLM-CRDT up to 36.7 % more efficient than DT", "36.7 %"))
    rows.append(gain_over_dt(["n_devices"], "LLM-CRDT over DT across device counts", "29.5 %"))
    rows.append(gain_over_dt(["height"], "LLM-CRDT over DT across heights", "25 %"))

    def theorem1():
        m, b = r03["methods"], r03["behaviour_dataset"]
        held = _overlap(m["dt"], b)
        return _row("DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC",
                    f"DT {_fmt(m['dt'])} vs the SAC dataset's episodes {_fmt(b)} (SAC, last checkpoint: "
                    f"{_fmt(m['sac'])})", held, "intervals overlap" if held else "")
    rows.append(guard(theorem1, "DT performs like its behaviour policy (Theorem 1)", "DT ≈ SAC"))

    def td3_dataset():
        q = r05["quality"]
        same = _overlap(q["td3"]["llm_crdt"], q["sac"]["llm_crdt"])
        beats = q["td3"]["llm_crdt"]["mean"] > max(q["sac"]["llm_dt"]["mean"], q["sac"]["dt"]["mean"])
        return _row("LLM-CRDT on the weaker TD3 dataset matches itself on SAC and beats LLM-DT and DT on SAC",
                    "yes (Fig. Data_QA b)",
                    f"TD3: {_fmt(q['td3']['llm_crdt'])}; SAC: {_fmt(q['sac']['llm_crdt'])}; LLM-DT(SAC) "
                    f"{_fmt(q['sac']['llm_dt'])}; DT(SAC) {_fmt(q['sac']['dt'])}", same and beats,
                    f"matches: {same}; beats both: {beats}")
    rows.append(guard(td3_dataset, "LLM-CRDT on TD3 data matches itself on SAC and beats LLM-DT/DT on SAC", "yes"))

    def low_data():
        qn = r05["quantity"]
        low = [f for f in qn if float(f) < 0.4]
        if not low:
            raise KeyError("no fraction below 40 %")
        held = all(qn[f]["llm_crdt"]["mean"] > qn[f]["dt"]["mean"] and qn[f]["llm_dt"]["mean"] > qn[f]["dt"]["mean"]
                   for f in low)
        ours = "; ".join(f"{100 * float(f):.0f} %: DT {qn[f]['dt']['mean']:.3f}, LLM-DT {qn[f]['llm_dt']['mean']:.3f}, "
                         f"LLM-CRDT {qn[f]['llm_crdt']['mean']:.3f}" for f in low)
        return _row("Below 40 % of the data DT stalls while the LLM variants do not", "yes (Fig. Data_QA c)", ours, held)
    rows.append(guard(low_data, "Below 40 % of the data DT stalls while the LLM variants do not", "yes"))

    def scheduler():
        gains = [g for d in r06["gain_pct"].values() for g in d.values() if g is not None]
        held = min(gains) >= 0
        return _row("The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 %",
                    f"gains {min(gains):.1f} % to {max(gains):.1f} %", held)
    rows.append(guard(scheduler, "The optimal scheduler beats the baselines (by up to 55 %)", "up to 55 %"))

    def lora():
        e = r07["efficiency"]
        small = [r for r in ("8", "16", "24", "32") if r in e]
        if "0" not in e or "full" not in e or not small:
            raise KeyError("ranks")
        best_small = max(e[r]["mean"] for r in small)
        held = best_small > e["0"]["mean"] and best_small > e["full"]["mean"]
        beyond = [e[r]["mean"] for r in ("24", "32") if r in e]
        little = (None if "16" not in e or not beyond
                  else _gain(max(beyond), e["16"]["mean"]) < 5.0)
        return _row("A small LoRA rank beats freezing and full fine-tuning; little gain beyond r = 16",
                    "r=0: 1.17, r=16: 2.30, full: 1.78 (Table IV)",
                    f"r=0 {_fmt(e['0'])}, best small {best_small:.3f}, full {_fmt(e['full'])}",
                    held and (little is not False), f"little gain beyond 16: {little}")
    rows.append(guard(lora, "A small LoRA rank beats freezing and full fine-tuning", "Table IV"))

    def backbone_context():
        eff = {}
        for key, v in r08["efficiency"].items():  # "smollm2:<layers>|<K>"; the layer count is the size axis
            name, k = key.split("|")
            if name.startswith("smollm2:"):
                eff[(int(name.split(":")[1]), int(k))] = v
        layers = sorted({n for n, _ in eff})
        ks = sorted({k for _, k in eff})
        k_ref = 20 if 20 in ks else ks[-1]
        bigger = eff[(layers[-1], k_ref)]["mean"] > eff[(layers[0], k_ref)]["mean"]
        mean_k = {k: np.mean([eff[(n, k)]["mean"] for n in layers]) for k in ks}
        rising = mean_k[k_ref] > mean_k[ks[0]]
        after = [k for k in ks if k > k_ref]
        flat = all(abs(_gain(mean_k[k], mean_k[k_ref])) < 5.0 for k in after) if after else None
        return _row("Larger backbones and longer contexts help, saturating near K = 20", "yes (Fig. LLMs_contextLen)",
                    f"{layers[0]}→{layers[-1]} layers at K={k_ref}: {eff[(layers[0], k_ref)]['mean']:.3f}→"
                    f"{eff[(layers[-1], k_ref)]['mean']:.3f}; mean over sizes by K: "
                    + ", ".join(f"{k}: {v:.3f}" for k, v in mean_k.items()),
                    bigger and rising and (flat is not False), f"bigger helps: {bigger}; longer helps: {rising}; "
                                                               f"flat after K={k_ref}: {flat}")
    rows.append(guard(backbone_context, "Larger backbones and longer contexts help, up to K = 20", "yes"))

    def height():
        h = sweeps["height"]["methods"]["llm_crdt"]
        vals = list(h)
        means = [h[v]["mean"] for v in vals]
        peak = int(np.argmax(means))
        return _row("Efficiency rises then falls with height", "yes (Fig. sys_settings_EE d)",
                    ", ".join(f"H={v}: {m:.3f}" for v, m in zip(vals, means)), 0 < peak < len(vals) - 1,
                    f"LLM-CRDT peaks at H = {vals[peak]}")
    rows.append(guard(height, "Efficiency rises then falls with height", "yes"))

    # Our own context rows.
    if r03:
        bound = r03["upper_bound"]
        for m, s in r03["methods"].items():
            rows.append({"claim": f"{m}: share of the efficiency upper bound", "paper": "–",
                         "ours": f"{100 * s['mean'] / bound:.1f} % of {bound:.3f}", "verdict": VERDICTS[3], "note": ""})
        planner = r03["reference"]["planner"]
        rows.append({"claim": "LLM-CRDT against the full-knowledge planner", "paper": "–",
                     "ours": f"LLM-CRDT {_fmt(r03['methods']['llm_crdt'])} vs planner {_fmt(planner)}",
                     "verdict": VERDICTS[3], "note": "the planner reads device positions, hidden from the learned methods"})
    else:
        rows.append(_row("Each method's share of the upper bound; LLM-CRDT against the planner", "–", "–", None))
    return rows

"""The points each study claim needs: for a claim of the claims page (:mod:`uavdc_core.report.claims`),
the sentence saying why a study's grid ({"fractions": [...], "lora_ranks": [...], ...}, as a
:class:`~uavdc_core.pipeline.studies.StudyConfig` names them) cannot test it, or None where it can
(:data:`~uavdc_core.report.verdicts.Gap.GRID`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

__all__ = ["pct", "rank", "low_data", "lora", "context", "depth", "height"]


def pct(fs) -> str:
    """Shares of the dataset in words: "10 %, 40 %"."""
    return ", ".join(f"{100 * float(f):.0f} %" for f in fs)


def low_data(g: dict) -> str | None:
    """"Below 40 % of the data DT stalls": two shares below 40 %."""
    fr = sorted(float(f) for f in g["fractions"])
    low = [f for f in fr if f < 0.4]
    if len(low) > 1:
        return None
    return (f"its shares of the dataset ({pct(fr)}) cannot test " + ("the claim" if not low else "DT's stall")
            + " “below 40 %”: that needs two shares below 40 %")


def rank(k: str | int) -> int | str:
    """A LoRA rank as a results file keys it ("16", "full") as the profile writes it."""
    return k if k == "full" else int(k)


def lora(g: dict) -> str | None:
    """Table II's claim: rank 0, full fine-tuning, a small rank, and r = 16 with a rank above it."""
    ranks = [rank(k) for k in g["lora_ranks"]]
    ints = [k for k in ranks if k != "full"]
    missing = ([] if 0 in ints and "full" in ranks and any(k > 0 for k in ints) else
               ["rank 0, full fine-tuning and a small rank"])
    if 16 not in ints or not any(k > 16 for k in ints):
        missing.append(("a rank above r = 16" if 16 in ints else "r = 16 and a rank above it")
                       + ", for “little gain beyond r = 16”")
    shown = ", ".join("full fine-tuning" if k == "full" else f"r = {k}" for k in ranks)
    return f"its ranks ({shown}) cannot test the whole claim: it needs {' and '.join(missing)}" if missing else None


def context(g: dict) -> str | None:
    """Fig. 8's context claim: K = 20 and a K beyond it."""
    ks = sorted(int(k) for k in g["context_lens"])
    missing = [] if len(ks) > 1 else ["two context lengths"]
    if 20 not in ks or not any(k > 20 for k in ks):
        missing.append("K = 20 and a K above it, for “saturating near K = 20”")
    return (f"its context lengths (K = {', '.join(map(str, ks))}) cannot test the whole claim: it needs "
            f"{' and '.join(missing)}") if missing else None


def depth(g: dict) -> str | None:
    """Fig. 8's backbone claim: two depths."""
    ls = sorted(int(n) for n in g["backbone_layers"])
    return None if len(ls) > 1 else f"its backbone depths ({', '.join(map(str, ls))}) cannot test it: that needs two"


def height(g: dict) -> str | None:
    """Fig. 5 (d)'s rise and fall: three heights."""
    hs = list(g["height"])
    return None if len(hs) > 2 else (f"its heights ({', '.join(f'{float(h):g} m' for h in hs)}) cannot test a rise and "
                                     "a fall: that needs three heights or more")

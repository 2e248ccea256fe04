"""Page 05's sentences read from its results: whether the quality study's premise holds (the TD3 data
the weaker, flown by a trained agent), the models' shift between the datasets, and the DT family's order
on each dataset against the paper's (Fig. 6 (a), (b)), each step decided on its paired difference as the
claims page decides (:mod:`~.rules`). Moved out of :mod:`~.study_pages` (which re-exports them) for size."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words results; editing it retrains nothing (see cache.code_version)

from . import pages
from ..pipeline import experiments as ex

__all__ = ["premise_words", "untrained_flew_words", "shift_words", "PAPER_ORDER", "order_words", "step_words"]


def premise_words(returns: dict[str, dict], collecting: dict | None = None) -> str:
    """Whether the quality study's premise holds at this build: each seed's TD3 dataset weaker than its
    SAC dataset (``returns``: {"sac" / "td3": {seed: the mean return of its episodes}}), seed by seed and
    on average over the seeds, as the paper's Fig. 6 (b) takes it to be. The premise is a trained
    agent's weaker data, so a seed whose TD3 data an untrained actor flew (``collecting``: page 02's TD3
    record, :func:`~.behaviour_page.untrained_seeds`) meets it on no count of weakness (review 8, B-6)."""
    import numpy as np

    from .behaviour_page import untrained_seeds
    sac, td3 = returns["sac"], returns["td3"]
    weaker, n = [s for s in sac if td3[s] < sac[s]], len(sac)
    ms, mt = float(np.mean(list(sac.values()))), float(np.mean(list(td3.values())))
    avg = (f"averaged over the seeds, SAC {ms:.3f} and TD3 {mt:.3f} MB/J: the TD3 datasets are the "
           f"{'weaker' if mt < ms else 'stronger'} on average")
    untrained = {str(x) for x in untrained_seeds(collecting)}
    held = [s for s in weaker if str(s) not in untrained]
    flew = untrained_flew_words(collecting, n)
    if untrained and len(held) < len(weaker):
        which = ("on every seed" if len(weaker) == n else f"on {len(weaker)} of the {n} seeds "
                 f"({', '.join(map(str, weaker))}) only" if weaker else "on no seed")
        rest = (f"on {'that seed' if len(held) == 1 else 'those seeds'} alone ({', '.join(map(str, held))})" if held
                else "on no seed")
        return (f"The TD3 dataset is the weaker {which}; {flew}, so the paper's premise "
                f"(a trained agent's weaker data) holds {rest}; {avg}.")
    tail = f"; {flew}, where the paper's come from a trained TD3 agent" if flew else ""
    if len(weaker) == n:
        return f"On every seed the TD3 dataset is the weaker, as the paper's question assumes ({avg}){tail}."
    if not weaker:
        return (f"On no seed is the TD3 dataset the weaker ({avg}){tail}: the paper's premise does not hold at this "
                "build, so the comparison asks something else here.")
    return (f"The TD3 dataset is the weaker on {len(weaker)} of the {n} seeds ({', '.join(map(str, weaker))}) only: "
            f"the paper's premise holds on {'that seed' if len(weaker) == 1 else 'those seeds'} alone; {avg}{tail}.")


def untrained_flew_words(collecting: dict | None, n: int) -> str:
    """The seeds of ``n`` whose TD3 data an untrained actor flew (``collecting``: page 02's TD3 record),
    the collecting checkpoints' steps in brackets: "on every seed an untrained actor flew it (its collecting
    checkpoints: steps 0, 0 of 600; step 0 is the actor before any update, flown with the collection's
    action noise)"; "" where none did. The one place page 05 says it (review 9, B9-9: it was said twice)."""
    from .behaviour_page import untrained_seeds
    from .rules import and_list
    seeds = sorted(map(str, untrained_seeds(collecting)))
    if not seeds:
        return ""
    per = collecting["per_seed"]
    on = "every seed" if len(seeds) == n else f"seed{'s' * (len(seeds) > 1)} {and_list(seeds)}"
    steps = ", ".join(str(x["steps"]) for x in per)
    return (f"on {on} the untrained TD3 agent flew it (its collecting checkpoint{'s' * (len(per) > 1)}: "
            f"step{'s' * (len(per) > 1)} {steps} of {per[0]['of_steps']}; step 0 is its actor before any update, "
            "flown with the collection's action noise)")


def shift_words(q: dict[str, dict[str, dict]], returns: dict[str, dict] | None = None) -> str:
    """Each DT variant's model on its seed's TD3 dataset against the same seed's model on its SAC
    dataset, paired (``q``: {"sac" / "td3": {method: summary}}), decided as the claims page decides,
    and where a rise holds on a seed whose TD3 dataset is the weaker (``returns``, :func:`premise_words`')."""
    from .rules import paired_difference
    from .verdicts import WORD, paired_outcome
    parts, clear = [], []
    seeds = list((returns or {}).get("sac") or [])
    for m in ex.DT_FAMILY:
        diff = paired_difference(q["td3"][m], q["sac"][m])
        if diff is None:
            continue
        o = paired_outcome(diff, q["sac"][m]["mean"])
        per = ", ".join(pages.minus(f"{v:+.3f}") for v in diff["values"])
        parts.append(f"{ex.LABELS[m]} {pages.fmt_ci(diff, sign=True)} (per seed {per}), {WORD[o]}")
        weak = [s for i, s in enumerate(seeds) if i < len(diff["values"]) and returns["td3"][s] < returns["sac"][s]
                and diff["values"][i] > 0]
        if o == 1 and weak:
            clear.append(f"{ex.LABELS[m]}'s rise holds on seed {', '.join(map(str, weak))} too, where the TD3 "
                         "dataset is the weaker")
    if not parts:
        return ""
    return ("Each seed's model on its TD3 dataset against the same seed's model on its SAC dataset, paired (MB/J): "
            + "; ".join(parts) + "." + (f" {'; '.join(clear)}." if clear else ""))


PAPER_ORDER = ("llm_crdt", "llm_dt", "dt")
"""The paper's order of the DT family on either dataset (Fig. 6 (a), (b)): LLM-CRDT > LLM-DT > DT."""


def order_words(res: dict) -> str:
    """Page 05's DT family ranked by mean on each behaviour dataset (its results file, as a dict),
    and whether that is the paper's order: the claims judge LLM-CRDT against the others, and a
    reversed order among the rest would go unsaid. Each step of an order is decided as the claims
    page decides (:mod:`~.rules`): by the paired difference of the two methods' models of the same
    seed (:func:`~.study_pages.paired_table`), not by whether their own intervals overlap."""
    from .plotting import label
    from .rules import sides_words
    from .study_pages import CLOSE, mean_side   # late: study_pages re-exports this module

    parts = []
    for algo, methods in (res.get("quality") or {}).items():
        ranked = sorted((m for m in PAPER_ORDER if m in methods), key=lambda m: -methods[m]["mean"])
        if len(ranked) < 2:
            continue
        # a step of the means inside the ±5 % margin is close, not a verdict (review 12, B12-1; review 15, B15-3)
        level = [mean_side(100 * (methods[a]["mean"] / methods[b]["mean"] - 1)) == 0 if methods[b]["mean"] else False
                 for a, b in zip(ranked, ranked[1:])]
        order = f"{label(ranked[0])} {methods[ranked[0]]['mean']:.3f}" + "".join(
            f" {'≈' if eq else '>'} {label(m)} {methods[m]['mean']:.3f}" for m, eq in zip(ranked[1:], level))
        paper = [m for m in PAPER_ORDER if m in methods]
        same = tuple(ranked) == tuple(paper)
        levels = [f"{label(a)} against {label(b)}" for a, b, eq in zip(ranked, ranked[1:], level) if eq]
        reversed_level = not same and all(eq or paper.index(a) < paper.index(b)
                                          for a, b, eq in zip(ranked, ranked[1:], level))
        paired = ((res.get("paired") or {}).get("quality") or {}).get(algo) or {}
        steps = [step_words(a, b, methods, paired) for a, b in zip(ranked, ranked[1:])]
        shown = all(s.endswith(", above") or s.endswith("disjoint intervals") for s in steps)
        # each pair of the paper's order seed by seed, by the claims' one per-seed rule ("(2 of 2)")
        pairs = [(a, b) for i, a in enumerate(PAPER_ORDER) for b in PAPER_ORDER[i + 1:] if a in methods and b in methods]
        counts = [f"{label(a)} against {label(b)} {w}" for a, b in pairs if (w := sides_words(methods[a], methods[b]))]
        parts.append(f"on the {algo.upper()} data {order} (" + (
            ("the paper's order" + ("" if shown else " by the means alone")
             + (f", except {' and '.join(levels)}, close by the means ({CLOSE})" if levels else "")) if same else
            "not the paper's " + " > ".join(label(m) for m in PAPER_ORDER if m in methods)
            + (f", though each step against it is close by the means ({CLOSE})" if reversed_level else ""))
            + "; " + "; ".join(steps)
            + (f"; the paper's order seed by seed, {', '.join(counts)}" if counts else "") + ")")
    if not parts:
        return ""
    return ("By their means over training seeds (MB/J), the decision transformers rank " + "; ".join(parts)
            + f". ≈ marks a step of the means {CLOSE}. A step is shown only where its paired difference, each seed's "
              "two models on the same data, lies clear of zero and not wholly within ±5 % ({numref}`tbl-p05-paired`); "
              "elsewhere the order is the means' alone.")


def step_words(a: str, b: str, methods: dict[str, dict], paired: dict[str, dict]) -> str:
    """One step "a > b" of a ranking by means, decided on the paired difference a − b (``paired``:
    {"a-b": interval}, either way round): "DT − LLM-DT +0.015 ± 0.111, undecided"; without a paired
    difference, the two intervals (disjoint or not)."""
    from .plotting import label
    from .verdicts import WITHIN, WORD, compare, paired_outcome

    d = paired.get(f"{a}-{b}") or ({**paired[f"{b}-{a}"], "mean": -paired[f"{b}-{a}"]["mean"]}
                                   if f"{b}-{a}" in paired else None)
    if d is None:
        return f"{label(a)} and {label(b)}: " + ("disjoint intervals" if compare(methods[a], methods[b])
                                                 else "overlapping intervals, no paired difference")
    outcome = paired_outcome(d, methods[b]["mean"])
    said = f"{WORD[outcome]} of {label(b)}'s mean" if outcome == WITHIN else WORD[outcome]   # Table 12.1's words
    return f"{label(a)} − {label(b)} paired {pages.fmt_ci(d, sign=True)}, {said}"

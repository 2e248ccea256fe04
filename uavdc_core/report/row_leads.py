"""The reading a claims row's verdict rests on, which the row shows first (its :attr:`~.verdicts.ClaimRow.lead`),
the whole chain of what it measured folded beneath (review 17, B17-3): per row, the outcomes its verdict reads, each
with its number."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words results; editing it retrains nothing (see cache.code_version)

from . import rules
from .claim_words import gain_ends, label, paired_head
from .pages import fmt_ci
from .verdicts import WITHIN, WORD

__all__ = ["gain_ends", "CUT", "outcomes_lead", "point_gains_lead", "beats_lead", "scheduler_lead", "peak_lead", "peak_outcomes"]


def outcomes_lead(what: str, readings: dict[str, tuple[str, int]]) -> str:
    """The readings a verdict reads, each its paired number and outcome, in one clause a claims row shows first
    (review 17, B17-3; review 18, B18-3: the numbers too): "LLM-CRDT against each other method, paired by seed: TD3
    +12.0 % (95 % interval …): undecided, …"; ``readings``: {name: (its number in words, its outcome)}."""
    return f"{what}: " + ", ".join(f"{k} {x}: {WORD[o]}" if x else f"{k} {WORD[o]}" for k, (x, o) in readings.items())


CUT = "intervals cut at −100 %"
"""Said once at the end of a lead whose intervals reach below −100 % (a gain cannot)."""


def point_gains_lead(gains: dict, sweep: str, who: str, paper: str = "") -> str:
    """A sweep row's reading that decides (review 17, B17-3): LLM-CRDT's paired gain over ``who`` at each point
    (``gains``: :func:`~.rules.sweep_gains`' {point: (gain in %, outcome)}) with its interval's ends and outcome, a
    cut at −100 % said once (review 20, B20-5), then ``paper``, the paper's number against ours: "LLM-CRDT over DT,
    paired by seed, at each point (gain in %, 95 % interval): N = 10 +215.5 % (−100.0 to +544.1 %): undecided; …"."""
    ends = {v: gain_ends(gains[v][0]) for v in gains}
    cut = any(c for _, c in ends.values())
    return (f"LLM-CRDT over {who}, paired by seed, at each point (gain in %, 95 % interval): " + "; ".join(
        f"{rules.point_words(sweep, v)} {ends[v][0]}: {WORD[gains[v][1]]}" for v in sorted(gains, key=float))
        + "".join(f"; {w}" for w in (paper, CUT if cut else "") if w))


def beats_lead(m: dict[str, dict], outcomes: dict[str, int], critic_effect: dict | None) -> str:
    """The main row's lead (review 17, B17-3; review 18, B18-3): LLM-CRDT against each other method of ``m``, grouped
    by the outcome ``outcomes`` gives it, each with the number the outcome reads: the per-seed gain in %
    (:func:`~.rules.seed_gain`, its interval's ends, a cut at −100 % said once: review 19, B19-3), and for LLM-DT the
    page's paired difference in MB/J where it has one (``critic_effect``), as the critic's row reads it."""
    cut = False

    def number(k: str) -> str:
        nonlocal cut
        if k == "llm_dt" and critic_effect is not None:
            return f"{fmt_ci(critic_effect, sign=True)} MB/J, the paired difference"
        g = rules.seed_gain(m["llm_crdt"], m[k])
        if not g:
            return ""
        words, was_cut = gain_ends(g)
        cut |= was_cut
        return words
    groups: dict[int, list[str]] = {}
    for k, o in outcomes.items():
        groups.setdefault(o, []).append(f"{label(k)} {number(k)}".strip())
    said = "; ".join(f"{WORD[o]} {'of' if o == WITHIN else 'against'} {rules.and_list(ws)}" for o, ws in groups.items())
    return (f"LLM-CRDT against each other method, paired by seed (gain in %, 95 % interval): {said}"
            + (f"; {CUT}" if cut else ""))


def scheduler_lead(paired: dict[str, dict], outcomes: list[int], names: dict[str, str], paper_words: str) -> str:
    """The scheduler row's lead: Algorithm 1's paired gain over each baseline with its interval's ends and outcome,
    baselines with the same gain and outcome named together (review 18, B18-9), then the paper's number against
    ours (``paper_words``, without the ends it repeats)."""
    same: dict[tuple[str, int], list[str]] = {}
    cut = False
    for s, o in zip(paired, outcomes):
        words, was_cut = gain_ends(paired[s]["gain_pct"])
        cut |= was_cut
        same.setdefault((words, o), []).append(names[s])
    return (outcomes_lead("Algorithm 1's paired gain over each baseline, LLM-CRDT flying (gain in %, 95 % interval)", {
        f"over {'each of ' * (len(n) > 1)}{rules.and_list(n)}": (x, o) for (x, o), n in same.items()})
        + f"; {paper_words}" + (f"; {CUT}" if cut else ""))


def peak_lead(h: dict[str, dict], vals: list[str]) -> str:
    """The height row's lead (review 18, B18-1): what its rule (:data:`HEIGHT_RULE`) reads, LLM-CRDT at its highest
    mean against each other height, paired by seed, with the outcome, and where that peak lies."""
    peak = max(vals, key=lambda v: h[v]["mean"])
    where = "inside the sweep" if peak not in (vals[0], vals[-1]) else "at an end of the sweep"
    pw = lambda v: rules.point_words("height", v)  # noqa: E731
    return f"the highest mean at {pw(peak)}, {where}: " + "; ".join(
        paired_head(h[peak], h[v], f"{pw(peak)} − {pw(v)}") for v in vals if v != peak)


def peak_outcomes(h: dict[str, dict], vals: list[str]) -> list[int]:
    """The outcomes :data:`HEIGHT_RULE` reads on LLM-CRDT's curve ``h`` over the heights ``vals`` (in order): a peak
    inside the sweep against both ends (it must stand above both); a peak at an end, -1 if it stands above every
    other point (against the claim), else 0."""
    peak = max(range(len(vals)), key=lambda i: h[vals[i]]["mean"])
    if 0 < peak < len(vals) - 1:
        return [rules.outcome(h[vals[peak]], h[vals[0]]), rules.outcome(h[vals[peak]], h[vals[-1]])]
    return [-1 if all(rules.outcome(h[vals[peak]], h[v]) == 1 for v in vals if v != vals[peak]) else 0]

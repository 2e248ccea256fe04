"""The scheduler claim at page 06's contended point: where Table I's M leaves the scheduler little choice along
LLM-CRDT's flights, the same models fly the system with fewer RBs (:func:`~uavdc_core.pipeline.studies.
contended_profile`), and the claims row reads Algorithm 1's paired gains there beside Table I's."""
from __future__ import annotations

RESULT_NEUTRAL = True  # reads results, trains nothing (see cache.code_version)

from typing import NamedTuple

from . import paper as _paper
from . import rules
from .plotting import SCHEDULER_NAMES


class ContendedWords(NamedTuple):
    ours: str
    """What the row's "ours" adds: each baseline's paired gain at the contended point."""
    lead: str
    """What the lead adds: the paper's number against the largest gain there."""
    outcomes: list[int]
    """Each baseline's outcome there, judged with Table I's."""
    tally: str
    """What the note counts."""
    note: str
    """The note's count of contended slots there."""


def contended_point(r06, other_system: bool = False) -> ContendedWords | None:
    """The row's words for ``r06``'s contended point (page 06's results); None where the page has none (a results
    file from before it)."""
    from .claim_words import scheduler_words
    point = getattr(r06, "contended", None) or {}
    paired = (point.get("paired") or {}).get("llm_crdt")
    if not paired:
        return None
    m = point["n_rbs"]
    words, outcomes = scheduler_words(paired, point["table"], SCHEDULER_NAMES, why=False)
    best = max(paired, key=lambda s: paired[s]["gain_pct"]["mean"])
    paper = rules.magnitude_words(_paper.SCHEDULER_MAX_GAIN_PCT, paired[best]["gain_pct"],
                                  f"over {SCHEDULER_NAMES[best]}, the baseline it beats by most there",
                                  other_system=other_system, ends_only=True)
    share = 100 * point["rb_contention"]["llm_crdt"]["share_contended"]
    return ContendedWords(ours=f"; at M = {m} RB{'s' * (m > 1)} (page 06's contended point): " + "; ".join(words),
                          lead=f"; at M = {m} RB{'s' * (m > 1)}, {paper}", outcomes=outcomes,
                          tally="baseline comparisons, at both points",
                          note=f"; at M = {m}, in {share:.1f} % of LLM-CRDT's")

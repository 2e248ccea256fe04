"""The verdict rules of the claims page (:mod:`uavdc_core.report.claims`) and its rows.

A comparison of two summaries (``{"mean", "ci95"}``) goes one way only with disjoint 95 % intervals
(:func:`compare`); a paired difference only where its interval excludes zero (:func:`sign`), and
not at all where its interval lies inside :data:`EQUAL_MARGIN` of its reference
(:func:`paired_outcome`: :data:`WITHIN`, an effect too small to count); a claim of equality holds
only when the whole interval of the difference lies within :data:`EQUAL_MARGIN` of the reference
(:func:`equal`, an equivalence test). An interval from one seed is unknown, never zero, and
overlaps everything. Which interval decides, and the table that says so, is
:mod:`uavdc_core.report.rules`.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import enum
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..pipeline.experiments import PLATEAU_MARGIN

__all__ = ["VERDICTS", "CLAIM_HEADERS", "HELD", "NOT_HELD", "NO_EFFECT", "INCONCLUSIVE", "NOT_TESTED", "MEASURED", "EQUAL_MARGIN",
           "WITHIN", "verdict_badge", "overlap", "compare", "sign", "paired_outcome", "paired_equal", "verdict", "equal", "WORD",
           "WORD_IT", "Gap", "NO_GAPS", "Judgement", "ClaimRow", "claims_markdown", "CEILING_PREFIX", "CEILING_REF"]

EQUAL_MARGIN = PLATEAU_MARGIN
"""The book's one equivalence margin, as a share of the reference (the budget check's): a claim of
equality holds when the difference's whole interval is within it, and a paired interval inside it
is no effect the claims count."""
VERDICTS = ("held", "did not hold", f"did not hold: no effect beyond {100 * EQUAL_MARGIN:g} %", "inconclusive",
            "not tested at this profile", "measured")
HELD, NOT_HELD, NO_EFFECT, INCONCLUSIVE, NOT_TESTED, MEASURED = VERDICTS

# The badge (sphinx-design) of each verdict.
_BADGE = {HELD: "bdg-success", NOT_HELD: "bdg-danger", NO_EFFECT: "bdg-danger", INCONCLUSIVE: "bdg-warning",
          NOT_TESTED: "bdg-muted", MEASURED: "bdg-info"}

WITHIN = 2
"""An outcome beside +1 / 0 / -1 (:func:`paired_outcome`): the paired interval lies inside
±:data:`EQUAL_MARGIN` of its reference, an effect too small to count in either direction."""
WORD = {1: "above", 0: "undecided", -1: "below", WITHIN: f"within ±{100 * EQUAL_MARGIN:g} %"}
"""An outcome (:func:`compare`, :func:`paired_outcome`) in the words of a note; the rules table
says which interval decides."""
WORD_IT = {1: "above it with disjoint 95 % intervals", 0: "within overlapping intervals of it",
           -1: "below it with disjoint 95 % intervals"}
"""A :func:`compare` outcome in the words of a sentence ("LLM-CRDT is ... [the strongest other method]")."""


def verdict_badge(v: str) -> str:
    text = "not tested" if v == NOT_TESTED else v
    return f"{{{_BADGE[v]}}}`{text}`"


def _known(ci: Any) -> bool:
    return ci is not None and bool(np.isfinite(ci))


def overlap(a: dict, b: dict) -> bool:
    """Whether the two 95 % intervals overlap (an unknown interval, from one seed, overlaps all)."""
    ca, cb = a.get("ci95"), b.get("ci95")
    if not (_known(ca) and _known(cb)):
        return True
    return abs(a["mean"] - b["mean"]) <= ca + cb


def compare(a: dict, b: dict) -> int:
    """+1 if a is above b with disjoint 95 % intervals, -1 if below, 0 if they overlap."""
    return 0 if overlap(a, b) else (1 if a["mean"] > b["mean"] else -1)


def sign(d: dict) -> int:
    """+1 / -1 when a paired difference's 95 % interval lies above / below zero, else 0."""
    ci = d.get("ci95")
    if not _known(ci):
        return 0
    return 1 if d["mean"] - ci > 0 else (-1 if d["mean"] + ci < 0 else 0)


def paired_outcome(d: dict, ref: float) -> int:
    """A paired difference (or gain) ``d`` against its reference ``ref`` (the compared method's mean;
    100 for a gain in %): :data:`WITHIN` where its known interval lies inside ±:data:`EQUAL_MARGIN`
    of ``ref`` (strictly, as the budget check's), else :func:`sign`."""
    ci = d.get("ci95")
    if _known(ci) and abs(d["mean"]) + ci < EQUAL_MARGIN * abs(ref):
        return WITHIN
    return sign(d)


def paired_equal(d: dict, ref: float, what: str) -> tuple[str, str]:
    """A claim of equality judged on a paired difference ``d`` against ``ref`` (``what`` names it): held
    within ±:data:`EQUAL_MARGIN` of it, not held where the interval lies clear of zero beyond that,
    else inconclusive; the verdict and its note."""
    o, m = paired_outcome(d, ref), f"±{100 * EQUAL_MARGIN:.0f} % of {what}"
    if o == WITHIN:
        return HELD, f"the paired difference lies within {m}"
    if o in (1, -1):
        return NOT_HELD, f"the paired difference's interval lies {'above' if o == 1 else 'below'} zero, beyond {m}"
    return INCONCLUSIVE, (f"the paired difference's interval contains zero but reaches beyond {m} "
                          f"(±{EQUAL_MARGIN * abs(ref):.3f} MB/J): equal is not shown")


def verdict(outcomes: list[int], need: str = "all") -> str:
    """A claim's verdict from its comparisons (each an outcome of claimed-better vs worse): any
    against -> did not hold; else, for ``need="all"``, any :data:`WITHIN` -> no effect beyond the
    margin, all in favour -> held; for ``need="some"`` (an "up to" claim), any in favour -> held,
    all :data:`WITHIN` -> no effect beyond the margin; else inconclusive."""
    if not outcomes:
        return NOT_TESTED
    if any(o < 0 for o in outcomes):
        return NOT_HELD
    if need == "all":
        return NO_EFFECT if WITHIN in outcomes else (HELD if all(o == 1 for o in outcomes) else INCONCLUSIVE)
    if 1 in outcomes:
        return HELD
    return NO_EFFECT if all(o == WITHIN for o in outcomes) else INCONCLUSIVE


def equal(a: dict, b: dict) -> str:
    """The verdict of a claim that ``a`` equals ``b`` (an equivalence test, see the module's docstring)."""
    if not overlap(a, b):
        return NOT_HELD
    ca, cb = a.get("ci95"), b.get("ci95")
    if not (_known(ca) and _known(cb)):
        return INCONCLUSIVE
    return HELD if abs(a["mean"] - b["mean"]) + ca + cb <= EQUAL_MARGIN * abs(b["mean"]) else INCONCLUSIVE


class Gap(enum.Enum):
    """What a profile must have to judge a claim this build cannot judge."""
    GRID = "grid"
    """The points the claim's shape needs."""
    OVERRIDES = "overrides"
    """No smaller study budgets (``studies.overrides``)."""
    PLATEAU = "plateau"
    """Other budgets than this profile's."""
    PREMISE = "premise"
    """Data that meet the claim's premise (the quality claim's weaker TD3 data, from a trained agent):
    what training yields, which no profile's settings promise."""


NO_GAPS: frozenset[Gap] = frozenset()


@dataclass(frozen=True)
class Judgement:
    """What a claim function finds: what was measured (``ours``), the verdict (None: not judged,
    with the reason in ``note``) and the gaps a profile that judges it must fill."""
    ours: str
    verdict: str | None
    note: str = ""
    gaps: frozenset[Gap] = NO_GAPS
    lead: str = ""
    """The reading the verdict rests on (or would rest on, where not judged), which the row shows first: see
    :attr:`ClaimRow.lead`."""

    @classmethod
    def untested(cls, ours: str, reason: str, gaps: frozenset[Gap], lead: str = "") -> "Judgement":
        return cls(ours, None, reason, gaps, lead)


CEILING_PREFIX = "Ceiling audit: "
CEILING_REF = "ceiling"
"""The label on page 01 of the ceiling's derivation, which each ceiling-audit row links to."""


@dataclass(frozen=True)
class ClaimRow:
    """One row of the claims page: a claim of the paper, a ceiling audit or one of our own context
    rows. :meth:`to_dict` is what the results file holds."""
    claim: str
    paper: str
    ours: str
    verdict: str
    note: str = ""
    page: str = ""
    ref: str | None = None
    """A label inside the page to link to instead of the page (the ceiling's derivation on page 01)."""
    above_ceiling: str | None = None
    """Ceiling-audit rows only: what the expected ceiling rules the paper's number out for
    (:data:`~.audit.SINGLE_EPISODE`, :data:`~.audit.MEAN_OF_EPISODES`) or ""; None on every other row."""
    lead: str = ""
    """The reading that decides the verdict, shown first in the row's "ours" cell, with ``ours`` (all that was
    measured) folded beneath it (review 17, B17-3: cells of 1,100–1,500 characters in one chain buried it); "" where
    ``ours`` is short enough to read whole."""

    @property
    def ceiling_audit(self) -> bool:
        """Whether the row audits one of the paper's efficiencies against its own ceiling."""
        return self.above_ceiling is not None

    @property
    def audited(self) -> str:
        """What a ceiling-audit row audits (the claim's words after :data:`CEILING_PREFIX`)."""
        return self.claim.removeprefix(CEILING_PREFIX)

    def with_note(self, note: str) -> "ClaimRow":
        return ClaimRow(**{**asdict(self), "note": note})

    def to_dict(self) -> dict[str, str]:
        return {k: v for k, v in asdict(self).items()
                if (v is not None or k not in ("ref", "above_ceiling")) and (v or k != "lead")}

    @classmethod
    def from_dict(cls, d: "dict | ClaimRow") -> "ClaimRow":
        return d if isinstance(d, ClaimRow) else cls(**d)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


FULL_READING = "what else this row measured"
"""The label under which a row with a :attr:`ClaimRow.lead` folds the rest of its "ours" text: the lead above it and
the fold together are all the row measured (review 19, B19-1: "all" named a fold without the lead's numbers)."""


def _ours_cell(r: ClaimRow) -> str:
    """The "ours" cell: the deciding reading first, and everything measured folded beneath it."""
    if not r.lead:
        return _cell(r.ours)
    return f"{_cell(r.lead)} <details><summary>{FULL_READING}</summary>{_cell(r.ours)}</details>"


LONG_NOTE = 400
"""A ceiling-audit note longer than this (characters) shows its first clause, what the ceiling rules out, and folds
the rest beneath it (review 18, B18-11: notes of 800–1,300 characters)."""


def _note_cell(r: ClaimRow) -> str:
    """The note cell; a ceiling-audit row's long note leads with its verdict clause (its first, up to "; ")."""
    head, _, rest = r.note.partition("; ")
    if not (r.ceiling_audit and len(r.note) > LONG_NOTE and rest):
        return _cell(r.note) or "–"
    return f"{_cell(head)} <details><summary>{FULL_READING}</summary>{_cell(r.note)}</details>"


CLAIM_HEADERS = ("claim", "the paper", "ours", "verdict", "note")
"""The columns of :func:`claims_markdown`'s table; another table of rows names its own."""


def claims_markdown(rows: list, only_claims: bool = False, caption: str | None = None,
                    name: str | None = None, headers: tuple[str, ...] = CLAIM_HEADERS) -> str:
    """The claims x verdict table (MyST), each verdict a badge and each claim linked to the page
    that measures it. ``rows``: :class:`ClaimRow` (or their dicts, as the results file holds them).
    ``only_claims`` leaves out our own context rows (verdict ``measured``); ``headers``: the five
    columns' names."""
    from .pages import doc_link
    shown = [r for r in map(ClaimRow.from_dict, rows) if not (only_claims and r.verdict == MEASURED)]
    lines = ["| " + " | ".join(headers) + " |", "|:--|:--|:--|:--|:--|"]
    for r in shown:
        if r.ref:  # a label inside the page (the ceiling's derivation on page 01)
            claim = f"{{ref}}`{_cell(r.claim)} <{r.ref}>`"
        elif r.page:
            claim = doc_link(r.page, _cell(r.claim))
        else:
            claim = _cell(r.claim)
        lines.append(f"| {claim} | {_cell(r.paper)} | {_ours_cell(r)} | {verdict_badge(r.verdict)} | "
                     f"{_note_cell(r)} |")
    body = "\n".join(lines)
    if caption is None:
        return body
    return f":::{{table}} {caption}\n:name: tbl-{name or 'claims'}\n:align: left\n\n{body}\n:::\n"

"""The claims page (page 09): its opening sentence, its rules table (:func:`rules_table`), its
three tables of rows and what it writes, from the rows of
:func:`uavdc_core.report.claims.claims_table`."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from collections import Counter

from .audit import TAIL_RULE, hover_values_words, shared_context
from .results import ClaimsResults
from .rules import rules_table
from .verdicts import CLAIM_HEADERS, MEASURED, ClaimRow, claims_markdown, verdict_badge
from .views import Text

__all__ = ["verdict_counts_text", "rules_table", "rows_table", "claims_results", "AUDIT_HEADERS", "CONTEXT_HEADERS"]

AUDIT_HEADERS = ("reported efficiency", "the paper", "share of the expected and the hover-aware ceiling", "verdict",
                 "what the ceiling rules out")
"""The ceiling audit's columns: what :data:`~.verdicts.CLAIM_HEADERS` name, for a row that judges a number."""
CONTEXT_HEADERS = ("what is measured", "the paper", "ours", "verdict", "note")


def verdict_counts_text(rows: list[ClaimRow]) -> Text:
    """The sentence that opens the claims page: how many claims got each verdict."""
    counts = Counter(r.verdict for r in rows if r.verdict != MEASURED)
    return Text("Verdicts on the paper's claims at this profile: "
                + ", ".join(f"{verdict_badge(v)} {n}" for v, n in counts.items())
                + ". Each claim links to the page that measures it.")


def rows_table(rows: list[ClaimRow], part: str) -> Text:
    """One of the claims page's three tables: ``part`` is "claims", "audit" or "context". The audit's caption says
    once what every row's shares are of (:func:`~.audit.shared_context`; review 18, B18-11)."""
    audit = [r for r in rows if r.ceiling_audit]
    context = shared_context(audit)
    chosen = {"claims": [r for r in rows if r.verdict != MEASURED], "audit": audit,
              "context": [r for r in rows if r.verdict == MEASURED and r not in audit]}[part]
    caption, name = {
        "claims": ("The paper's claims, each beside what this build measured, with its verdict.", "p09-claims"),
        "audit": ("Each efficiency the paper reports, as a share of the expected ceiling of its Table I system, and "
                  "what its bounds rule out: the ceilings of this build's evaluation episodes, and the expected "
                  f"ceiling and the hover-aware one (under both readings of a MB), each by {TAIL_RULE}."
                  + (f" {context} {hover_values_words()}" if context else ""), "p09-audit"),
        "context": ("Where this build's methods stand (not claims of the paper, so the paper's column is empty).",
                    "p09-context")}[part]
    headers = {"claims": CLAIM_HEADERS, "audit": AUDIT_HEADERS, "context": CONTEXT_HEADERS}[part]
    return Text(claims_markdown(chosen, caption=caption, name=name, headers=headers))


def claims_results(rows: list[ClaimRow]) -> ClaimsResults:
    """What the claims page writes: every row and the count of each verdict."""
    return ClaimsResults(rows=[r.to_dict() for r in rows], counts=dict(Counter(r.verdict for r in rows)),
                         audit_context=shared_context(rows))

"""What a budget table's last column says (:func:`budget_row`): each undetermined plateau test's kind and numbers,
and, once in the book (:func:`decide_legend`, under page 03's budget table), what would decide each kind; a study's
table names its kinds and points there (:func:`decide_note` with ``refer``). :mod:`~uavdc_core.report.pages`
re-exports every name here, so the pages keep reading them from there."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import numpy as np

__all__ = ["budget_row", "decide_words", "decide_note", "decide_legend", "DECIDE_KINDS", "FEW_SEEDS"]

FEW_SEEDS = 30
"""The most training seeds a row offers as the remedy ("about N training seeds would narrow the interval"); a test
that needs more is read by where its mean change lies (near the margin's edge, or near zero)."""


def budget_row(b: dict) -> dict:
    """One method's budget check (:func:`uavdc_core.pipeline.experiments.plateau_test`) as a table row."""
    from .pages import fmt_ci
    return {"half budget (MB/J)": b["half"], "full budget (MB/J)": b["full"],
            # the mean of the seeds' changes with its interval, not one seed's (review 23, B23-4)
            "change, mean over seeds (MB/J)": fmt_ci({"mean": b["change"], "ci95": b["change_ci95"]}),
            "margin (MB/J)": b["margin"], "verdict": b["status"], "what would decide it": decide_words(b)}


def decide_words(b: dict) -> str:
    """What would settle an undetermined budget check (:func:`budget_row`'s last column): its kind and numbers (the
    remedy is said once under the table, :func:`decide_note`), LLM-CRDT's with its critics'; "–" where decided."""
    return "; ".join(words for _, words in _decide_parts(b)) or "–"


def _decide_parts(b: dict) -> list[tuple[str, str]]:
    """(kind of :data:`DECIDE_KINDS`, words) of the efficiency's and the critics' undetermined checks."""
    parts = [_settle(b)] if b.get("efficiency_status", b["status"]) == "undetermined" else []
    crit = b.get("critic") or {}   # uavdc_core.pipeline.critic.with_critic_check
    if crit.get("status") == "undetermined":
        parts.append((_settle(crit)[0], "critics (their mean Q): " + _settle(crit)[1]))
    return parts


# Every form _settle writes has its kind here, so that the note under a table explains every row (review 15, B15-14).
# No kind borrows the seed counts' words ("the seeds disagree", "level"): those follow the one per-seed rule of the
# rules table (rules.seed_sides), and these kinds read only where the mean change and its interval lie (review 15,
# B15-4); the rules table's "undetermined" names the same two causes, an interval too wide or a mean near the margin.
DECIDE_KINDS = {   # each kind of undetermined budget check (_settle) and what would decide it
    "rise": "A “rise beyond the margin” (the mean change beyond it, its interval reaching back inside it): more seeds "
            "could confirm the rise, not show a plateau; a larger budget would show where the score levels off.",
    "fall": "A “fall beyond the margin” (the same, falling): more seeds could confirm the fall, not show a plateau; a "
            "smaller or a larger budget (a fall may follow a peak) would show where the score levels off.",
    "seeds": f"“About N training seeds would narrow the interval” (the mean change inside the margin, its interval too "
             f"wide by what {FEW_SEEDS} training seeds or fewer would narrow, if their changes spread as these do): more "
             "training seeds decide it, at the same budget.",
    "edge": "“Near the margin's edge” (the mean change inside the margin, nearer its edge than zero): a plateau needs an "
            "interval narrower than that distance (the seeds given); a larger budget, the cheaper test, shows whether the "
            "score keeps moving by about this much.",
    "wide": f"“A wide interval near zero” (the mean change within half the margin of zero, its interval reaching beyond "
            f"the margin, too wide for {FEW_SEEDS} training seeds to narrow inside it): narrowing it takes the seeds given; "
            "a budget or setting at which the seeds' changes lie closer together is the practical way.",
    "one seed": "“At least two training seeds” (one seed gives no interval): a second training seed decides whether "
                "the test can be read at all."}


def decide_note(checks, refer: str = "") -> str:
    """Said once under a budget table, not in each row (review 14, B14-11): each kind of :data:`DECIDE_KINDS` it holds;
    with ``refer`` (where :func:`decide_legend` stands) only the kinds' names and that place: the ~900 characters of
    remedies were said again under every study's table (review 19, B19-5)."""
    from .rules import and_list
    held = {kind for b in checks for kind, _ in _decide_parts(b)}
    if refer:
        quoted = [words.split("”")[0].split("“")[1] for kind, words in DECIDE_KINDS.items() if kind in held]
        names = [n[:1].lower() + n[1:] for n in quoted]   # as the rows' cells begin (decide_words)
        return (f" What would decide its undetermined rows ({and_list([f'“{n}”' for n in names])}) is said under "
                f"{refer}." if names else "")
    said = [words for kind, words in DECIDE_KINDS.items() if kind in held]
    return (" What would decide it, by kind (each row gives its numbers: the mean change, the margin, the interval's "
            "half-width): " + " ".join(said)) if said else ""


def decide_legend() -> str:
    """What would decide each kind of :data:`DECIDE_KINDS`, every one, said once in the book: under page 03's budget
    table, which the studies' tables refer to."""
    return (" What would decide an undetermined check, by kind (here and in every study's budget table; each row "
            "gives its numbers: the mean change, the margin, the interval's half-width): " + " ".join(DECIDE_KINDS.values()))


def _settle(t: dict) -> tuple[str, str]:
    """One undetermined plateau test: its kind (:data:`DECIDE_KINDS`) and its numbers, where its mean change lies
    against the margin, which say whether more seeds or a budget decide it."""
    from ..pipeline.experiments import seeds_to_settle
    from .pages import minus

    mean, ci, m, per = t["change"], t["change_ci95"], t["margin"], t.get("per_seed_change") or []
    if ci is None or not np.isfinite(ci):
        return "one seed", "at least two training seeds: one seed gives no interval"
    if abs(mean) >= m:   # the change itself counts, a rise or a fall alike: more seeds can confirm it, not make it a plateau
        move = "rise" if mean > 0 else "fall"
        return move, f"{move} beyond the margin ({minus(f'{mean:+.3g}')} against ±{m:.3g}; interval ±{ci:.3g})"
    room = m - abs(mean)   # a plateau needs the interval's half-width below the mean's distance to the margin's edge
    need = seeds_to_settle(float(np.std(per, ddof=1)), room, len(per) + 1) if len(per) > 1 else None
    if need is not None and need <= FEW_SEEDS:
        return "seeds", f"about {need} training seeds would narrow the interval (now ±{ci:.3g}) inside the margin (±{m:.3g})"
    # beyond FEW_SEEDS the count is said as what it is, more than a study trains (review 22, B22-2)
    seeds = f"about {need:,} seeds, more than any study can train" if need else "more seeds than any study can train"
    if abs(mean) > m / 2:
        return "edge", (f"near the margin's edge ({minus(f'{mean:+.3g}')} inside ±{m:.3g}, {room:.2g} from its edge; "
                        f"interval ±{ci:.3g}: {seeds})")
    # the per-seed changes are listed, not counted: whether the seeds agree is the per-seed rule's word (B15-4)
    return "wide", (f"a wide interval near zero (changes {', '.join(minus(f'{v:+.3g}') for v in per)}; interval "
                    f"±{ci:.3g}, margin ±{m:.3g}: {seeds})")

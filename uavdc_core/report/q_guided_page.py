"""Page 03's section on Q-guided inference (beyond the paper): its table against Algorithm 3 and the
sentence that says why the two fly alike or apart, from the spread of its candidates
(:func:`uavdc_core.pipeline.q_candidates.spread_summary`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

from . import pages
from .views import Table

__all__ = ["HARDLY", "q_guided_table", "candidate_words", "candidate_found"]

HARDLY = 0.02
"""Candidates closer than this in every component (a hundredth of the action box's width, 2 in the
normalised units) are one action for the flight: the heading (pi a_0) moves by under 3.6 degrees, the speed
and the flight time by under 1 % of their ranges (:func:`uavdc_core.sim.env.action_to_control`)."""


def candidate_words(candidates: dict[str, Any] | None) -> str:
    """Why Q-guided inference flies as Algorithm 3 does (or not): the candidates' spread, the critics'
    spread among them and what they pick, as one or two sentences ("" where the probe did not run)."""
    if not candidates:
        return ""
    big, factors, shares = candidates["largest"], candidates["factors"], candidates["pick_shares"]
    top = max(range(len(factors)), key=lambda m: shares[m])
    asks = f"{factors[0]:g}–{factors[-1]:g}" if len(factors) > 1 else f"{factors[0]:g}"
    said = (f"On {candidates['episodes']} validation episodes of each seed, the candidates of the asks {asks} times "
            f"the returns-to-go lie at most {big['max_spread']:.3f} from Algorithm 3's own action in any component "
            f"({big['mean_spread']:.4f} on average over slots; the action box is [{pages.minus('-1')}, 1]), and the "
            f"critics' scores of them differ by {100 * big['mean_q_spread']:.2g} % of |Q| on average. The critics pick "
            f"another ask than Algorithm 3's in {100 * big['other_pick_share']:.1f} % of slots (most often "
            f"{factors[top]:g}, in {100 * shares[top]:.1f} %).")
    if big["max_spread"] < HARDLY:
        return said + (" So the DT's action hardly depends on the return it is asked for: whatever the critics "
                       "pick, the UAV flies Algorithm 3's action to within that spread, and the two rows can differ only as "
                       "little as their candidates do.")
    return said + (f" The candidates do differ (by more than {HARDLY:g} in some slot), so where the rows agree the "
                   "critics' choice changes the flight without changing its return.")


def candidate_found(candidates: dict[str, Any] | None) -> str:
    """The page's closing clause on the candidates: one sentence, or "" where the probe did not run."""
    if not candidates:
        return ""
    top = candidates["largest"]["max_spread"]
    if top < HARDLY:
        return (f" Its candidates lie at most {top:.3f} apart in any component (the box is 2 wide): the DT's action "
                "hardly depends on the return it is asked for, so the critics have nothing to choose between.")
    return f" Its candidates lie up to {top:.3f} apart in some component, so the critics' choice can change the flight."


def q_guided_table(c) -> Table:
    """LLM-CRDT's models flown by Algorithm 3 and by Q-guided inference, per seed and paired
    (``c``: :class:`~uavdc_core.pipeline.comparison.MainComparison`)."""
    q, plain = c.q_guided, {r["seed"]: r["efficiency"] for r in c.records["llm_crdt"]}
    per_seed = q["per_seed"]
    return Table({"LLM-CRDT (Algorithm 3)": {"per seed (MB/J)": ", ".join(f"{plain[s]:.3f}" for s in per_seed),
                                             "mean ± 95 % CI (MB/J)": pages.fmt_ci(c.summary["llm_crdt"])},
                  "LLM-CRDT + Q-guided inference": {"per seed (MB/J)": ", ".join(f"{v:.3f}" for v in per_seed.values()),
                                                    "mean ± 95 % CI (MB/J)": pages.fmt_ci(q["summary"])},
                  "Q-guided − Algorithm 3 (paired)": {
                      "per seed (MB/J)": ", ".join(pages.minus(f"{per_seed[s] - plain[s]:+.4f}") for s in per_seed),  # small: 4 digits
                      "mean ± 95 % CI (MB/J)": pages.fmt_ci(q["minus_algorithm_3"], digits=4, sign=True)}},
                 index="LLM-CRDT's models", name="p03-q-guided",
                 caption=f"LLM-CRDT's models flown by Algorithm 3 and by Q-guided inference (asks "
                         f"{', '.join(f'{f:g}' for f in q['factors'])} times the returns-to-go, the critics' minimum "
                         f"picks), on the same {c.profile.evaluation.episodes} evaluation episodes; beyond the paper. "
                         + candidate_words(q.get("candidates")))

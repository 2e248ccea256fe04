"""Page 03's section on Q-guided inference (beyond the paper): its table against Algorithm 3 and the
sentence that says why the two fly alike or apart, from the spread of its candidates and the critics' picks
among them, seed by seed (:func:`uavdc_core.pipeline.q_candidates.spread_summary`'s ``per_seed``)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

from . import pages
from .rules import and_list
from .views import Table

__all__ = ["HARDLY", "q_guided_table", "candidate_words", "candidate_found"]

HARDLY = 0.02
"""Candidates closer than this in every component (a hundredth of the action box's width, 2 in the
normalised units) are one action for the flight: the heading (pi a_0) moves by under 3.6 degrees, the speed
and the flight time by under 1 % of their ranges (:func:`uavdc_core.sim.env.action_to_control`)."""


def _seeds(candidates: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    """The probe's seeds in order, each with its own record (the results file keys them as strings)."""
    return sorted(((str(s), r) for s, r in (candidates.get("per_seed") or {}).items()), key=lambda x: int(x[0]))


def _picks(seed: str, rec: dict[str, Any], factors: list[float]) -> str:
    """One seed's picks: "seed 0's critics take the lowest ask (0.8) in 82.2 % of slots and the highest
    (1.2) in 17.0 %", or the ask they take most where it is no end of the range."""
    shares, last = rec["pick_shares"], len(factors) - 1
    top = max(range(len(factors)), key=lambda m: shares[m])
    if top not in (0, last):
        return (f"seed {seed}'s critics take the ask {factors[top]:g} most often ({100 * shares[top]:.1f} % of slots), "
                f"an end of the range in {100 * (shares[0] + shares[last]):.1f} %")
    end = {0: "lowest", last: "highest"}
    other = last - top
    return (f"seed {seed}'s critics take the {end[top]} ask ({factors[top]:g}) in {100 * shares[top]:.1f} % of slots "
            f"and the {end[other]} ({factors[other]:g}) in {100 * shares[other]:.1f} %")


def candidate_words(candidates: dict[str, Any] | None) -> str:
    """Why Q-guided inference flies as Algorithm 3 does (or not), seed by seed (review 10, B10-4): each seed's
    candidates' spread from Algorithm 3's action, the critics' spread among them and what they pick, as two or
    three sentences ("" where the probe did not run)."""
    seeds = _seeds(candidates or {})
    if not seeds:
        return ""
    factors = candidates["factors"]
    asks = f"{factors[0]:g}–{factors[-1]:g}" if len(factors) > 1 else f"{factors[0]:g}"
    pct = lambda key, fmt: and_list([f"{100 * r[key]:{fmt}} %" for _, r in seeds])  # noqa: E731  (each seed's, in order)
    ends = and_list([f"{100 * (r['pick_shares'][0] + r['pick_shares'][-1]):.1f} %" for _, r in seeds])
    said = (f"On {candidates['episodes']} validation episodes of each seed, the candidates of the asks {asks} times the "
            "returns-to-go lie at most " + and_list([f"{r['max_spread']:.3f} (seed {s})" for s, r in seeds])
            + " from Algorithm 3's own action in any component (on average over slots "
            + and_list([f"{r['mean_spread']:.4f}" for _, r in seeds]) + f"; the action box is [{pages.minus('-1')}, 1]), "
            f"and the critics' scores of them differ by {pct('mean_q_spread', '.2g')} of |Q| on average. The critics pick "
            f"another ask than Algorithm 3's in {pct('other_pick_share', '.1f')} of slots, and an end of the range "
            f"({factors[0]:g} or {factors[-1]:g}) in {ends}: " + "; ".join(_picks(s, r, factors) for s, r in seeds) + ".")
    if max(r["max_spread"] for _, r in seeds) < HARDLY:
        chose = ("the critics do choose, but among candidates this close their choice" if
                 all(r["other_pick_share"] > 0.5 for _, r in seeds) else "whatever the critics pick, their choice")
        return said + (f" So the DT's action hardly depends on the return it is asked for: {chose} moves no slot's "
                       "action by more than that spread from Algorithm 3's, so Q-guided inference cannot steer the UAV "
                       "onto another policy; what the two rows' per-seed difference shows is what steps that small add "
                       "up to over an episode's slots.")
    return said + (f" The candidates do differ (by more than {HARDLY:g} in some slot), so where the rows agree the "
                   "critics' choice changes the flight without changing its return.")


def candidate_found(candidates: dict[str, Any] | None) -> str:
    """The page's closing clause on the candidates: one sentence, or "" where the probe did not run."""
    seeds = _seeds(candidates or {})
    if not seeds:
        return ""
    top = max(r["max_spread"] for _, r in seeds)
    if top < HARDLY:
        return (f" Its candidates lie at most {top:.3f} from Algorithm 3's own action in any component, on every seed "
                "(the box is 2 wide): the DT's action hardly depends on the return it is asked for, so the critics' "
                "choice among them cannot steer the UAV onto another policy.")
    return (f" Its candidates lie up to {top:.3f} from Algorithm 3's own action in some component, so the critics' "
            "choice can change the flight.")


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

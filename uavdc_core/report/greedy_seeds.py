"""The critic-greedy probe read seed by seed (review 9, B9-4): each spread's seeds against their own base
action by the one per-seed rule (:func:`~.rules.seed_sides`), and what the seeds show near the data.
Its input is :func:`uavdc_core.pipeline.critic.greedy_summary`'s dict (page 03's ``critic_greedy``)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words from results; editing it retrains nothing (see cache.code_version)

import numpy as np

__all__ = ["shown_spreads", "greedy_pair", "greedy_side", "greedy_seed_words", "near_data_words", "near_conclusion"]

NEAR = "behaviour"
"""The base whose Gaussian candidates lie near the data: the data's own policy, the SAC agent."""


def shown_spreads(g: dict) -> dict[str, list[str]]:
    """The spreads page 03's table flies per base: uniform draws ignore the base, so only against the first."""
    first = next(iter(g["minus_base"]))
    return {b: [sp for sp in g["spreads"][1:] if sp != "uniform" or b == first] for b in g["minus_base"]}


def greedy_pair(g: dict, base: str, sp: str) -> tuple[dict, dict]:
    """The critics' choice at spread ``sp`` and their base action (spread 0), each as per-seed ``values``
    in the order of the training seeds, as :func:`~.rules.seed_sides` pairs them."""
    per = list((g.get("per_seed") or {}).values())
    return ({"values": [v[base][sp] for v in per]}, {"values": [v[base][g["spreads"][0]] for v in per]})


def greedy_side(g: dict, base: str, sp: str) -> str:
    """The critics' choice at spread ``sp`` against their ``base`` action, paired by seed as the claims page's rules
    table reads an interval, its ±5 % margin of the base's score too (review 23, B23-6: the sign alone, before): "above
    the base", "below the base", "within ±5 % of it" or "undecided"; one seed: its sign alone."""
    from .verdicts import WITHIN, WORD, paired_outcome
    d = g["minus_base"][base][sp]
    ci = d.get("ci95")
    if ci is None or not np.isfinite(ci):
        return "above the base" if d["mean"] > 0 else "below the base"
    scores = greedy_pair(g, base, sp)[1]["values"]   # none recorded: no margin to read, the sign alone
    o = paired_outcome(d, float(np.mean(scores)) if scores else 0.0)
    return {1: "above the base", -1: "below the base", 0: "undecided", WITHIN: f"{WORD[WITHIN]} of it"}[o]


def greedy_seed_words(g: dict) -> str:
    """Each shown spread's per-seed change from the base action and its count by the ±5 % rule:
    "Per seed ...: around the SAC agent's action: σ = 0.05 +2.1 %, −17.0 %: below on 1 of 2 seeds (...)"."""
    from .critic_trust_page import spread_words
    from .offline_comparison import GREEDY_BASE_WORDS
    from .rules import own_gains, sides_words, signed
    from .verdicts import EQUAL_MARGIN
    if len(g.get("per_seed") or {}) < 2:
        return ""

    def one(base: str, sp: str) -> str:
        a, b = greedy_pair(g, base, sp)
        return f"{spread_words(sp)} " + ", ".join(map(signed, own_gains(a, b))) + f": {sides_words(a, b)}"
    said = [f"{GREEDY_BASE_WORDS[b]}, " + "; ".join(one(b, sp) for sp in sps) for b, sps in shown_spreads(g).items()]
    return (f"Per seed (each seed's choice against the same seed's base action, a seed level where "
            f"its own gain lies inside ±{100 * EQUAL_MARGIN:g} %): " + ". ".join(w[0].upper() + w[1:] if i else w for i, w in enumerate(said)) + ".")


def _count_words(counts: list[int], n: int, spreads: list[str]) -> str:
    from .critic_trust_page import spread_words
    from .rules import and_list
    if not any(counts):
        return "on no seed at any spread"
    if len(set(counts)) == 1:
        return f"on {'every seed' if counts[0] == n else f'{counts[0]} of {n} seeds'} at every spread"
    return (f"on {and_list([str(k) for k in counts])} of {n} seeds at {and_list([spread_words(sp) for sp in spreads])} "
            "respectively")


def near_data_words(g: dict) -> str:
    """One sentence of what the seeds show: near the data (Gaussian candidates around the SAC agent's
    action) how many seeds' choice lies above and below the data's action, and around each other base a
    seed the critics lift beyond the margin at every spread, by how much, from its base's return."""
    from .critic_trust_page import spread_words
    from .rules import and_list, own_gains, seed_sides, signed
    n = len(g.get("per_seed") or {})
    if n < 2 or NEAR not in g["minus_base"]:
        return ""
    gauss = {b: [sp for sp in sps if sp != "uniform"] for b, sps in shown_spreads(g).items()}
    sides = {b: [seed_sides(*greedy_pair(g, b, sp)) for sp in sps] for b, sps in gauss.items()}
    lifted, lowered = [], []
    for b in (b for b in gauss if b != NEAR and gauss[b]):
        gains = list(zip(*[own_gains(*greedy_pair(g, b, sp)) for sp in gauss[b]]))   # (seeds, spreads)
        base = greedy_pair(g, b, gauss[b][0])[1]["values"]
        over = f" over {spread_words(gauss[b][0])}–{gauss[b][-1]}"

        def span(i: int, up: bool) -> str:
            a, z = (min(gains[i]), max(gains[i])) if up else (max(gains[i]), min(gains[i]))
            return signed(a) + (f" to {signed(z)}" if signed(z) != signed(a) else "")
        for i, s in enumerate(g["per_seed"]):
            if all(ss[i] == 1 for ss in sides[b]):
                lifted.append(f"seed {s} (its base at {base[i]:.3f} MB/J) by {span(i, True)}{over}")
            elif any(ss[i] == -1 for ss in sides[b]):   # the other side too, beyond the margin at some spread (B19-6)
                at = [sp for sp, ss in zip(gauss[b], sides[b]) if ss[i] == -1]
                # its own gains, signed, after a colon: "lower … by −1.6 %" said the fall twice (review 22, B22-3)
                lowered.append(f"seed {s} (its base at {base[i]:.3f} MB/J; {span(i, False)}{over}), below by more "
                               f"than ±5 % at {and_list([spread_words(sp) for sp in at])}")
    from .offline_comparison import GREEDY_BASE_WORDS
    up, down = _near_counts(sides)
    return ("By the seeds, near the data (Gaussian candidates around the SAC agent's action) the critics' choice lies "
            f"above the data's action {_count_words(up, n, gauss[NEAR])} and below it {_count_words(down, n, gauss[NEAR])}"
            + (": no seed shows their ranking improving on the data there" if not any(up) else "")
            + (f"; {and_list([GREEDY_BASE_WORDS[b] for b in gauss if b != NEAR])} they lift {and_list(lifted)}"
               + (f" and lower {and_list(lowered)}" if lowered else "") + ", so their ranking can change what is flown"
               if lifted else "") + ".")


def _near_counts(sides: dict[str, list[list[int]]]) -> tuple[list[int], list[int]]:
    """Near the data, at each Gaussian spread, how many seeds' choice lies above and how many below."""
    return [s.count(1) for s in sides[NEAR]], [s.count(-1) for s in sides[NEAR]]


def _near_seeds(g: dict) -> tuple[int, list[str], list[int], list[int]] | None:
    """Near the data, per Gaussian spread shown: (seeds, spreads, seeds above, seeds below); None without two seeds."""
    from .rules import seed_sides
    n = len(g.get("per_seed") or {})
    if n < 2 or NEAR not in g["minus_base"]:
        return None
    sps = [sp for sp in shown_spreads(g)[NEAR] if sp != "uniform"]
    return (n, sps, *_near_counts({NEAR: [seed_sides(*greedy_pair(g, NEAR, sp)) for sp in sps]}))


def near_found(g: dict) -> str:
    """§3.7's conclusion near the data in the few words of a chapter's closing, not its sentence again (review 16,
    B16-10) yet with what the seeds show (review 20, B20-2): "near the data no paired interval shows the critics'
    ranking failing, but the seeds do on 1 of 2 seeds at every spread"."""
    head = "near the data no paired interval shows the critics' ranking failing"
    if (near := _near_seeds(g)) is None:
        return head
    n, sps, _, down = near
    return head + (f", but the seeds show it failing {_count_words(down, n, sps)}" if any(down) else ", nor do the seeds")


def near_conclusion(g: dict) -> str:
    """What the probe concludes near the data, by the intervals and then by the seeds, so the closing
    agrees with the per-seed reading before it (review 10, B10-8: "no interval shows a failure" closed a
    paragraph whose seeds lie below the data's action on one seed at every spread)."""
    if (near := _near_seeds(g)) is None:
        return "So no interval shows a failure of the ranking near the data that limits what eq. (25) can do"
    n, sps, up, down = near
    if not any(down):
        return ("So neither the intervals nor the seeds show a failure of the ranking near the data that limits what "
                "eq. (25) can do")
    return ("So the intervals show no failure of the ranking near the data, but the seeds show it failing there "
            f"{_count_words(down, n, sps)} and improving on the data {_count_words(up, n, sps)}: that such a failure "
            "limits what eq. (25) can do is not ruled out")

"""Page 03's critic variants trained alone (issue 33, :mod:`uavdc_core.pipeline.critic_trust`): the
table of their greedy choices around the SAC agent, which of them can be trusted by the rule fixed
before the probe ran, how far the data's own actions reach, and what all of them together leave for
eq. (25) to pull the DT towards."""
from __future__ import annotations

RESULT_NEUTRAL = True  # words and tables from committed records; editing it retrains nothing

import numpy as np

from . import pages, paper
from .views import Table, Text
from ..pipeline.comparison import MainComparison
from ..pipeline.critic_trust import PAPER_VARIANT, choice

__all__ = ["spread_words", "trust_table", "trust_text", "spread_sentence", "room_words", "learned_words"]


def spread_words(spread: str) -> str:
    """A candidate spread of the critic-greedy probe in words: "σ = 0.1", "uniform in the box"."""
    return "uniform in the box" if spread == "uniform" else f"σ = {float(spread):g}"


def trust_table(c: MainComparison) -> Table | Text:
    """The critic variants trained alone (:mod:`uavdc_core.pipeline.critic_trust`): each one's greedy
    choice around the SAC agent minus the agent, paired by seed, at each spread."""
    t = c.trust
    if not t:
        name = c.profile.name
        return Text(f"No critic variant was probed at profile {name} (`scripts/probe_critic_trust.py --profile {name}` "
                    "runs it).")
    at = choice(t)["trusted_at"]
    spreads = list(next(iter(t.values()))["minus_base"])
    made = sorted({m for v in t.values() for m in v["made_by"]})
    return Table({name: {"seeds": ", ".join(map(str, v["seeds"])),
                         **{f"{spread_words(sp)} − base (MB/J)": pages.fmt_ci(v["minus_base"][sp], sign=True)
                            + (" ✓" if sp in at[name] else "") for sp in spreads},
                         "Q / return (training data)": f"{v['q_over_return']:.2f}"}
                  for name, v in t.items()}, index="critics", name="p03-trust",
                 caption="Critic variants trained alone, as Algorithm 2 trains LLM-CRDT's (warm-up, then eq. (24) on "
                         "eq. (23)'s targets, eq. (26)'s soft update), with eq. (23) bootstrapping from the seed's SAC agent "
                         "instead of the target DT (the SARSA rows from the data's own next action, the IQL rows from "
                         "one-step targets on an expectile value): each learns Q of the data's policy. Each flies "
                         "the critic-greedy policy around that agent; the column is its return minus the agent's, paired "
                         "by training seed on the validation episodes of the critic-greedy probe above (one seed: no "
                         "interval). ✓: trusted there, its interval above zero. Made by "
                         + "; ".join(f"commit {m[0][:7]} ({m[1]})" for m in made)
                         + " (scripts/probe_critic_trust.py, book/tuning/).")


def trust_text(c: MainComparison) -> Text | None:
    """Which critic variants rank actions where the paper's critics do not, by the rule fixed before
    the probe ran (:func:`~uavdc_core.pipeline.critic_trust.choice`)."""
    if not c.trust:
        return None
    ch = choice(c.trust)
    failing = ", ".join(spread_words(sp) for sp in ch["failing"]) or "no spread"
    trusted = {n: sp for n, sp in ch["trusted_at"].items() if sp and n != PAPER_VARIANT}
    return Text(f"Trained alone ({{numref}}`tbl-p03-trust`), the paper's twin critics fall below the SAC agent (mean "
                f"over seeds) at {failing}. "
                + ("A variant counts as trusted if it beats the agent there, paired by seed. "
                   + (f"Trusted: {', '.join(ch['trusted'])}; chosen for LLM-CRDT: **{ch['chosen']}**. " if ch["chosen"] else
                      "No variant tried is trusted there, so none is chosen for LLM-CRDT"
                      + (" (with one seed a row has no interval, so none could be). " if all(
                          len(v["seeds"]) < 2 for n, v in c.trust.items() if n != PAPER_VARIANT) else ". "))
                   if ch["failing"] else "")
                + ("Where a variant's interval does lie above zero: " + "; ".join(
                    f"{n} at {', '.join(spread_words(s) for s in sp)}" for n, sp in trusted.items()) + "."
                   if trusted else "No variant's interval lies above zero at any spread.")
                + spread_sentence(c) + room_words(c.trust))


def spread_sentence(c: MainComparison) -> str:
    """How far the data reach from their agent, against how far the candidates at each spread lie."""
    if not c.data_spread:
        return ""
    from ..pipeline.critic_trust import candidate_distance
    spreads = [sp for sp in next(iter(c.trust.values()))["minus_base"] if sp != "uniform"]
    near = [d["median_norm"] for d in c.data_spread.values()]
    std = np.mean([d["std"] for d in c.data_spread.values()], axis=0)
    beyond = [spread_words(sp) for sp in spreads if candidate_distance(float(sp)) > max(near)]
    return (f" The data themselves reach only so far: a dataset action lies a median {min(near):.2f}–{max(near):.2f} "
            f"from its agent's (per component, standard deviations {', '.join(f'{v:.2f}' for v in std)}, mean over "
            "seeds), while a candidate lies a median " + ", ".join(
                f"{candidate_distance(float(sp)):.2f} at {spread_words(sp)}" for sp in spreads)
            + " from its base: "
            # only a spread whose candidates lie farther than the data's own noise asks about untried actions
            + (f"at {', '.join(beyond)} the candidates lie beyond the data's own noise, where the critics rank actions "
               "the data never tried; nearer, they stay within it." if beyond else
               "every spread stays within the data's own noise, so the critics rank actions like the data's."))


def room_words(t: dict) -> str:
    """What every critic tried leaves for eq. (25): the largest mean gain of a greedy choice over the
    agent at the spreads where the paper's critics do not fail, as a share of the agent's return,
    against the mean at the spreads where they do."""
    failing = choice(t)["failing"]
    near = [(d["mean"], name, sp, v["returns"][next(iter(v["returns"]))]) for name, v in t.items()
            for sp, d in v["minus_base"].items() if sp not in failing and sp != "uniform"]
    if not near or not failing:
        return ""
    gain, name, sp, base = max(near)
    far = [v["minus_base"][f]["mean"] for v in t.values() for f in failing if f in v["minus_base"]]
    where = " and ".join(spread_words(f) for f in failing)
    span = pages.minus(f"{min(far):+.3f} to {max(far):+.3f} MB/J")
    beyond = (f"at {where}, every one falls below the agent on the mean ({span})" if max(far) < 0 else
              f"at {where}, their means run from {span}")
    return (f" Over the {len(t)} critics tried, the largest mean gain of a greedy choice near the data is "
            + pages.minus(f"{gain:+.3f} MB/J ({100 * gain / base:+.1f} % of the agent's {base:.3f})")
            + f", by {name} at {spread_words(sp)}; "
            f"{beyond}. Where these critics rank actions, the best of these probes leaves eq. (25) "
            f"{pages.minus(f'{100 * gain / base:.1f}')} % to pull the DT towards, against the {paper.GAIN_OVER_DT_PCT['n_devices']:g} % over DT that the paper reports.")


def learned_words(evidence: dict[str, dict], check_status: str) -> str:
    """§3.6's answer to its heading, "Has the critic learned?", from Table 3.5 (review 24, B24-6: the numbers stood
    unread and the caption assumed the answer): each seed's held-out scale (Q / return, off by how much) and ranking
    (the correlation of Q with the return), and the critics' own budget check. The scale is shown learned only where
    every seed lies within the claims page's ±5 % margin of 1 and the check is at plateau; the ranking is read, not
    judged (no rule of the book sets how high a correlation must be)."""
    from .rules import and_list, signed
    from .verdicts import EQUAL_MARGIN
    if not evidence:
        return ""
    off = {s: 100 * (e["q_over_return"] - 1) for s, e in evidence.items()}
    scale = all(abs(x) <= 100 * EQUAL_MARGIN for x in off.values()) and check_status == "at plateau"
    return ("Has the critic learned? Held out, its Q is off the return by "
            + and_list([f"{signed(x)} on seed {s}" for s, x in off.items()])
            + " and correlates with it at " + and_list([f"{e['correlation']:.2f} on seed {s}" for s, e in evidence.items()])
            + " (1 would rank the held-out segments as their returns do)" + _pull_words(evidence)
            + f"; the critics' own budget check reads {check_status}. "
            + ("So the critics have learned the returns' scale here, each seed within the "
               f"±{100 * EQUAL_MARGIN:g} % margin, at their plateau." if scale else
               f"So that the critics have learned the returns is not shown at this build: that needs every seed's scale "
               f"within ±{100 * EQUAL_MARGIN:g} % of the return and the critics at their plateau."))


def _pull_words(evidence: dict[str, dict]) -> str:
    """Table 3.5's pull columns read: eq. (25)'s pull on the DT's action and how often the critics prefer it to the
    data's, held out (review 25: left unread); "" where the records lack them."""
    from .rules import and_list, signed
    if not all("pull" in e and "pull_positive_share" in e for e in evidence.values()):
        return ""
    share = {s: 100 * e["pull_positive_share"] for s, e in evidence.items()}
    # what the split means (review 26, B26-1): near half, the critics barely tell the two actions apart
    even = all(abs(x - 50) <= EVEN_SPLIT for x in share.values())
    return ("; eq. (25)'s pull on the DT's action, held out, is " + and_list(
        [f"{signed(e['pull'], '', 3)} on seed {s}" for s, e in evidence.items()]) + ", the critics preferring the DT's "
        "action to the data's on " + and_list([f"{x:.0f} % of segments on seed {s}" for s, x in share.items()])
        # read here, not sent to the probe below, which measures no pull of its own (review 27, B27-1)
        + (f": within {EVEN_SPLIT:g} points of an even split on every seed, so the critics barely tell the DT's action "
           "from the data's" if even else
           f": beyond {EVEN_SPLIT:g} points of an even split on some seed, so there the critics do rank one action above "
           "the other"))


EVEN_SPLIT = 10.0
"""How far from 50 % the critics' preference for the DT's action may lie and still read as an even split (points)."""

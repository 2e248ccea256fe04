"""The claims page's measured rows (verdict ``measured``): the paper's efficiencies audited against
the ceiling of its own Table I system, and where this build's methods stand.

The ceiling of an episode is its total data over delta * min_v P(v) (page 01), the energy of one slot
at the minimum-power speed: the return sums the slots' efficiencies, and no slot's exceeds its data over
that energy, so no return exceeds the ceiling. Two bounds
judge a number the paper reports:

* the **expected ceiling** of Table I's system and its per-episode spread, over many draws of its
  data (:func:`expected_ceiling`): a number above it exceeds what the system yields on average,
  and the row says by how many per-episode standard deviations, how often a single episode's
  ceiling reaches it, and over how many averaged episodes it could not arise;
* the ceilings of **this build's evaluation episodes** (page 01's results): a number above every
  one of them cannot come from these episodes, whatever the paper averaged.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import functools
import math
from typing import Any

import numpy as np

from .pages import fmt_ci, ordinal, same_means
from .results import LoraRankResults, OfflineComparisonResults, SystemModelResults
from .verdicts import CEILING_PREFIX, CEILING_REF, MEASURED, NOT_TESTED, ClaimRow, compare

__all__ = ["EXPECTED_DRAWS", "ONE_SIDED", "SINGLE_EPISODE", "MEAN_OF_EPISODES", "expected_ceiling", "hover_aware_ceiling",
           "paper_efficiencies", "ceiling_rows", "context_rows",
           "BEYOND_CRITIC", "beyond_critic_row"]

EXPECTED_DRAWS = 50_000
"""Draws of Table I's data behind the expected ceiling: its standard error, the per-episode spread
over about 224, lies below the third decimal the rows print (the draws take about a second)."""
ONE_SIDED = 0.95
"""The confidence at which a bound rules a reported number out (one-sided: it lies above)."""
DEFAULT_POINT = "LLM-CRDT at the default setting (Table II, r = 16)"


@functools.lru_cache(maxsize=None)
def expected_ceiling(draws: int = EXPECTED_DRAWS) -> dict[str, Any]:
    """The ceiling of Table I's system over ``draws`` resets of its environment (seeds 0, 1, ...):
    mean, per-episode standard deviation and the draws; with Table I's minimum and hover powers, and the
    mean of :func:`hover_aware_ceiling` over the same draws with the best rate of one RB behind it."""
    from ..sim.config import SystemConfig
    from ..sim.evaluation import make_env
    from ..sim.physics import achievable_rate, channel_gain, min_power_speed
    from ..sim.policies import energy_efficiency_upper_bound

    cfg = SystemConfig()
    env = make_env(cfg)
    data = np.array([env.reset(seed=s)[1]["total_data"] for s in range(draws)])
    b = np.array([energy_efficiency_upper_bound(cfg, d) for d in data])
    return {"mean": float(b.mean()), "sd": float(b.std(ddof=1)), "draws": draws, "values": b,
            "min_power_w": min_power_speed(cfg)[1], "hover_power_w": cfg.hover_power_w,
            "hover_aware": float(np.mean(hover_aware_ceiling(cfg, data))),
            "rb_rate": float(achievable_rate(channel_gain(0.0, cfg), 0.0, cfg)) / cfg.data_unit_bits,
            "n_rbs": cfg.n_rbs, "horizon": cfg.horizon}


def paper_efficiencies(r03: OfflineComparisonResults | None, r07: LoraRankResults | None) -> dict[str, float]:
    """Each efficiency the paper reports (Table II), by what it is, as the pages that quote it wrote it."""
    paper: dict[str, float] = {}
    if r03 and (r03.paper or {}).get("llm_crdt") is not None:
        paper[DEFAULT_POINT] = r03.paper["llm_crdt"]
    for r, v in ((r07.paper if r07 else None) or {}).items():
        if r != "16":
            paper[f"LLM-CRDT, LoRA {'full fine-tuning' if r == 'full' else f'rank r = {r}'} (Table II)"] = v[0]
    return paper


SINGLE_EPISODE, MEAN_OF_EPISODES = "a single episode", "a mean over episodes"
"""A row's ``above_ceiling``: what the expected ceiling rules the paper's number out for (every
episode's ceiling lies below it but for a rare draw; or only a mean over enough episodes), or ''."""


def _against_expected(v: float, e: dict[str, Any]) -> tuple[str, str]:
    """What the expected ceiling says of the paper's ``v``, and the row's ``above_ceiling``."""
    from scipy import stats

    z = (v - e["mean"]) / e["sd"]
    if z <= 0:
        return "below the expected ceiling: it rules nothing out", ""
    reach, rare = float(np.mean(e["values"] >= v)), 1 - ONE_SIDED
    head = (f"{z:.2f} per-episode SDs above the expected ceiling: {100 * reach:.1f} % of {e['draws']:,} draws of "
            "Table I's data give an episode a ceiling this high")
    if reach < rare:
        return (head + f", fewer than {100 * rare:g} %: unlikely (one-sided {100 * rare:g} % level) even for a single "
                "draw of its data, and ruled out as a mean over episodes whose data are drawn anew (the paper does "
                "not say whether its were)"), SINGLE_EPISODE
    n = math.ceil((stats.norm.ppf(ONE_SIDED) / z) ** 2)  # the mean of n ceilings spreads by SD / sqrt(n)
    return (head + f"; a mean over {n} or more episodes whose data are drawn anew has one this high less than "
            f"{100 * rare:g} % of the time (the paper says neither how many episodes it averaged nor whether it "
            "redrew their data)", MEAN_OF_EPISODES)


def _against_episodes(v: float, ceiling: dict[str, Any]) -> str:
    """What this build's evaluation episodes' ceilings say of ``v``."""
    per = ceiling.get("per_episode") or [ceiling["min"], ceiling["max"]]
    above = sum(v > c for c in per)
    where = (f"this build's {len(per)} evaluation episodes (an illustration: the paper did not fly them, and they "
             "sample the spread above)")
    return (f"above the ceiling of each of {where}" if above == len(per) else
            f"above the ceiling of {above} of {where}" if above else f"below the ceiling of each of {where}")


def hover_aware_ceiling(cfg, total_data):
    """The ceiling with the least hover that collecting ``total_data`` needs (MB/J), a relaxation of
    the episode: data are uploaded only while hovering, at most M RBs at once, each at most at the
    best rate a device gets (directly below the UAV, no interference), so a slot that collects d
    hovers at least d / (M r_max) s and costs at least delta * min P + that hover * (P(0) - min P).
    Each slot's d / energy is concave in d, so spreading the data evenly over the T slots maximises
    the return; the cap of a slot's hover at delta is dropped, which only raises the bound. Vectorised
    over ``total_data`` (MB)."""
    from ..sim.physics import achievable_rate, channel_gain, min_power_speed

    rate = cfg.n_rbs * float(achievable_rate(channel_gain(0.0, cfg), 0.0, cfg)) / cfg.data_unit_bits   # MB/s
    p_min = min_power_speed(cfg)[1]
    hover_s = total_data / (cfg.horizon * rate)   # per slot, the data spread evenly
    return total_data / (cfg.slot_s * p_min + hover_s * (cfg.hover_power_w - p_min))


def _default_point_words(v: float, e: dict[str, Any]) -> str:
    """The sentence the paper's default point deserves: its share of the ceiling without hovering, and
    of the ceiling that charges the least hover collection needs (:func:`hover_aware_ceiling`), so
    that a reader sees how much room hovering itself takes (review 6, item 2)."""
    h = e["hover_aware"]
    room = ("so the hover that collection needs does not by itself rule the paper's default out" if v < h else
            "and the paper's default lies above that ceiling too")
    return (f"; it lies at {100 * v / e['mean']:.1f} % of the ceiling, which assumes no hovering at all (every slot at "
            f"the minimum power, {e['min_power_w']:.2f} W, where hovering costs {e['hover_power_w']:.2f} W); charging "
            f"every slot the least hover its data need (at the best rate a device gets, directly below the UAV and without "
            f"interference, {e['rb_rate']:.2f} MB/s on each of Table I's {e['n_rbs']} RBs, the data spread evenly over its {e['horizon']} slots) lowers the expected "
            f"ceiling to {h:.3f} MB/J ({100 * h / e['mean']:.1f} % of it), {room}")


def ceiling_rows(r01: SystemModelResults | None, r03: OfflineComparisonResults | None,
                 r07: LoraRankResults | None) -> list[ClaimRow]:
    """One row per efficiency the paper reports: its share of the expected ceiling and what each
    bound (the expected ceiling with its spread, this build's evaluation episodes) rules out."""
    ceiling = r01.table1_ceiling if r01 else None
    paper = paper_efficiencies(r03, r07)
    if not ceiling or not paper:
        return [ClaimRow("The paper's efficiencies against the ceiling of its own Table I", "–", "–", NOT_TESTED,
                         "page 01 or the pages that quote the paper's numbers have not run", "01_system_model")]
    e = expected_ceiling()
    rows = []
    for what, v in paper.items():
        expected, above = _against_expected(v, e)
        note = f"{expected}; {_against_episodes(v, ceiling)}" + (_default_point_words(v, e) if what == DEFAULT_POINT else "")
        rows.append(ClaimRow(f"{CEILING_PREFIX}{what}", f"{v:g} MB/J",
                             f"{100 * v / e['mean']:.1f} % of the expected ceiling {e['mean']:.3f} MB/J (per-episode SD "
                             f"{e['sd']:.3f}); this build's evaluation episodes: {ceiling['min']:.3f}–{ceiling['max']:.3f}",
                             MEASURED, note, "01_system_model", ref=CEILING_REF, above_ceiling=above))
    return rows


def context_rows(r03: OfflineComparisonResults | None) -> list[ClaimRow]:
    """Our own rows, not claims of the paper: where each method stands."""
    from ..pipeline.experiments import LABELS

    if not r03:
        return [ClaimRow("Each method's share of the efficiency ceiling; LLM-CRDT against the planner", "–", "–", NOT_TESTED,
                         "page 03_offline_comparison has not run", "03_offline_comparison")]
    bound, fmt = r03.upper_bound, (lambda s: fmt_ci(s, unknown=""))  # noqa: E731
    alike = {m: (o, d) for a, b, d in same_means(r03.methods) for m, o in ((a, b), (b, a))}
    rows = [ClaimRow(f"{LABELS.get(m, m)}: share of the efficiency ceiling", "–",
                     f"{100 * s['mean'] / bound:.1f} % of {bound:.3f} MB/J", MEASURED,
                     f"the same share as {LABELS.get(alike[m][0], alike[m][0])} by chance: their means part only at the "
                     f"{ordinal(alike[m][1])} decimal, and their seeds' models score apart" if m in alike else "",
                     "03_offline_comparison")
            for m, s in r03.methods.items()]
    rows.append(ClaimRow("LLM-CRDT against the full-knowledge planner", "–",
                         f"LLM-CRDT {fmt(r03.methods['llm_crdt'])} vs planner {fmt(r03.reference['planner'])}", MEASURED,
                         "the planner reads device positions, hidden from the learned methods", "03_offline_comparison"))
    rnd = r03.reference["random"]
    side = {m: compare(v, rnd) for m, v in r03.methods.items()}
    names = lambda o: ", ".join(LABELS.get(m, m) for m, x in side.items() if x == o) or "none"  # noqa: E731
    rows.append(ClaimRow("Learned methods against the random policy", "–",
                         f"above: {names(1)}; below: {names(-1)}; overlapping: {names(0)} (random {fmt(rnd)})",
                         MEASURED, "a method below the random policy has not learned to fly at this profile's budget"
                         if -1 in side.values() else "no method is shown to fly better than at random, nor worse"
                         if set(side.values()) == {0} else "no method is shown to lie below the random policy",
                         "03_offline_comparison"))
    beyond = beyond_critic_row(r03)
    return ([beyond] if beyond else []) + rows


BEYOND_CRITIC = "Beyond the paper: critics trusted further from the data, chosen on validation seeds"


def beyond_critic_row(r03: OfflineComparisonResults | None) -> ClaimRow | None:
    """Issue 33's row beside "Critic regularisation helps" (which keeps its verdict on the paper's
    method), where page 03 shows the committed probe of critic variants (None elsewhere): which
    variants rank actions where the paper's twin critics fail, on validation seeds, and which is chosen."""
    trust = (r03.critic_trust or None) if r03 else None
    if not trust:
        return None
    ch, variants = trust["choice"], list(trust["variants"])
    spreads = ", ".join(("uniform" if sp == "uniform" else f"σ = {float(sp):g}") for sp in ch["failing"]) or "no spread"
    seeds = ", ".join(str(len(v["seeds"])) for v in trust["variants"].values())
    ours = (f"{len(variants) - 1} variants beside the paper's twin critics (training seeds each: {seeds}); "
            f"the twin critics fall below the SAC agent at {spreads}; trusted there: {', '.join(ch['trusted']) or 'none'}")
    if ch["chosen"] is None:
        return ClaimRow(BEYOND_CRITIC, "–", ours, MEASURED, "no variant tried is trusted where the paper's critics "
                        "fail, so no LLM-CRDT with other critics is trained", "03_offline_comparison")
    return ClaimRow(BEYOND_CRITIC, "–", ours + f"; chosen: {ch['chosen']}", MEASURED,
                    "this book does not train LLM-CRDT with the chosen critics yet: no verdict", "03_offline_comparison")

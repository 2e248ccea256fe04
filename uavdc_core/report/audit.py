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

Beside them every row gives the **hover-aware ceiling** (:func:`hover_aware_ceiling`), which also
charges the least hover that uploading the data needs. The no-hover ceilings count MB on both sides and
hold whatever a MB is in bits; the hover-aware one depends on how fast an RB uploads a MB, so it is
given under each reading of :data:`MB_READINGS` (review 7, item 10).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import dataclasses
import functools
import math
from typing import Any

import numpy as np

from .pages import fmt_ci, ordinal, same_means
from .results import LoraRankResults, OfflineComparisonResults, SystemModelResults
from .verdicts import CEILING_PREFIX, CEILING_REF, MEASURED, NOT_TESTED, ClaimRow, compare

__all__ = ["EXPECTED_DRAWS", "ONE_SIDED", "SINGLE_EPISODE", "MEAN_OF_EPISODES", "MB_READINGS", "expected_ceiling",
           "tail_words", "reach_share", "beyond_draws_words", "single_draw_words", "reached_words", "TAIL_RULE", "table_i_flight",
           "hover_aware_ceiling", "bits_words", "hover_reading_words", "untrained_row", "UNTRAINED", "seed_groups", "planner_reading",
           "paper_efficiencies", "AuditRow", "ceiling_context", "hover_values_words", "shared_context", "ceiling_rows", "context_rows",
           "BEYOND_CRITIC", "beyond_critic_row"]

EXPECTED_DRAWS = 50_000
"""Draws of Table I's data behind the expected ceiling: its standard error, the per-episode spread
over about 224, lies below the third decimal the rows print (the draws take about a second)."""
ONE_SIDED = 0.95
"""The confidence at which a bound rules a reported number out (one-sided: it lies above)."""
DEFAULT_POINT = "LLM-CRDT at the default setting (Table II, r = 16)"
MB_READINGS = (1e6, 8e6)
"""The readings of the paper's MB under which the hover-aware ceiling is given: 10^6 bits (this book's,
``data_unit_bits``) and 8·10^6 bits (a megabyte)."""


def bits_words(bits: float) -> str:
    """A reading of the MB as the text writes it: "10⁶ bits", "8·10⁶ bits", else "1,500,000 bits"."""
    return {1e6: "10⁶ bits", 8e6: "8·10⁶ bits"}.get(float(bits), f"{bits:,.0f} bits")


@functools.lru_cache(maxsize=None)
def expected_ceiling(draws: int = EXPECTED_DRAWS) -> dict[str, Any]:
    """The ceiling of Table I's system over ``draws`` resets of its environment (seeds 0, 1, ...):
    mean, per-episode standard deviation and the draws; with Table I's minimum and hover powers, the
    mean of :func:`hover_aware_ceiling` over the same draws with the best rate of one RB behind it, and
    under "hover" that ceiling's mean, SD and draws under each reading of the MB (this book's first,
    then :data:`MB_READINGS`; the data drawn in MB are the same under every reading)."""
    from ..sim.config import SystemConfig
    from ..sim.evaluation import make_env
    from ..sim.physics import achievable_rate, channel_gain, min_power_speed
    from ..sim.policies import energy_efficiency_upper_bound

    cfg = SystemConfig()
    env = make_env(cfg)
    data = np.array([env.reset(seed=s)[1]["total_data"] for s in range(draws)])
    b = np.array([energy_efficiency_upper_bound(cfg, d) for d in data])
    hover = {bits: hover_aware_ceiling(dataclasses.replace(cfg, data_unit_bits=bits), data)
             for bits in dict.fromkeys((float(cfg.data_unit_bits), *MB_READINGS))}
    return {"mean": float(b.mean()), "sd": float(b.std(ddof=1)), "draws": draws, "values": b,
            "min_power_w": min_power_speed(cfg)[1], "hover_power_w": cfg.hover_power_w,
            "hover_aware": float(np.mean(hover[float(cfg.data_unit_bits)])), "data_unit_bits": float(cfg.data_unit_bits),
            "hover": {bits: {"mean": float(h.mean()), "sd": float(h.std(ddof=1)), "values": h} for bits, h in hover.items()},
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


def tail_words(reach: float, z: float) -> str:
    """The one-sided test of a bound, in the one wording every bound's verdict uses (review 14, B14-1): ``reach``, the
    share of single draws of Table I's data whose bound reaches the number, below 5 % rules it out for a single draw,
    else only a mean over enough episodes (the mean of n bounds spreads by SD / sqrt(n); ``z``: SDs above the mean)."""
    from scipy import stats

    rare = 100 * (1 - ONE_SIDED)
    if reach < 1 - ONE_SIDED:
        return f"fewer than {rare:g} %: ruled out at the one-sided {rare:g} % level even for a single draw"
    n = math.ceil((stats.norm.ppf(ONE_SIDED) / z) ** 2)
    return (f"{rare:g} % or more: not ruled out for a single draw, only as a mean over {n} or more episodes whose data "
            f"are drawn anew (one-sided {rare:g} % level)")


def _against_expected(v: float, e: dict[str, Any]) -> tuple[str, str]:
    """What the expected ceiling says of the paper's ``v``, and the row's ``above_ceiling``."""
    z = (v - e["mean"]) / e["sd"]
    if z <= 0:
        return "below the expected ceiling: it rules nothing out", ""
    reach = float(np.mean(e["values"] >= v))
    head = (f"{z:.2f} per-episode SDs above the expected ceiling: {100 * reach:.1f} % of {e['draws']:,} draws of "
            f"Table I's data give an episode a ceiling this high, {tail_words(reach, z)}")
    if reach < 1 - ONE_SIDED:
        return (head + " of its data, and so as a mean over episodes whose data are drawn anew (the paper does not say "
                "whether its were)"), SINGLE_EPISODE
    return (head + ", and the paper says neither how many episodes it averaged nor whether it redrew their data",
            MEAN_OF_EPISODES)


def reach_share(row: dict) -> float | None:
    """The percentage of single draws of Table I's data (:func:`expected_ceiling`) whose ceiling reaches an audit
    row's paper number (its ``paper``, as :func:`ceiling_rows` writes it: "2.4632 MB/J"): the tail share that
    decides the row's ``above_ceiling`` (review 14, B14-1); None where the row gives no number."""
    try:
        v = float(str(row["paper"]).split()[0])
    except (KeyError, IndexError, ValueError):
        return None
    return 100 * float(np.mean(expected_ceiling()["values"] >= v))


def _shares(rows: list[dict], unknown: str) -> str:
    """The rows' :func:`reach_share` as the text lists them, "3.5 % and 1.2 %"; ``unknown`` where one has no number."""
    shares = [reach_share(r) for r in rows]
    if None in shares:
        return unknown
    words = [f"{x:.1f} %" for x in shares]
    return ", ".join(words[:-1]) + " and " + words[-1] if len(words) > 1 else words[0]


def beyond_draws_words(rows: list[dict]) -> str:
    """How the rows the expected ceiling rules out for a single draw lie above it, by the share of draws that
    decides it, for the landing and the claims page (review 14, B14-1): "lies above the efficiency ceiling of
    all but 3.5 % of the episodes its own Table I system draws"."""
    shares = _shares(rows, f"fewer than {100 * (1 - ONE_SIDED):g} %")
    return (f"{'lies' if len(rows) == 1 else 'lie'} above the efficiency ceiling of all but {shares} of the episodes "
            "its own Table I system draws" + ("" if len(rows) == 1 or " and " not in shares else " (in that order)"))


def single_draw_words(n: int) -> str:
    """:func:`tail_words`' verdict for ``n`` numbers below 5 %, as a sentence's clause: "fewer than 5 % of single
    draws of its data reach it: ruled out at the one-sided 5 % level even for a single draw"."""
    rare = 100 * (1 - ONE_SIDED)
    return (f"fewer than {rare:g} % of single draws of its data reach {'it' if n == 1 else 'each'}: ruled out at the "
            f"one-sided {rare:g} % level even for a single draw")


def reached_words(rows: list[dict]) -> str:
    """The rows the expected ceiling rules out only as a mean, by the same share: "38.0 % of single draws reach it,
    5 % or more"."""
    one, rare = len(rows) == 1, f"{100 * (1 - ONE_SIDED):g} %"
    shares = _shares(rows, "")
    if not shares:
        return f"{rare} or more of single draws reach {'it' if one else 'each'}"
    return (f"{shares} of single draws reach {'it' if one else 'them'}"
            + ("" if one else " (in that order)") + f", {rare} or more")


TAIL_RULE = (f"the share of single draws of Table I's data whose bound reaches the number: below "
             f"{100 * (1 - ONE_SIDED):g} %, the number is ruled out for a single draw (one-sided "
             f"{100 * (1 - ONE_SIDED):g} % level), else only as a mean over enough episodes whose data are drawn anew")
"""The rule of :func:`tail_words` stated once, for a caption (review 14, B14-1)."""


def _against_episodes(v: float, ceiling: dict[str, Any], first: bool = False) -> str:
    """What this build's evaluation episodes' ceilings say of ``v``; the ``first`` row of the table says
    once what the episodes are (review 7, item 13)."""
    per = ceiling.get("per_episode") or [ceiling["min"], ceiling["max"]]
    above = sum(v > c for c in per)
    where = f"this build's {len(per)} evaluation episodes" + (
        " (an illustration: the paper did not fly them, and they sample the spread above)" if first else "")
    return (f"above Table I's ceiling on each of {where}" if above == len(per) else
            f"above Table I's ceiling on {above} of {where}" if above else f"below Table I's ceiling on each of {where}")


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


def _hover_verdict(v: float, h: dict[str, Any]) -> str:
    """What one reading's hover-aware ceiling (mean, SD and draws) rules out of the paper's ``v``: the
    rule and the words of :func:`tail_words`, as the expected ceiling's verdict; the row's ``above_ceiling``
    stays the no-hover ceiling's, which holds under every reading."""
    if v <= h["mean"]:
        return f"the paper's number at {100 * v / h['mean']:.1f} % of it, which rules nothing out"
    z, reach = (v - h["mean"]) / h["sd"], float(np.mean(h["values"] >= v))
    return (f"the paper's number {z:.2f} per-episode SDs above it: {100 * reach:.1f} % of the draws reach it, "
            + tail_words(reach, z))


def _hover_words(v: float, e: dict[str, Any], explained: bool = False) -> str:
    """The hover-aware ceiling against the paper's ``v`` under each reading of the MB, this book's
    first: which of the paper's numbers each reading's bound rules out (review 7, item 10). In the row
    that ``explained`` it (:func:`_default_point_words`), its value at this book's reading is not repeated."""
    (own, h), *others = e["hover"].items()
    # the explaining row has given this reading's bound and share already (review 8, B-12): only a verdict
    # that says more than "rules nothing out" is added
    own_verdict = f" (with this book's reading, {_hover_verdict(v, h)})" if v > h["mean"] else ""
    rest = [f"read as {bits_words(b)} it is {o['mean']:.3f} MB/J: {_hover_verdict(v, o)}" for b, o in others]
    if explained:
        return ("; that ceiling depends on the reading of the MB, which sets how fast an RB uploads one" + own_verdict
                + (": " + "; ".join(rest) if rest else ""))
    return (f"; the hover-aware ceiling, with 1 MB read as {bits_words(own)} (this book's reading), is {h['mean']:.3f} "
            f"MB/J: {_hover_verdict(v, h)}" + "".join(f"; {w}" for w in rest))


def hover_reading_words() -> str:
    """What the hover-aware ceiling is under each reading of the MB, for a page that says the no-hover
    ceiling holds whatever a MB is (the landing page's finding): "the hover-aware ceiling beside it in
    the audit does not: 2.377 MB/J with 1 MB read as 10⁶ bits (this book's reading), 2.352 with 8·10⁶ bits"."""
    e = expected_ceiling()
    (own, h), *others = e["hover"].items()
    return (f"the hover-aware ceiling beside it in the audit does not: {h['mean']:.3f} MB/J with 1 MB read as "
            f"{bits_words(own)} (this book's reading)" + "".join(f", {o['mean']:.3f} with {bits_words(b)}" for b, o in others))


def table_i_flight(system) -> str:
    """What a flight on Table I's system is to this build (review 14, B14-12): "Table I's system" where the build's
    ``system`` (a SystemConfig or a results file's section; None where unknown) is Table I's or unknown, else
    "Table I's system, not the one this build trains on"."""
    from .pages import is_table_i
    return "Table I's system" + ("" if system is None or is_table_i(system) else ", not the one this build trains on,")


def _planner_words(v: float, e: dict[str, Any], ceiling: dict[str, Any], system=None) -> str:
    """The full-knowledge planner of page 01 flown on Table I's system (issue 32, item 1): how much of the
    expected ceiling a flight that knows every device's data reaches, beside the paper's default; ``system``:
    the build's (:func:`table_i_flight`)."""
    p = ceiling.get("planner")
    if not p:
        return ""
    n, share = len(p["per_episode"]), 100 * p["mean"] / e["mean"]
    return (f"; the full-knowledge planner of the system model page (where it is shown), which knows every device's data and "
            f"position, flying {table_i_flight(system)} on the seeds of the build's {n} evaluation "
            f"episode{'s' * (n != 1)}, reaches {p['mean']:.3f} MB/J, {share:.1f} % of the "
            f"expected ceiling: the paper's default lies {100 * v / e['mean'] - share:.1f} points of the ceiling "
            + ("above" if v > p["mean"] else "below") + " that heuristic flight")


def _default_point_words(v: float, e: dict[str, Any]) -> str:
    """The sentence the paper's default point deserves: its share of the ceiling without hovering, and
    of the ceiling that charges the least hover collection needs (:func:`hover_aware_ceiling`), so
    that a reader sees how much room hovering itself takes (review 6, item 2), and which reading of the
    MB that ceiling rests on (review 7, item 10)."""
    from ..sim.config import SystemConfig

    h, bits = e["hover_aware"], e.get("data_unit_bits", SystemConfig().data_unit_bits)   # Table I's reading
    room = ("so the hover that collection needs does not by itself rule the paper's default out" if v < h else
            "and the paper's default lies above that ceiling too")
    return (f"; it lies at {100 * v / e['mean']:.1f} % of the ceiling, which assumes no hovering at all (every slot at "
            f"the minimum power, {e['min_power_w']:.2f} W, where hovering costs {e['hover_power_w']:.2f} W) and holds "
            "whatever a MB is in bits; charging "
            f"every slot the least hover its data need (at the best rate a device gets, directly below the UAV and without "
            f"interference, {e['rb_rate']:.2f} MB/s on each of Table I's {e['n_rbs']} RBs with 1 MB read as "
            f"{bits_words(bits)}, the data spread evenly over its {e['horizon']} slots) lowers the expected "
            f"ceiling to {h:.3f} MB/J ({100 * h / e['mean']:.1f} % of it), {room}")


@dataclasses.dataclass(frozen=True)
class AuditRow(ClaimRow):
    """A ceiling-audit row that also carries what every audit row's shares rest on (:func:`ceiling_context`), for
    the audit table's caption to say once, not each row (review 18, B18-11)."""
    context: str = ""

    def with_note(self, note: str) -> "AuditRow":
        return dataclasses.replace(self, note=note)

    def to_dict(self) -> dict[str, str]:
        """A :class:`ClaimRow`'s dict (what :meth:`ClaimRow.from_dict` reads back): the context is the caption's."""
        return {k: v for k, v in super().to_dict().items() if k != "context"}


def ceiling_context(r01: SystemModelResults | None) -> str:
    """What the audit rows' shares are of, said once (review 18, B18-11): the expected ceiling with its per-episode
    SD, the hover-aware one with the reading of the MB it rests on, and Table I's ceiling on this build's evaluation
    episodes, from :func:`expected_ceiling` and page 01's results as :func:`ceiling_rows` reads them; '' without them."""
    ceiling = r01.table1_ceiling if r01 else None
    if not ceiling:
        return ""
    e = expected_ceiling()
    # the hover-aware values are the caption's (:func:`hover_values_words`): the landing page gives them its own way
    # (:func:`hover_reading_words`), once (review 19, B19-8)
    return (f"The expected ceiling is {e['mean']:.3f} MB/J (per-episode SD {e['sd']:.3f} MB/J); Table I's ceiling on "
            f"this build's evaluation episodes is {ceiling['min']:.3f}–{ceiling['max']:.3f} MB/J.")


def hover_values_words() -> str:
    """The hover-aware ceiling under each reading of the MB, for the audit table's caption: "The hover-aware ceiling
    is 2.377 MB/J with 1 MB read as 10⁶ bits (this book's reading), 2.352 with 8·10⁶ bits."."""
    (own, h), *others = expected_ceiling()["hover"].items()
    return (f"The hover-aware ceiling is {h['mean']:.3f} MB/J with 1 MB read as {bits_words(own)} (this book's reading)"
            + "".join(f", {o['mean']:.3f} with {bits_words(b)}" for b, o in others) + ".")


def shared_context(rows: list) -> str:
    """The context the audit ``rows`` share (:attr:`AuditRow.context`), for their table's caption; '' where no row
    carries one (rows read back from a results file, or page 01 has not run)."""
    return next((c for r in rows if (c := getattr(r, "context", ""))), "")


def ceiling_rows(r01: SystemModelResults | None, r03: OfflineComparisonResults | None,
                 r07: LoraRankResults | None) -> list[ClaimRow]:
    """One row per efficiency the paper reports: its share of the expected ceiling and what each
    bound (the expected ceiling with its spread, this build's evaluation episodes) rules out."""
    ceiling = r01.table1_ceiling if r01 else None
    paper = paper_efficiencies(r03, r07)
    if not ceiling or not paper:
        return [ClaimRow("The paper's efficiencies against the ceiling of its own Table I", "–", "–", NOT_TESTED,
                         "page 01 or the pages that quote the paper's numbers have not run", "01_system_model")]
    e, context = expected_ceiling(), ceiling_context(r01)
    system = (r01.profile_sections or {}).get("system")   # the build's, None where its results do not say
    rows = []
    for i, (what, v) in enumerate(paper.items()):
        expected, above = _against_expected(v, e)
        # the row that explains the hover-aware ceiling: the default point's, else the first
        explain = what == DEFAULT_POINT or (i == 0 and DEFAULT_POINT not in paper)
        note = (f"{expected}; {_against_episodes(v, ceiling, first=i == 0)}"
                + (_default_point_words(v, e) + _planner_words(v, e, ceiling, system) if explain else "")
                + _hover_words(v, e, explained=explain))
        # the row's own shares; the ceilings' values, their units and the episodes' range are the caption's, once
        # (review 16, B16-10; review 18, B18-11)
        rows.append(AuditRow(f"{CEILING_PREFIX}{what}", f"{v:g} MB/J",
                             f"{100 * v / e['mean']:.1f} % of the expected ceiling, "
                             f"{100 * v / e['hover_aware']:.1f} % of the hover-aware one",
                             MEASURED, note, "01_system_model", ref=CEILING_REF, above_ceiling=above, context=context))
    return rows


UNTRAINED = "Learned methods against the untrained behaviour agents"


def _curves(r02) -> dict[str, list[dict]]:
    """Page 02's learning curves, from its results file's dict or its typed record."""
    return (r02.get("curves") if isinstance(r02, dict) else getattr(r02, "curves", None)) or {}


def _untrained(r02) -> dict[str, dict[str, Any]]:
    """Each behaviour agent untrained: the first point of its learning curve where that point is step 0
    on every seed (the curves are scored on the evaluation episodes), as a summary over seeds."""
    from ..sim.evaluation import mean_ci

    curves = _curves(r02)
    return {m: mean_ci([c["returns"][0] for c in curves[m]]) for m in ("sac", "td3")
            if curves.get(m) and all(c.get("steps") and c["steps"][0] == 0 for c in curves[m])}


def seed_groups(methods: dict[str, dict], ref: dict) -> dict[str, list[str]]:
    """The methods (their keys) grouped by their per-seed reading against ``ref``, by the one per-seed
    rule (:func:`~.rules.sides_words`): {"below on every seed (2 of 2)": ["td3", "dt"], "the seeds disagree": ["sac"]}."""
    from .rules import sides_words

    groups: dict[str, list[str]] = {}
    for m, s in methods.items():
        groups.setdefault(sides_words(s, ref) or "no per-seed values", []).append(m)
    return groups


def _seed_groups(methods: dict[str, dict], ref: dict) -> str:
    """:func:`seed_groups` as the untrained row writes it: "below on every seed (2 of 2): TD3, DT; the seeds disagree: SAC"."""
    from ..pipeline.experiments import LABELS
    return "; ".join(f"{w}: {', '.join(LABELS.get(m, m) for m in ms)}" for w, ms in seed_groups(methods, ref).items())


def _below_start(curves: dict[str, list[dict]], agents) -> str:
    """The behaviour agents whose last checkpoint lies below their own untrained start, seed by seed by
    the one per-seed rule (:func:`~.rules.seed_sides`: beyond ±5 % of the start; review 8, B-7)."""
    from ..pipeline.experiments import LABELS
    from .rules import seed_sides

    out = []
    for m in agents:
        sides = seed_sides({"values": [c["returns"][-1] for c in curves[m]]}, {"values": [c["returns"][0] for c in curves[m]]})
        if sides:
            out.append(f"{LABELS.get(m, m)} on {sides.count(-1)} of {len(sides)} seeds")
    return ", ".join(out)


def untrained_row(r03: OfflineComparisonResults, r02) -> ClaimRow | None:
    """Review 7, item 1: the learned methods against the stronger untrained behaviour agent (step 0 of
    its learning curve, the same evaluation episodes), paired by training seed as Table 12.1's rules
    decide, and each method's per-seed reading by the one per-seed rule (review 8, B-1); what that
    agent scores against the random policy; and the behaviour agents that end below their own
    untrained start. None where page 02's curves do not start at step 0."""
    from ..pipeline.experiments import LABELS
    from .rules import outcome
    from .verdicts import WORD

    start = _untrained(r02)
    if not start:
        return None
    top = max(start, key=lambda m: start[m]["mean"])
    side = {m: outcome(s, start[top]) for m, s in r03.methods.items()}
    groups = "; ".join(f"{WORD[o]}: " + (", ".join(LABELS.get(m, m) for m, x in side.items() if x == o) or "none")
                       for o in sorted(set(WORD), key=[1, -1, 2, 0].index))
    above_means = [LABELS.get(m, m) for m, s in r03.methods.items() if s["mean"] > start[top]["mean"]]
    rnd, name = r03.reference["random"], LABELS.get(top, top)
    # the unit once per list, as the claims rows give it (review 15, B15-9)
    ours = ("untrained, at step 0 of each learning curve: "
            + ", ".join(f"{LABELS.get(m, m)} {fmt_ci(s, unknown='')}" for m, s in start.items())
            + f" MB/J; each method against the untrained {name} agent, paired by training seed: {groups}; "
            f"by each seed's own gain: {_seed_groups(r03.methods, start[top])}; by the means, above it: "
            + (", ".join(above_means) or "none"))
    above, shown = start[top]["mean"] > rnd["mean"], compare(start[top], rnd) == 1
    means = "" if shown else " by the means; their 95 % intervals overlap, so by the intervals it is not shown above random"
    note = (f"the untrained {name} agent {'already ' * above}scores {start[top]['mean'] / rnd['mean']:.2f} "
            f"times the random policy ({start[top]['mean']:.3f} against {rnd['mean']:.3f} MB/J on the same evaluation episodes"
            f"{means if above else ''})"
            + (", so lying above random does not by itself show that a method has learned where to fly" if above else "")
            + f"; the behaviour agents' last checkpoints lie below their own untrained start (beyond ±5 % of it): "
            + _below_start(_curves(r02), start) + "; the methods' comparisons are on the offline comparison page (03), "
            "the untrained agents' learning curves on the behaviour policies page (02)")
    # the row links to where its comparisons are (review 14, B14-10)
    return ClaimRow(UNTRAINED, "–", ours, MEASURED, note, "03_offline_comparison")


def planner_reading(crdt: dict, planner: dict) -> str:
    """LLM-CRDT against the planner as the book reads a comparison with a reference policy (review 12, B12-2):
    the two own intervals (the planner's over evaluation episodes), the means' gap by the ±5 % margin, and each
    training seed's model against the planner's mean by the same margin."""
    from .rules import gain_side, signed
    from .verdicts import EQUAL_MARGIN
    word = {1: "above it", -1: "below it", 0: "intervals overlapping"}[compare(crdt, planner)]
    gain, m = 100 * (crdt["mean"] / planner["mean"] - 1), 100 * EQUAL_MARGIN
    from .study_pages import CLOSE   # the means' words, not the rules table's "level" (review 15, B15-3)
    means = f"by the means {signed(gain)}" + ("" if gain_side(gain) else f" ({CLOSE})")
    below = sum(gain_side(100 * (v / planner["mean"] - 1)) < 0 for v in crdt.get("values") or [])
    seeds = crdt.get("values") or []
    per = f"; {below} of {len(seeds)} seeds' models below the planner's mean beyond ±{m:g} %" if seeds else ""
    return f"{word}; {means}{per}"


def context_rows(r03: OfflineComparisonResults | None, r02=None) -> list[ClaimRow]:
    """Our own rows, not claims of the paper: where each method stands. ``r02``: page 02's results (a
    dict or :class:`~.results.BehaviourPoliciesResults`; their learning curves give the untrained
    agents), read from ``r03``'s profile where not given."""
    from ..pipeline.experiments import LABELS
    from .results import load_results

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
                         f"LLM-CRDT {fmt(r03.methods['llm_crdt'])} vs planner {fmt(r03.reference['planner'])} MB/J: "
                         + planner_reading(r03.methods["llm_crdt"], r03.reference["planner"]), MEASURED,
                         "the planner reads device positions, hidden from the learned methods", "03_offline_comparison"))
    rnd = r03.reference["random"]
    side = {m: compare(v, rnd) for m, v in r03.methods.items()}
    names = lambda o: ", ".join(LABELS.get(m, m) for m, x in side.items() if x == o) or "none"  # noqa: E731
    profile = (getattr(r03, "origin_keys", None) or {}).get("profile")  # a typed record keeps it there
    r02 = r02 if r02 is not None else load_results("02_behaviour_policies", profile) if profile else None
    untrained, floor = untrained_row(r03, r02), max((s["mean"] for s in _untrained(r02).values()), default=None)
    rows.append(ClaimRow("Learned methods against the random policy", "–",
                         f"above: {names(1)}; below: {names(-1)}; overlapping: {names(0)} (random {fmt(rnd)} MB/J)",
                         MEASURED, ("a method below the random policy has not learned to fly at this profile's budget"
                         if -1 in side.values() else "no method is shown to fly better than at random, nor worse"
                         if set(side.values()) == {0} else "no method is shown to lie below the random policy")
                         + ("; random is not the floor of learning: an untrained behaviour agent scores above it by the means (next row)"
                            if floor is not None and floor > rnd["mean"] else ""),
                         "03_offline_comparison"))
    beyond = beyond_critic_row(r03)
    return ([beyond] if beyond else []) + rows + ([untrained] if untrained else [])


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

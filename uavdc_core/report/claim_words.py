"""The words the claims (:mod:`uavdc_core.report.claims`) build their rows from: a summary and a gain
as a row prints them, method labels, the tally of a note, a sweep's range and the system it was
measured at, Table II's gains beside ours, page 08's grid, and the paired differences a row shows
beside the methods' own intervals."""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import Any

from . import grids, pages, rules
from . import paper as _paper
from .pages import fmt_ci
from .gain_over_dt import over_dt_outcomes, whose_gain_words
from .verdicts import EQUAL_MARGIN, HELD, INCONCLUSIVE, NOT_HELD, WITHIN, WORD, equal, paired_equal, paired_outcome

__all__ = ["fmt", "gain_ends", "fmt_pct", "label", "labels", "tally", "default_point", "sweep_words", "shortfall_words", "shortfall_pages_words", "OVER_BENCHMARKS",
           "system_of", "opposite_words", "table_ii_words", "smollm2_grid", "paired_words", "own_dataset_words",
           "comparison_words", "NO_GAIN_WORDS", "HEIGHT_RULE", "paired_head", "seeds_outcome_words", "sweep_range", "sweep_range_words", "baseline_words", "scheduler_words", "level_seeds_words", "critic_share_words", "crdt_words", "critic_words", "paper_side", "paper_sides", "paper_count_words", "paper_seeds_words", "paper_pairs_words", "small_rank_words",
           "quantity_order", "dataset_equal", "collector_words", "premise_failures"]

_T2 = _paper.TABLE_II


def fmt(s: dict | None) -> str:
    return fmt_ci(s, unknown="")


def gain_ends(g: dict, say_cut: bool = False) -> tuple[str, bool]:
    """A paired gain in % with its 95 % interval's ends, the lower cut at −100 %: ("+170.6 % (−100.0 to +1854.3 %)",
    whether it was cut), the one form of every gain (review 19, B19-3; review 20, B20-5; review 21, B21-1); a lead
    says a cut once at its end, ``say_cut`` says it in the brackets of a gain standing alone."""
    ci = g.get("ci95")
    if ci is None or ci != ci:   # one seed: no interval (a zero-width one is still given)
        return pages.minus(f"{g['mean']:+.1f} %"), False
    low, high = g["mean"] - ci, g["mean"] + ci
    cut = low < -100
    return pages.minus(f"{g['mean']:+.1f} % ({max(low, -100.0):+.1f} to {high:+.1f} %"
                       + (", cut at −100 %" if cut and say_cut else "") + ")"), cut


def fmt_pct(s: dict | None) -> str:
    """A paired gain in % standing alone, "+2.4 % (−7.9 to +12.7 %)", a cut at −100 % said in its brackets: one form
    on every page, not "+2.4 ± 10.3 %" beside it (review 21, B21-1)."""
    return gain_ends(s, say_cut=True)[0] if s else "–"


def label(m: str) -> str:
    from ..pipeline.experiments import LABELS
    return LABELS.get(m, m)


def labels(ms) -> str:
    return ", ".join(label(m) for m in ms)


def tally(outcomes: list[int], what: str = "points") -> str:
    """How many comparisons went each way: "above 1, undecided 1 (of 2 points)"."""
    counts = {o: outcomes.count(o) for o in WORD if o in outcomes}
    return ", ".join(f"{WORD[o]} {n}" for o, n in counts.items()) + f" (of {len(outcomes)} {what})"


def default_point(res, sweep: str) -> str | None:
    """The sweep's value at this build's system (the main comparison's point, whose models every
    sweep shares), as the page keys it; None where the file does not say."""
    from ..sim.config import SystemConfig
    system = (res.profile_sections or {}).get("system")
    if system is None:
        return None
    at = float(system.get(sweep, getattr(SystemConfig(), sweep)))
    return next((v for v in res.methods["llm_crdt"] if float(v) == at), None)


def sweep_words(res, sweep: str, gains: dict) -> str:
    """A sweep's range of LLM-CRDT's paired gain, and at which system it was measured (the claims
    page says once, above its table, that every sweep shares the main comparison's models)."""
    system = (res.profile_sections or {}).get("system")
    where = "" if system is None else ", at Table I's system" if pages.is_table_i(system) else \
        ", at this build's system, not Table I's"
    shared = default_point(res, sweep)
    text = rules.range_words(gains, sweep) + where
    if shared is not None and len(gains) > 1:
        text += f"; {rules.point_words(sweep, shared)} is the main comparison's point"
    return text


def shortfall_words(pages_results: dict[str, Any], against: str = "the strongest other method") -> str:
    """The sweep points where LLM-CRDT lies below the strongest other method on every training seed
    (:func:`~.rules.below_every_seed_points`), over the sweep pages given ({sweep: its results}),
    "" where there is none: "LLM-CRDT lies below the strongest other method on every seed at H = 60 m
    (BC) and ω_max = 0.8 rad (SAC)"."""
    points = [f"{p} ({label(m)})" for sweep, res in pages_results.items() if res is not None
              for p, m in rules.below_every_seed_points(res.methods, sweep)]
    return f"LLM-CRDT lies below {against} on every seed at {rules.and_list(points)}" if points else ""


OVER_BENCHMARKS = ("omega_max", "d_max")
"""The sweeps whose rows judge LLM-CRDT against the strongest other method ("than the benchmarks"), not DT."""


def shortfall_pages_words(sweeps: dict[str, Any]) -> str:
    """:func:`shortfall_words` for the main row, linked to the sweep pages that hold them (the row's own link names page
    03 only: review 15, B15-12), with which row judges each: a row over DT judges none against another method (review
    23, B23-5); "" where no point falls short on every seed."""
    from .sweep_claims import SWEEP_NAME   # late: that module words its rows with this one's helpers
    if not (short := shortfall_words(sweeps)):
        return ""
    held = [s for s, res in sweeps.items() if res is not None and rules.below_every_seed_points(res.methods, s)]
    name = {s: SWEEP_NAME[s].split(" (")[0] for s in held}
    judged, unjudged = ([name[s] for s in held if (s in OVER_BENCHMARKS) == j] for j in (True, False))
    whose = ", and ".join(filter(None, [   # one clause: it stays inside "not judged in this row"
        judged and f"the {rules.and_list(judged)}'s row{'s' * (len(judged) > 1)} judge{'s' * (len(judged) == 1)} it "
                   "against the strongest other method",
        unjudged and f"no row judges the {rules.and_list(unjudged)}'s, {'its row' if len(unjudged) == 1 else 'their rows'} "
                     "comparing LLM-CRDT with DT"]))
    links = rules.and_list([pages.doc_link(f"04_system_settings_{s}", name[s]) for s in held])
    return f"across the sweeps, {short}, on the {links} pages (shown there, not judged in this row: {whose})"


def system_of(res) -> str:
    sections = res.profile_sections
    return f"at {pages.system_name(sections.get('system') or {})}" if sections else "at the main comparison's system"


def opposite_words(a: dict, b: dict, paper_gain: float, s: dict | None = None) -> str:
    """Where every seed's own gain of ``a`` over ``b`` (:func:`~.rules.own_gains`) has the opposite
    sign of the paper's gain, the clause that says so, to come before where the paper's number lies
    against our interval (an interval that holds it at two seeds, t = 12.7, says little): "every
    seed's own gain goes the other way from the paper's (−58.0 %, −87.4 %), though "; where our
    interval ``s`` holds the paper's number and every seed lies on one side of it, that side (review 8,
    B-11): "every seed's own gain lies below the paper's (−48.9 %, +14.5 %), though "; else ""."""
    own = rules.own_gains(a, b)
    if len(own) < 2:
        return ""
    listed = ", ".join(map(rules.signed, own))
    if all(v * paper_gain < 0 for v in own):
        return f"every seed's own gain goes the other way from the paper's ({listed}), though "
    side = paper_side(own, paper_gain)
    if s is None or rules.paper_position(paper_gain, s) != "inside" or side not in ("above", "below"):
        return ""
    return f"every seed's own gain lies {side} the paper's ({listed}), though "


def paper_sides(own: list[float], paper_gain: float) -> list[int]:
    """Each seed's own gain (in %) against the paper's gain by the one per-seed rule
    (:func:`~.rules.seed_sides`; review 10, B10-6): +1 beyond +:data:`~.verdicts.EQUAL_MARGIN` of it (for a
    gain in %, 5 points), -1 beyond −it, 0 ("level") within it."""
    return [rules.gain_side(g - paper_gain) for g in own]


_SIDE = {1: "above", -1: "below", 0: "level with"}
"""A side of a reference (:func:`~.rules.seed_sides`, :func:`paper_sides`) in words."""


def paper_side(own: list[float], paper_gain: float) -> str:
    """Where the seeds' own gains lie against the paper's gain, by :func:`paper_sides`: "above" or
    "below" (every seed beyond the margin), "level with" (every seed within it), else "on both sides of"."""
    sides = set(paper_sides(own, paper_gain))
    return _SIDE[sides.pop()] if len(sides) == 1 else "on both sides of"


_PAPER_SIDE = {1: "above it", -1: "below it", 0: f"level: within ±{100 * EQUAL_MARGIN:g} points of it"}
"""A seed's side of the paper's number (:func:`paper_sides`), as a named seed's parenthesis says it."""


def paper_count_words(items: list[tuple[str, float]], paper_gain: float, unit: str) -> str:
    """Named own gains (("seed 0 at N = 20", +33.2), ...) against the paper's gain by :func:`paper_sides`,
    counted over ``unit`` ("seeds", "(point, seed) pairs"): "every seed's own gain lies above the paper's
    29.5 %" (of pairs: "… at every point (4 of 4 (point, seed) pairs)"), or "each seed's own gain lies above
    the paper's 29.5 % at 3 of 4 (point, seed) pairs (seed 0 at N = 20: +33.2 %, level: within ±5 points of
    it)", the others named where few; "" without two gains."""
    n, sides = len(items), paper_sides([g for _, g in items], paper_gain)
    if n < 2:
        return ""
    paper = f"the paper's {paper_gain:g} %"
    if len(set(sides)) == 1:
        within = f" (within ±{100 * EQUAL_MARGIN:g} points of it)" if not sides[0] else ""
        return f"every seed's own gain lies {_SIDE[sides[0]]} {paper}{within}" + (
            "" if unit == "seeds" else f" at every point ({n} of {n} {unit})")
    both = {1, -1} <= set(sides)
    side = 1 if sides.count(1) >= sides.count(-1) else -1
    if both and unit == "seeds":   # two seeds: one above and one below is a disagreement, not a count
        head, named = f"the seeds' own gains lie on both sides of {paper}", [i for i, s in enumerate(sides) if s == 0]
    else:
        at = "on" if unit == "seeds" else "at"
        head = f"each seed's own gain lies {_SIDE[side]} {paper} {at} {sides.count(side)} of {n} {unit}"
        named = [i for i, s in enumerate(sides) if s != side]
    listed = "; ".join(f"{items[i][0]}: {rules.signed(items[i][1])}, {_PAPER_SIDE[sides[i]]}" for i in named)
    return head + (f" ({listed})" if named and len(named) <= 3 else "")


def paper_seeds_words(a: dict, b: dict, paper_gain: float, s: dict, seed_ids: list[int] | None = None) -> str:
    """Where our interval ``s`` holds the paper's gain, how each seed's own gain of ``a`` over ``b`` lies
    against it (an interval over two seeds holds almost anything; review 8, B-11), by the ±5-point rule
    (:func:`paper_count_words`): "; every seed's own gain lies above the paper's 29.5 %";
    "" elsewhere or without per-seed values."""
    own = rules.own_gains(a, b)
    if len(own) < 2 or rules.paper_position(paper_gain, s) != "inside":
        return ""
    ids = seed_ids if seed_ids and len(seed_ids) == len(own) else range(len(own))
    return "; " + paper_count_words([(f"seed {i}", g) for i, g in zip(ids, own)], paper_gain, "seeds")


def paper_pairs_words(a: dict[str, dict], b: dict[str, dict], paper_gain: float, sweep: str,
                      seed_ids: list[int] | None = None) -> str:
    """How every (point, seed) pair's own gain of ``a`` over ``b`` ({point: summary}) lies against a
    number the paper states of the whole sweep, not as an "up to" (review 9, B9-7), by the ±5-point rule
    (:func:`paper_count_words`; review 10, B10-6): "; over the whole sweep, each seed's own gain lies above
    the paper's 25 % at 5 of 6 (point, seed) pairs (seed 0 at H = 60 m: +19.1 %, below it)"; "" without
    per-seed values."""
    items = [(f"seed {s} at {rules.point_words(sweep, v)}", g) for v in sorted(a, key=float)
             if v in b and len(own := rules.own_gains(a[v], b[v])) > 1
             for s, g in zip(seed_ids if seed_ids and len(seed_ids) == len(own) else range(len(own)), own)]
    words = paper_count_words(items, paper_gain, "(point, seed) pairs")
    return f"; over the whole sweep, {words}" if words else ""


def table_ii_words(e: dict, other_system: bool) -> str:
    """Each rank's paired gain over r = 0 against the paper's own gain over r = 0 (Table II, GPT-2):
    the same paired quantity, in %; its interval given once, where the paper's number is placed."""
    bits = []
    for k in e:
        if k == "0" or "0" not in e or grids.rank(k) not in _T2 or (g := rules.seed_gain(e[k], e["0"])) is None:
            continue
        paper_gain = round(100 * (_T2[grids.rank(k)].efficiency / _T2[0].efficiency - 1), 1)
        name = "full fine-tuning" if k == "full" else f"r = {k}"
        bits.append(f"{name}: {rules.signed(g['mean'])}, " + opposite_words(e[k], e["0"], paper_gain, g)
                    + rules.magnitude_words(paper_gain, g))
    system = "; ours measured at this build's system, not the paper's Table I" if other_system else ""  # said once
    return (f"; paired gain over r = 0, against the paper's gain over r = 0 (its Table II, GPT-2{system}): "
            + "; ".join(bits) if bits else "")


def smollm2_grid(r08) -> tuple[dict, list[int], list[int], int]:
    """Page 08's SmolLM2 points as {(layers, K): summary}, their depths, their Ks and the K the
    claims compare at (20 where it was trained)."""
    eff = {(int(v["layers"]), int(v["context_len"])): v for v in r08.smollm2}
    layers, ks = sorted({n for n, _ in eff}), sorted({k for _, k in eff})
    return eff, layers, ks, (20 if 20 in ks else ks[-1])


def own_dataset_words(a: dict, data: dict) -> str:
    """A model against its own seed's dataset, seed by seed: each seed's own gain and whether every
    seed lies on one side: "each seed's own gain over its dataset: −54.8 %, −40.0 %: below on every
    seed (2 of 2)"; "" without per-seed values."""
    own = rules.own_gains(a, data)
    if len(own) < 2:
        return ""
    return f"each seed's own gain over its dataset: {', '.join(map(rules.signed, own))}: {rules.sides_words(a, data)}"


def paired_words(a: dict, b: dict, name: str) -> tuple[str, dict[str, Any] | None]:
    """``name`` (a − b) paired by training seed (:func:`~.rules.paired_difference`) with each seed's
    difference, or the two means where either lacks per-seed values: ("2 − 1 layers paired +0.024 ±
    0.601 MB/J, per seed +0.071, −0.024", the difference)."""
    d = rules.paired_difference(a, b)
    if d is None:
        return f"{name}: {a['mean']:.3f} against {b['mean']:.3f} (no per-seed values)", None
    per = ", ".join(pages.minus(f"{v:+.3f}") for v in d["values"])
    return f"{name} paired {fmt_ci(d, sign=True)} MB/J, per seed {per}", d


def paired_head(a: dict, b: dict, name: str, page: dict | None = None) -> str:
    """The paired reading of :func:`comparison_words` without its seeds: "DT − … paired −0.231 ± 0.188 MB/J: below",
    what a claims row shows first where it decides the verdict (review 17, B17-3); ``page``: the page's own paired
    difference, where the two summaries lack per-seed values."""
    d = rules.paired_difference(a, b)
    if d is not None and len(rules.own_gains(a, b)) == len(d["values"]):
        return f"{name} paired {fmt_ci(d, sign=True)} MB/J: {WORD[rules.outcome(a, b)]}"
    if page:
        return f"{name} paired {fmt_ci(page, sign=True)} MB/J: {WORD[paired_outcome(page, b['mean'])]}"
    return paired_words(a, b, name)[0]


def comparison_words(a: dict, b: dict, name: str, page: dict | None = None) -> str:
    """``name`` (a − b) paired by seed, its outcome as the claims page reads it (:func:`paired_head`)
    and, in one list, each seed's difference with its own gain, counted by the one per-seed rule
    (:func:`~.rules.sides_words`): "DT − … paired −0.231 ± 0.188 MB/J: below; per seed −0.216 (−67.1 %),
    −0.245 (−75.7 %): below on every seed (2 of 2)" (review 8, B-12: one list, not two)."""
    d, own, head = rules.paired_difference(a, b), rules.own_gains(a, b), paired_head(a, b, name, page)
    if d is None or len(own) != len(d["values"]):
        return head
    per = ", ".join(f"{pages.minus(f'{v:+.3f}')} ({rules.signed(g)})" for v, g in zip(d["values"], own))
    return f"{head}; per seed {per}: {rules.sides_words(a, b)}"


def seeds_outcome_words(o: int, a: dict, b: dict, digits: int = 1) -> str:
    """An outcome (:data:`~.verdicts.WORD`) with the seeds behind it: each seed's own gain of ``a`` over ``b``
    (:func:`~.rules.own_gains`), counted by the one per-seed rule (:func:`~.rules.sides_words`): "undecided, per
    seed +5.95 %, +1.12 %: above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +1.1 %)"; the word alone
    without per-seed values of both. One rule for every gain a row or a closing gives, the largest too
    (review 15, B15-7)."""
    own, sides = rules.own_gains(a, b), rules.sides_words(a, b, digits)
    per = f", per seed {', '.join(rules.signed(v, ' %', digits) for v in own)}: {sides}" if own and sides else ""
    return WORD[o] + per


SCHEDULER_PAGE = "06_scheduler_comparison"
"""The page of Algorithm 1 against the baselines, whose sweep the scheduler rows give the range of."""


def sweep_range(sweep: dict | None, sch: str, parameter: str = "n_devices") -> str:
    """Algorithm 1's gain over ``sch`` across the scheduler page's sweep (``sweep``: its results' ``gain_pct``,
    {value: {baseline: gain in %, the ratio of the means}}), as the range an "up to" row gives
    (:func:`~.rules.range_words`): "from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points"; "" without the sweep."""
    import numpy as np

    gains = {v: ({"mean": float(g[sch])}, 0) for v, g in (sweep or {}).items()
             if g.get(sch) is not None and np.isfinite(g[sch])}
    return rules.range_words(gains, parameter) if gains else ""


def sweep_range_words(sweep: dict | None, sch: str, parameter: str = "n_devices") -> str:
    """:func:`sweep_range` as a row's clause, the page named by its title and linked, as the book names its
    chapters ("page 06" was a file's prefix no reader can find), and not judged; not "its own models": one point
    may be the main comparison's (review 16, B16-5; the paper's "up to 55 %" is a maximum over its Fig. 7 sweep:
    review 15, B15-8): "across paper Fig. 7's sweep of N (on the {doc}`Device selection and RB allocation <…>`
    page, not judged): from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points"; "" without the sweep."""
    across = sweep_range(sweep, sch, parameter)
    # named by the paper's figure: the row stands on the landing and claims pages and on that page itself (B17-2)
    return (f"across paper Fig. 7's sweep of {rules.SWEEP_SYMBOL[parameter]} (on the {pages.doc_link(SCHEDULER_PAGE)} "
            f"page, not judged): {across}") if across else ""


def baseline_words(sch: str, g: dict, table_i: dict | None, sweep: dict | None = None,
                   parameter: str = "n_devices") -> tuple[str, int]:
    """Algorithm 1 against baseline ``sch`` (``g``: page 06's {"gain_pct", "difference"}, LLM-CRDT flying) after
    its gain: the outcome of the difference against the baseline's mean (the margin's reference) and each
    seed's own gain, from the Table I summaries page 06's own sentence reads (review 10, B10-3), then the
    range over page 06's sweep (:func:`sweep_range_words`): ("undecided, per seed +5.95 %, +1.12 %: above on 1
    of 2 seeds (…); across the sweep of N on the … page (not judged): from +0.1 % (N = 10) to +2.4 % (N = 20),
    2 points", the outcome)."""
    a, b = ((table_i or {}).get(k, {}).get("llm_crdt") or {} for k in ("optimal", sch))
    o = paired_outcome(g["difference"], b.get("mean", 0.0))
    across = sweep_range_words(sweep, sch, parameter)
    return seeds_outcome_words(o, a, b, 2) + (f"; {across}" if across else ""), o


def scheduler_words(paired: dict[str, dict], table_i: dict | None, names: dict[str, str], sweep: dict | None = None,
                    parameter: str = "n_devices", why: bool = True) -> tuple[list[str], list[int]]:
    """Algorithm 1 against each baseline (``paired``: page 06's {baseline: {"gain_pct", "difference"}},
    LLM-CRDT flying): its paired gain, then :func:`baseline_words` (with ``sweep``, page 06's ``gain_pct``
    over its sweep of ``parameter``, the range beside the point judged: review 15, B15-8): ("+2.4 ± 10.3 %
    over random: undecided, per seed +5.95 %, +1.12 %: above on 1 of 2 seeds (…); across the sweep of N on the
    … page (not judged): from +0.1 % (N = 10) to +2.4 % (N = 20), 2 points", …), and each baseline's outcome.
    Baselines whose words are the same (the same gains, outcome, seeds and range) are named together, "over each of
    remaining-data-aware and channel-gain-aware", said once (review 18, B18-9) and, with ``why``, with the reason
    page 06 gives for such twins."""
    mark, said, outcomes = "\x00", {}, []   # each baseline's words without its name: equal words, one group
    for sch, g in paired.items():
        words, o = baseline_words(sch, g, table_i, sweep, parameter)
        said.setdefault(f"{fmt_pct(g['gain_pct'])} over {mark}: {words}", []).append(sch)
        outcomes.append(o)

    def who(group: list[str]) -> str:
        if len(group) == 1:
            return names[group[0]]
        twins = why and set(group) == TWIN_BASELINES   # page 06's reason holds for these two only
        return f"each of {rules.and_list([names[s] for s in group])}" + (
            " (the two identical here: they rank the covered devices alike and can part only in a slot with more "
            "covered devices than RBs)" if twins else "")
    return [w.replace(mark, who(group)) for w, group in said.items()], outcomes


TWIN_BASELINES = {"data_aware", "gain_aware"}
"""The two baselines that rank the covered devices by one score each, alike on every RB: with at most M covered
devices both serve them all (page 06's reason for their being identical)."""


def level_seeds_words(a: dict, b: dict) -> str:
    """For a claim of equality, on how many seeds ``a`` lies level with ``b`` (:func:`~.rules.seed_sides`),
    which "the seeds disagree" leaves to the reader (review 10, B10-3): ", equal within ±5 % on no seed
    (of 2)"; "" without per-seed values."""
    sides = rules.seed_sides(a, b)
    k, n = sides.count(0), len(sides)
    on = "no seed" if not k else "every seed" if k == n else f"{k} seed{'s' * (k > 1)}"
    return f", equal within ±{100 * EQUAL_MARGIN:g} % on {on} (of {n})" if n else ""


def critic_share_words(methods: dict[str, dict[str, dict]], sweep: str) -> str:
    """Whose LLM-CRDT's gain over DT is on a sweep page (``methods``): LLM-CRDT − LLM-DT at each point,
    its paired interval in MB/J with its outcome against ±5 % of LLM-DT's mean and each seed's own gain by
    the one per-seed rule, as the dataset-share row reads it (:func:`crdt_words`; review 14, B14-4), and
    LLM-DT against DT seed by seed (:func:`~.rules.pairs_words`): "LLM-CRDT − LLM-DT at ω_max = 0.8 rad
    paired −0.003 ± 0.034 MB/J: undecided, per seed −4.2 %, −0.0 %: level on every seed (within ±5 %); …";
    where every point lies within the margin, whose the gain over DT is (:func:`~.gain_over_dt.whose_gain_words`);
    "" where the page lacks LLM-DT or per-seed values."""
    crdt, lldt, dt = (methods.get(m) or {} for m in ("llm_crdt", "llm_dt", "dt"))
    diffs = {v: d for v in sorted(crdt, key=float) if v in lldt and (d := rules.paired_difference(crdt[v], lldt[v]))}
    got = [crdt_words(crdt[v], lldt[v], d, f"LLM-DT at {rules.point_words(sweep, v)}") for v, d in diffs.items()]
    if not got:
        return ""
    words = [w for w, _ in got]
    if all(o == WITHIN for _, o in got):  # every point inside the margin: the critic's share is too small to count
        words.append(whose_gain_words({"llm_crdt": crdt, "dt": dt}, list(diffs), sweep))
    backbone = rules.pairs_words(lldt, dt, "LLM-DT", "DT")
    # the count with the paired reading that decides beside it, as the sweep pages' closings give it (review 17, B17-1)
    paired = over_dt_outcomes({"llm_dt": lldt, "dt": dt}, sorted((v for v in lldt if v in dt), key=float), "llm_dt")
    if paired:
        backbone = (f"{backbone}, and " if backbone else "") + "LLM-DT − DT paired by seed " + ", ".join(
            f"at {rules.point_words(sweep, v)} {fmt_ci(d, sign=True)} MB/J: {WORD[o]}" for v, (d, o) in paired.items())
    return "; ".join(words + ([backbone] if backbone else []))


def collector_words(collecting: dict | None) -> str:
    """What collected the TD3 datasets, for the quality row: "the TD3 data come from an untrained
    actor on seeds 0 and 1 (…), the paper's from a trained TD3 agent", or their checkpoints' steps."""
    from .behaviour_page import untrained_seeds   # late: page 02's module loads the pipeline
    if not collecting:
        return ""
    if seeds := untrained_seeds(collecting):
        steps = collecting["per_seed"][0]["of_steps"]
        return (f"the TD3 data come from the untrained TD3 agent on seed{'s' * (len(seeds) > 1)} "
                f"{rules.and_list(list(map(str, seeds)))} (its collecting checkpoint is step 0 of {steps}, flown with "
                "the collection's action noise), the paper's from a trained TD3 agent")
    per = collecting["per_seed"]
    return (f"the TD3 datasets' collecting checkpoints: steps {', '.join(str(x['steps']) for x in per)} of "
            f"{per[0]['of_steps']}")


def premise_failures(returns: dict | None, collecting: dict | None) -> list[str]:
    """Where the quality claim's premise fails at this build, as clauses: the TD3 datasets not the weaker on
    the seeds' average (``returns``: page 05's dataset returns), and any seed's TD3 data from an untrained
    actor (``collecting``: page 02's TD3 record), where the paper's come from a trained agent."""
    import numpy as np

    from .behaviour_page import untrained_seeds
    out = []
    if returns and np.mean(list(returns["td3"].values())) >= np.mean(list(returns["sac"].values())):
        out.append("its TD3 datasets are not the weaker on the seeds' average")
    if seeds := untrained_seeds(collecting):
        out.append(f"they come from the untrained TD3 agent on seed{'s' * (len(seeds) > 1)} "
                   f"{rules.and_list(list(map(str, seeds)))}, not from a trained TD3 agent")
    return out


def dataset_equal(dt: dict, data: dict, paired: dict | None) -> tuple[str, str]:
    """Theorem 1's verdict and note where page 02 recorded no collecting checkpoint: DT against its own
    dataset's return, on the paired difference (``paired``, page 03's) where there is one (review 4,
    item 17), else on the two intervals (an equivalence test: overlap never shows equality)."""
    if paired:
        return paired_equal(paired, data["mean"], "the behaviour data's return")
    v = equal(dt, data)
    bound = abs(dt["mean"] - data["mean"]) + (dt.get("ci95") or float("nan")) + (data.get("ci95") or float("nan"))
    m = f"{100 * EQUAL_MARGIN:.0f} %"
    return v, {NOT_HELD: "the intervals are disjoint: DT is " + ("above" if dt["mean"] > data["mean"] else "below")
                         + " its behaviour data",
               HELD: f"the difference is within {m} of the behaviour data's return, interval included",
               INCONCLUSIVE: f"the intervals overlap, but the difference could be as large as {bound:.3f} MB/J "
                             f"({100 * bound / data['mean']:.0f} % of the behaviour data's return; equal would need "
                             f"{m}): overlap does not show equality"}[v]


def small_rank_words(e: dict[str, dict], top: str, head: bool = False) -> str:
    """The best small rank ``top`` against r = 0 (freezing) and against full fine-tuning, both halves of the
    claim's first comparison (review 8, B-5), each as the verdict reads it: the paired difference in MB/J
    with its outcome word, then each seed's difference and own gain by the one per-seed rule
    (:func:`comparison_words`; review 14, B14-6): "the best small rank, r = 4: r = 4 − r = 0 (freezing)
    paired −0.019 ± 0.081 MB/J: undecided; per seed −0.019 (−9.1 %), −0.008 (−4.0 %): below on 1 of 2 seeds
    (…); r = 4 − full fine-tuning paired …"; "" without per-seed values."""
    words = paired_head if head else comparison_words   # head: the paired readings alone, the row's lead (B17-3)
    bits = [words(e[top], e[ref], f"r = {top} − {name}") for ref, name in
            (("0", "r = 0 (freezing)"), ("full", "full fine-tuning"))
            if ref in e and rules.paired_difference(e[top], e[ref]) is not None]
    return f"the best small rank, r = {top}: " + "; ".join(bits) if bits else ""


ORDER_CLAIM = "LLM-CRDT outperforms LLM-DT and DT at every dataset share"
"""Paper line 559 (Fig. 6 (c)): "LLM-CRDT consistently outperforms both LLM-DT and DT across all settings"."""


def crdt_words(a: dict, b: dict, d: dict | None, who: str) -> tuple[str, int]:
    """LLM-CRDT (``a``) against ``who`` (``b``), the clause of the dataset-share row and of every row that
    gives LLM-CRDT − LLM-DT (review 14, B14-4): the paired difference ``d`` in MB/J read against ``b``'s
    mean as the claims page reads one (else the two summaries), with each seed's own gain counted by the
    one per-seed rule: ("LLM-CRDT − LLM-DT paired +0.000 ± 0.001 MB/J: within ±5 %, per seed +0.1 %, −0.0 %:
    level on every seed (within ±5 %)", the outcome)."""
    o = paired_outcome(d, b["mean"]) if d else rules.outcome(a, b)
    own, sides = rules.own_gains(a, b), rules.sides_words(a, b)
    head = f"paired {fmt_ci(d, sign=True)} MB/J" if d else f"{a['mean']:.3f} against {b['mean']:.3f} MB/J"
    per = f", per seed {', '.join(map(rules.signed, own))}: {sides}" if sides else ""
    return f"LLM-CRDT − {who} {head}: {WORD[o]}{per}", o


def critic_words(crdt: dict, lldt: dict, d: dict) -> str:
    """The main comparison's LLM-CRDT − LLM-DT (``d``: page 03's paired difference), for the two rows that
    read it: :func:`crdt_words`, as the dataset-share row gives the same difference, then what the
    interval says of the critic (:func:`~.rules.effect_words`, with the margin in MB/J)."""
    return f"{crdt_words(crdt, lldt, d, 'LLM-DT')[0]}; {rules.effect_words(d, lldt['mean'], 'LLM-DT', 'the critic')}"


def quantity_order(r05):
    """:data:`ORDER_CLAIM` judged at every dataset share of page 05's quantity study: LLM-CRDT − LLM-DT
    and LLM-CRDT − DT of the same seed on the same share (page 05's paired differences where it recorded
    them, as the low-data row reads them), each against the other method's mean within the margin, with
    the per-seed counts beside them; every share is one pair of comparisons (review 8, B-13)."""
    from .study_pages import share_words   # late: the study pages load the pipeline
    from .verdicts import NO_GAPS, Judgement, verdict
    from .where_tested import budget_gap

    qn, paired = r05.quantity, (r05.paired or {}).get("quantity") or {}
    parts, outcomes = [], []
    for f in sorted(qn, key=float):
        if "llm_crdt" not in qn[f]:
            continue
        got = [crdt_words(qn[f]["llm_crdt"], qn[f][m], paired.get(f, {}).get(f"llm_crdt-{m}")
                            or rules.paired_difference(qn[f]["llm_crdt"], qn[f][m]), label(m))
               for m in ("llm_dt", "dt") if m in qn[f]]
        parts.append(f"{share_words(float(f))}: " + "; ".join(w for w, _ in got))
        outcomes += [o for _, o in got]
    ours = "; ".join(parts) or "–"
    gap, gaps = budget_gap(r05, ["llm_crdt", "llm_dt", "dt"], "the dataset study", "dataset",
                           points=[share_words(float(f)) for f in qn])
    if gap or not outcomes:
        return Judgement.untested(ours, gap or "page 05 trained no LLM-CRDT on a share", gaps)
    return Judgement(ours, verdict(outcomes), f"per share, against LLM-DT and DT: {tally(outcomes, 'comparisons')}",
                     NO_GAPS)


COLLECTION_MODES = {"sample": "with actions sampled from its policy", "gaussian": "its mean action plus Gaussian noise",
                    "deterministic": "deterministically (its mean action)"}
"""How a dataset's episodes were flown (a dataset's ``collection_mode``), in the words of a row."""


def theorem1_words(r02) -> tuple[str, str]:
    """How Theorem 1's two behaviour references were flown (review 8, B-3): (the SAC dataset's own
    episodes, as page 02 recorded their collection mode; the clause that says which comparison decides
    the verdict and why). The collecting checkpoint is scored on the evaluation episodes with its mean
    action, as every curve point is; the results hold no score of it flown as its data were."""
    mode = (((getattr(r02, "datasets", None) or {}).get("SAC") or {}).get("collection mode")) if r02 else None
    flown = COLLECTION_MODES.get(mode, f"in collection mode {mode}" if mode else "with the agent's noisy actions")
    why = ("the behaviour policy Theorem 1 bounds DT by, on DT's own evaluation episodes and paired by seed; that "
           "checkpoint is scored deterministically "
           f"(its mean action), while its data were flown {flown}, which the results record only on the datasets' "
           "own episodes (given beside it, not paired with DT's)")
    return f"other episodes, flown {flown}", why


NO_GAIN_WORDS = {1: f"below +{100 * EQUAL_MARGIN:g} %", -1: f"above +{100 * EQUAL_MARGIN:g} %", 0: "undecided"}
"""A claim of little gain's outcome (:func:`~.rules.no_gain_outcome`) in the words of a note."""


HEIGHT_RULE = rules.HEIGHT_RULE   # said in the rules table too (review 20, B20-3)

"""A count of seeds and the paired interval that decides, set side by side: the rules table's "which interval
decides" is a paired one, so a closing that counts the seeds ("below on every seed (2 of 2)") gives each
comparison's paired interval and outcome beside the count, and says a method flies worse, gains or is lowered only
where that interval lies on the same side (review 15, B15-1; review 16, B16-1 and B16-4). Page 03's methods against
the two reference checkpoints its closing names, the untrained actor (:func:`untrained_reference_words`) and the
checkpoint that collected the data (:func:`stitching_words`), are read here by the same few functions."""
from __future__ import annotations

from ..pipeline.experiments import LABELS
from .behaviour_page import collecting_how, untrained_name, untrained_scores
from .pages import fmt_ci
from .rules import and_list, outcome, paired_difference, seed_sides, sides_words
from .verdicts import EQUAL_MARGIN, WITHIN, WORD

RESULT_NEUTRAL = True  # writes words from results; editing it retrains nothing (see cache.code_version)

__all__ = ["DECIDED_FIRST", "paired_groups", "paired_intervals", "seeds_side", "paired_beside", "seeds_clause",
           "points_words", "untrained_reference_words", "stitching_words"]

DECIDED_FIRST = (-1, 1, WITHIN, 0)
"""The order in which the groups of a sentence come: the decided outcomes before the undecided."""

Pairs = dict[str, tuple[dict, dict]]
"""Named comparisons, {name: (a, b)}: a against b paired by training seed."""


def paired_groups(pairs: Pairs) -> dict[int, list[str]]:
    """The names of ``pairs`` grouped by the paired outcome of a against b as the claims page reads it
    (:func:`~.rules.outcome`: above, below, within the margin, undecided), decided first."""
    got = {name: outcome(a, b) for name, (a, b) in pairs.items()}
    return {o: [k for k in pairs if got[k] == o] for o in DECIDED_FIRST if o in got.values()}


def paired_intervals(pairs: Pairs, names: list[str] | None = None, sep: str = " ") -> str:
    """Each named paired difference a − b with its 95 % interval (:func:`~.rules.paired_difference`):
    "TD3 −0.215 ± 0.856, DT −0.215 ± 0.342 MB/J"; ``sep`` between a name and its interval (": " after a
    sweep point); a nameless pair is its interval alone."""
    return ", ".join(f"{k}{sep}" * bool(k) + fmt_ci(paired_difference(*pairs[k]), sign=True)
                     for k in (pairs if names is None else names)) + " MB/J"


def seeds_side(a: dict, b: dict) -> int | None:
    """The side a count of seeds (:func:`~.rules.seed_sides`) claims for ``a`` against ``b``: +1 / -1 where every
    seed off the level lies on that side, :data:`~.verdicts.WITHIN` where every seed is level, None where they disagree."""
    off = {s for s in seed_sides(a, b) if s}
    return off.pop() if len(off) == 1 else (WITHIN if seed_sides(a, b) and not off else None)


def paired_beside(o: int, side: int | None, intervals: str) -> str:
    """The paired reading set after a count of seeds that claims ``side`` (:func:`seeds_side`): ", and paired by
    seed below (DT −0.231 ± 0.188 MB/J)" where the interval ``o`` agrees, ", but paired by seed undecided (…)" where
    the seeds claim a side the interval does not show (review 16, B16-4)."""
    return f", {'but' if side is not None and o != side else 'and'} paired by seed {WORD[o]} ({intervals})"


def seeds_clause(names: list[str], seeds: str) -> str:
    """Methods and their count of seeds against a reference ("it"), the count as :func:`~.rules.sides_words` writes it:
    "TD3+BC and BC lie below it on every seed (2 of 2)", "for LLM-DT and LLM-CRDT the seeds disagree"."""
    side, _, rest = seeds.partition(" ")
    if side not in ("above", "below", "level"):
        return f"for {and_list(names)} {seeds}"
    return f"{and_list(names)} {'lies' if len(names) == 1 else 'lie'} {side} {'with it' if side == 'level' else 'it'} {rest}"


def points_words(pairs: Pairs) -> str:
    """On how many points of ``pairs`` ({point: (a, b)}) the paired interval of a − b decides each way, the decided
    points named with their interval (review 16, B16-1): "above at 1 of the 7 points (ω_max = 0.8 rad: +0.029 ± 0.006
    MB/J) and undecided at 6"; "" without per-seed values."""
    pairs = {k: ab for k, ab in pairs.items() if paired_difference(*ab)}
    n, groups = len(pairs), paired_groups(pairs)
    every = {1: "the one point", 2: "both points"}.get(n, f"all {n} points")
    parts = [f"{WORD[o]} at " + (every if len(ks) == n else f"{len(ks)}" + f" of the {n} points" * (not i))
             + (f" ({paired_intervals(pairs, ks, ': ')})" if o in (1, -1) else "") for i, (o, ks) in enumerate(groups.items())]
    return and_list(parts)


def untrained_reference_words(methods: dict[str, dict], curves: dict[str, list[dict]]) -> str:
    """Every method of ``methods`` against the stronger untrained behaviour agent (step 0 of page 03's ``curves``;
    review 8, B-1): above it by the means; below it on every seed (seed_sides) or paired by seed, as the claims page's
    row (:func:`~.audit.untrained_row`) reads it: only an interval below says a method flies worse (review 15, B15-1)."""
    if not (untrained := untrained_scores(curves)):
        return ""
    top = max(untrained, key=lambda a: untrained[a]["mean"])
    u, name, n = untrained[top], untrained_name(top), len(untrained[top].get("values") or [])
    pairs = {LABELS.get(k, k): (v, u) for k, v in methods.items()}
    groups = {o: [k for k in ks if o == -1 or set(seed_sides(*pairs[k])) == {-1}] for o, ks in paired_groups(pairs).items()}
    lie = lambda ks: and_list(ks) + (" lies" if len(ks) == 1 else " lie")  # noqa: E731
    fly = lambda ks: f"{'it flies' if len(ks) == 1 else 'they fly'} worse than an actor no gradient has touched"  # noqa: E731
    words = [f"{lie(ks)} below it " + (f"paired by seed ({paired_intervals(pairs, ks)}): trained at this budget, {fly(ks)}"
                                       if o == -1 else f"on every seed ({n} of {n}, each beyond ±{100 * EQUAL_MARGIN:g} %)"
             + paired_beside(o, -1, paired_intervals(pairs, ks)) + f": that {fly(ks)} is not shown")
             for o, ks in groups.items() if ks]
    above = [LABELS.get(k, k) for k, v in methods.items() if v["mean"] > u["mean"]]
    return (f"Against {name} (step 0 of its learning curve, {u['mean']:.3f} MB/J on the same evaluation episodes): by "
            f"the means {lie(above) if above else 'no method lies'} above it; "
            + ("; ".join(words) or "no method lies below it on every seed or paired by seed") + ".")


def stitching_words(res: dict, r02: dict | None) -> str:
    """The paper's "stitching", a model above its own seed's dataset's return, by the one per-seed rule, and its
    confound (review 9, B9-1): that return was flown on the datasets' own episodes as page 02 (``r02``) records,
    the models with their mean action on the evaluation episodes. So each model is set against the checkpoint that
    collected its data, where page 03's SAC curve holds that checkpoint's score (its step) on those same episodes:
    its count of seeds beside its paired interval, as the untrained reference beside it (review 16, B16-4)."""
    from .claim_words import COLLECTION_MODES
    m, data, paired, r02 = res["methods"], res.get("behaviour_dataset") or {}, res.get("above_own_dataset") or {}, r02 or {}
    name = lambda ks: and_list([LABELS.get(k, k) for k in ks])  # noqa: E731
    above = [k for k in paired if k in m and set(seed_sides(m[k], data)) == {1}]
    one, clear = len(above) == 1, [k for k in above if paired[k].get("low", 0.0) > 0]
    mode = ((r02.get("datasets") or {}).get("SAC") or {}).get("collection mode")
    flown = f" and {COLLECTION_MODES[mode]}".replace("its ", "the collecting checkpoint's ") if mode in COLLECTION_MODES else ""
    out = [f"{name(above)} {'lies' if one else 'lie'} above {'its' if one else 'their'} own seed's dataset's return "
           f"{sides_words(m[above[0]], data).removeprefix('above ')}, paired"
           + (f"; the interval lies clear of zero for {name(clear)}." if clear else ", though no paired interval lies "
              "clear of zero.") + f" That return is no test of stitching here: it was flown on the datasets' own "
           f"episodes{flown}, while every model flies its mean action on the evaluation episodes."
           + (" BC, which imitates its data and cannot stitch, shows how far that alone lifts a model above them."
              if "bc" in above else "") + (" The SAC agent's own last checkpoint lies above them on every seed too."
                                           if set(seed_sides(m.get("sac") or {}, data)) == {1} else "")] if above else []
    col, curve = (r02.get("collecting") or {}).get("sac"), (res.get("curves") or {}).get("sac") or []
    at = [c["returns"][c["steps"].index(x["steps"])] for x, c in zip((col or {}).get("per_seed") or [], curve)
          if x["steps"] in c["steps"]]
    if not col or len(at) != len(data.get("values") or []) or any(abs(a - b) > 1e-9 for a, b in zip(at, col["values"])):
        return " ".join(out + ["The results do not score the checkpoint that collected the data on these evaluation "
                               "episodes, so the models are not set against it here." if col else ""]).strip()
    pairs = {LABELS.get(k, k): (m[k], col) for k in paired if k in m}
    groups = {}   # by the paired reading (the interval that decides), then by the count of seeds against the collector
    for o, ks in paired_groups(pairs).items():
        for k in ks:
            groups.setdefault((o, sides_words(*pairs[k]) or "no per-seed values"), []).append(k)
    ep = ((res.get("profile_sections") or {}).get("evaluation") or {}).get("episodes")
    return " ".join(out + [f"Against the checkpoint that collected each seed's data ({collecting_how({'sac': col}, 'sac')}; "
                           f"{col['mean']:.3f} MB/J), flown as the models are, with its mean action on the same "
                           f"{f'{ep} ' if ep else ''}evaluation episodes: " + "; ".join(
                               seeds_clause(ks, w) + paired_beside(o, seeds_side(*pairs[ks[0]]), paired_intervals(pairs, ks))
                               for (o, w), ks in groups.items()) + "."])

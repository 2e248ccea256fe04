"""Each page's closing section, "What this page found" (:func:`page_found`): one sentence per claim
the claims page judges on it, then what the page's own results say beyond its claim rows
(:func:`page_remarks`); a page without claims ends with its own findings. The build appends it to
the executed page (:func:`~uavdc_core.report.book.write_page_verdicts`)."""
from __future__ import annotations

from ..pipeline.experiments import DT_FAMILY, LABELS
from ..profiles import PROFILE_NAMES, load_profile
from . import results
from .behaviour_page import (SECTOR, untrained_name, collecting_how, collector_match_words, collector_trained_words,
                             quality_premise_words, random_words, untrained_scores, untrained_words)
from .pages import doc_link, fmt_ci, is_table_i
# page 03's methods against its two reference checkpoints, read paired and seed by seed (review 16, B16-4); re-exported
from .paired_reading import (paired_beside, paired_groups, paired_intervals, points_words, seeds_side, stitching_words,
                             untrained_reference_words)
from .rules import (and_list, effect_words, outcome, own_gains, paired_difference, pairs_words, point_words,
                    seed_sides, shape_words, sides_words, signed)
from .verdicts import (CEILING_PREFIX, EQUAL_MARGIN, HELD, INCONCLUSIVE, NO_EFFECT, NOT_HELD, WITHIN, WORD, overlap,
                       paired_outcome)

RESULT_NEUTRAL = True  # writes words from results; editing it retrains nothing (see cache.code_version)

__all__ = ["CLAIMS_PAGE", "FOUND_TAG", "FOUND_HEADING", "page_found", "page_remarks", "offline_found", "stitching_words",
           "scheduler_found", "lora_found", "height_shapes", "behaviour_found", "seeds_above_words", "quality_found",
           "greedy_found", "rank_steps", "ceiling_groups_words", "untrained_cause", "untrained_reference_words",
           "build_points", "learned_words", "over_dt_seed_words", "critic_pairs_words"]

CLAIMS_PAGE = "09_claims"
"""The page that reads every other page's results: the build runs it last."""

FOUND_TAG = "found"
"""The tag of the closing cell that :func:`~.book.write_page_verdicts` appends to a page with claims."""
FOUND_HEADING = "What this page found"


def page_found(page: str, profile: str, r: dict | None, forest: list | None = None) -> str | None:
    """The closing section of ``page``: one sentence per claim the claims page (results ``r``) judges on it, its
    verdict and ours against the paper's figure (the forest plot's per-seed gain where the landing page's figure
    shows it); None for a page without claims. ``forest``: the figure's rows (:func:`~.forest.forest_rows`)."""
    from .forest import claim_sentence, forest_rows

    rows = [row for row in (r or {}).get("rows", []) if row["page"] == page and row["verdict"] != "measured"]
    if not rows:
        return _found_without_claims(page, profile, r)

    gains: dict[str, list] = {}   # a claim may have several rows (LoRA: r = 16 and full fine-tuning)
    for f in (forest_rows(profile) if forest is None else forest):
        if f.has_interval:
            gains.setdefault(f.claim, []).append(f)
    # the paper's figures are Table I's: beside ours from another system they are what it claims, not a measurement of ours
    theirs = "" if is_table_i(load_profile(profile).system) else " (at its Table I; ours at this build's system)"
    lines = [f"## {FOUND_HEADING}", ""]
    for row in rows:
        fs = gains.get(row["claim"])
        # a row's lead, the reading its verdict rests on, where it has one: the whole chain is the claims page's
        # (review 19, B19-1: the fold a closing printed lacked the lead's numbers)
        against = claim_sentence(fs, theirs) if fs else f"ours: {row.get('lead') or row['ours']}; the paper: {row['paper']}"
        # a row names its page for the claims page ("page 01's instances"); on that page it is "this page's"
        against = against.replace(f"page {page[:2]}'s ", "this page's ")
        if page == "01_system_model":  # the Remark 1 row names its page by what it shows
            against = against.replace("the system model page's ", "this page's ")
        lines += [f"* **{row['claim']}** — {row['verdict']}: {against}.", ""]
    lines += [x for words in page_remarks(page, profile) if words for x in (words, "")]
    lines.append(f"Each verdict is decided as on {doc_link('09_claims', 'the claims page')}, where the notes say why.")
    return "\n".join(lines) + "\n"


def page_remarks(page: str, profile: str) -> list[str]:
    """What a page's closing section says beyond its claim rows, from its own results: page 01's reference policies,
    ceilings and LP cost; where LLM-CRDT stands among a sweep's methods (and the height curves' shapes); page 03's
    probes and stitching; the order of the DT family on page 05; which way page 08's means move with K and depth."""

    res = results.load_results(page, profile)
    if page == "01_system_model" and res:
        from .system_model_page import found_words
        r02 = results.load_results("02_behaviour_policies", profile) or {}   # the agents before any update: page 02's curves
        return [found_words(res, load_profile(profile).system, untrained_scores(r02.get("curves") or {}))]
    if page.startswith("04_system_settings_"):  # beyond DT: where LLM-CRDT stands among all the methods
        from .study_pages import over_dt_words, rise_words, standing_words
        res = res or {"methods": {"llm_crdt": {}}}
        shape = page == "04_system_settings_height" and res["methods"]["llm_crdt"]  # the shape the claim reads
        return [standing_words(res), height_shapes(res) if shape else rise_words(res), over_dt_words(res)]
    if page == "05_dataset_quality":  # §8.1 states the premise and the shifts: here what the data differ in, and the order
        from .study_pages import order_words
        return [quality_found(res or {}, results.load_results("02_behaviour_policies", profile) or {}), order_words(res or {})]
    if page == "08_context_and_backbone" and res:
        from .backbone_pages import context_found
        return [context_found(res)]
    if page == "03_offline_comparison" and res:   # its models against their data's collector: page 02's record
        return [offline_found(res, results.load_results("02_behaviour_policies", profile))]
    remark = {"06_scheduler_comparison": scheduler_found, "07_lora_rank": lora_found}.get(page)
    return [remark(res)] if remark and res else []


def offline_found(res: dict, r02: dict | None = None) -> str:
    """Page 03's own measurements beyond its claim rows: Q-guided inference's effect, read as the claims
    page reads a paired difference (:func:`~.rules.effect_words`), and the test of "stitching"
    (:func:`stitching_words`; ``r02``: page 02's results, which name the checkpoint that collected the data)."""
    from .q_guided_page import candidate_found

    m, out = res["methods"], [greedy_found(res.get("critic_greedy"), res.get("pull_ratio"))]  # its effect: its row
    q = ((res.get("q_guided") or {}).get("minus_algorithm_3"))
    if q:
        out.append(f"Q-guided inference against Algorithm 3, paired {fmt_ci(q, 5)} MB/J, "
                   + effect_words(q, m["llm_crdt"]["mean"], "LLM-CRDT", "Q-guided inference") + "."
                   + candidate_found(res["q_guided"].get("candidates")))
    out.append(stitching_words(res, r02))
    return " ".join(filter(None, out + [untrained_reference_words(m, res.get("curves") or {})]))


def quality_found(r05: dict, r02: dict) -> str:
    """Page 05's reading of its quality study beyond §8.1's premise and paired shifts (review 6, item 13): what the two
    datasets differ in beyond their returns, every seed's (page 02's spread of their returns and their largest
    heading share), and which decided shifts go with that difference."""
    data, q = r02.get("seed_datasets") or {}, r05.get("quality") or {}
    sac, td3 = data.get("sac") or {}, data.get("td3") or {}
    seeds = [s for s in sac if s in td3]
    if not seeds:
        return ""
    stat = lambda d, k, f: ", ".join(f(d[s][k]) for s in seeds)  # noqa: E731
    # a share to 0.1 %, as Table 2.3's three decimals give it (0.525 is 52.5 %, not a rounded-to-even 52 %; 0.7 is 70 %)
    std, pct = "{:.3f}".format, lambda x: f"{round(100 * x, 1):g} %"  # noqa: E731
    narrow = all(td3[s]["std (MB/J)"] < sac[s]["std (MB/J)"] for s in seeds)
    focused = all(td3[s][SECTOR] > sac[s][SECTOR] for s in seeds)
    words = (f"What the two datasets differ in beyond their returns, seed by seed ({', '.join(seeds)}; "
             f"{doc_link('02_behaviour_policies', 'the behaviour policies page')}): their episodes' returns spread by "
             f"a standard deviation of {stat(td3, 'std (MB/J)', std)} MB/J in TD3's against {stat(sac, 'std (MB/J)', std)} "
             f"in SAC's, and {stat(td3, SECTOR, pct)} of TD3's actions point into one 45° sector against "
             f"{stat(sac, SECTOR, pct)} of SAC's (a uniform heading puts {100 * 45 / 360:g} % there).")
    shifts = [(m, paired_difference(q["td3"][m], q["sac"][m])) for m in DT_FAMILY] if q.get("td3") and q.get("sac") else []
    moved = {LABELS[m]: o for m, d in shifts if d and (o := paired_outcome(d, q["sac"][m]["mean"])) in (1, -1)}
    kind = " and ".join(w for w, on in (("narrower in return", narrow), ("more concentrated in heading", focused)) if on)
    cause = untrained_cause(r02, kind, (q.get("td3") or {}).get("dt")) if kind else ""
    if not moved:
        return " ".join(filter(None, [words + (
            " No variant's shift from SAC to TD3 data is decided (the quality section above), so the build does not "
            "show that these differences matter to what the models learn."), cause]))
    rises = [k for k, o in moved.items() if o == 1]
    falls = [f"{k}'s fall on the TD3 data does not fit that reading." for k, o in moved.items() if o == -1]
    if not kind or not rises:
        return " ".join(filter(None, [words, cause, *falls]))
    return " ".join(filter(None, [words, f"The TD3 data are {kind} on every seed, and the rise of "
                     f"{' and '.join(rises)} on them (decided in the quality section above) goes with that: a decision "
                     "transformer imitates its data, and episodes that return alike and fly few headings leave it little "
                     "to tell apart by the return it is asked for. That reading is not tested here.", cause, *falls]))


def untrained_cause(r02: dict, kind: str, dt_td3: dict | None = None) -> str:
    """The plain cause of narrow TD3 data where page 02's results (``r02``) show one: every seed's TD3 datasets flown
    by the untrained actor (step 0) plus the profile's Gaussian noise, not by a trained agent as the paper's (review 7,
    item 2); "" where some seed's collector was trained. It explains the data, not what DT learns, so ``dt_td3`` (DT
    on the TD3 data) is set against that collector on the same evaluation episodes (review 8, B-4)."""
    per = ((r02.get("collecting") or {}).get("td3") or {}).get("per_seed") or []
    if not per or any(x["steps"] != 0 for x in per):
        return ""
    noise = "Gaussian exploration noise"
    if r02.get("profile") in PROFILE_NAMES:   # the noise the profile's agents collect with (page 02's Table 2.1)
        from ..learn.agents import BehaviourConfig
        noise = f"Gaussian noise of σ = {load_profile(r02['profile']).section('behaviour', BehaviourConfig).td3_sigma:g}"
    words = (f"A plainer cause comes first for the data themselves: on every seed ({len(per)} of {len(per)}) the TD3 "
             f"data are flown by {untrained_name('td3')}, its actor before any update plus {noise} (the "
             f"behaviour policies page), where the paper's come from a trained TD3 agent; such a collector is the "
             f"first cause to suspect for data {kind}, before anything a decision transformer learns from them.")
    return " ".join(filter(None, [words, collector_match_words(dt_td3, r02["collecting"]["td3"])]))


def greedy_found(g: dict | None, pull: float | None) -> str:
    """Page 03's answer to why the critic does not steer (review 6, item 6): the critic-greedy probe's decided spreads
    (a paired interval clear of zero), whether an interval fails near the data (§3.7 reads the seeds and concludes
    beside its table, which the closing names instead; review 15, B15-14; review 16, B16-10), and where the critics'
    section measures eq. (25)'s critic term's pull (``pull``: whether the page recorded it)."""
    import math

    from .critic_trust_page import spread_words
    from .greedy_seeds import NEAR, near_found, shown_spreads
    from .offline_comparison import GREEDY_BASE_WORDS

    parts, table = [], "{numref}`tbl-p03-greedy`"   # §3.7's table of the probe, its seeds read beside it
    if g and g.get("minus_base"):
        cells = [(b, sp) for b, sps in shown_spreads(g).items() for sp in sps if sp in g["minus_base"][b]]
        decided, failed_near = [], False
        for base, sp in cells:
            d = g["minus_base"][base][sp]
            if d.get("ci95") is not None and math.isfinite(d["ci95"]) and (d["low"] > 0 or d["high"] < 0):
                side = "below" if d["high"] < 0 else "above"
                failed_near |= base == NEAR and sp != "uniform" and side == "below"
                among = (f"uniform in the box, their choice lies {side} "
                         f"{GREEDY_BASE_WORDS[base].removeprefix('around ')}" if sp == "uniform" else
                         f"{spread_words(sp)} {GREEDY_BASE_WORDS[base]}, their choice lies {side} that action")
                decided.append(f"among candidates {among}, {fmt_ci(d, sign=True)} MB/J")
        if decided:
            parts.append(f"Why the critic does not steer, by the critic-greedy probe ({table}; the critics fly "
                         "the UAV themselves on validation episodes; paired over training seeds): " + "; ".join(decided)
                         + (f"; at the {len(cells) - len(decided)} other spreads and bases the paired interval contains zero, so "
                            "by the intervals their ranking there is shown neither to hold nor to fail"
                            if len(cells) > len(decided) else "") + ".")
        else:
            parts.append(f"The critic-greedy probe ({table}) decides no spread: at every one its interval contains zero.")
        # §3.7's conclusion, the intervals' and the seeds', stated, not only pointed to (review 20, B20-2)
        parts += [] if failed_near or NEAR not in g["minus_base"] else [f"{near_found(g)[:1].upper()}{near_found(g)[1:]} ({table})."]
    if pull is not None and math.isfinite(pull):   # the number, not only where it is measured (B20-2)
        parts.append(f"Over the last tenth of training eq. (25)'s critic term pulls the DT's actions with {100 * pull:.3g} % "
                     "of the force of its MSE term ({numref}`fig-p03-critics`).")
    return " ".join(filter(None, parts))


def scheduler_found(res: dict) -> str:
    """Page 06's own explanation of its small gains: along LLM-CRDT's flights no slot has more covered
    devices with data than RBs, so the schedulers rarely have a choice."""
    own, rb = res.get("rb_contention_llm_crdt"), res.get("rb_contention")
    if not own or not rb:
        return ""
    return (f"Why the gains are small here: along LLM-CRDT's flights a slot covers at most {own['max_covered']} devices "
            f"that still hold data, against M = {rb['n_rbs']} RBs, and more than M compete in "
            f"{100 * own['share_contended']:.1f} % of its slots"
            + (": every covered device gets an RB whichever scheduler runs, which leaves Algorithm 1 only the choice "
               "of which RB." if own["max_covered"] <= rb["n_rbs"] else "."))


def lora_found(res: dict) -> str:
    """Page 07's own findings beyond its claim row: which setting is highest by the means, and the one
    count of the paper's Table II that ours cannot reproduce (its full-fine-tuning row)."""
    from . import paper
    from .backbone_pages import rank_words

    e, counts, theirs = res.get("efficiency") or {}, res.get("gpt2_counts") or {}, paper.TABLE_II
    best = max(e, key=lambda k: e[k]["mean"]) if e else None
    out = [f"By the means over training seeds, {rank_words(best)} is the highest of this page's settings "
           f"({e[best]['mean']:.3f} MB/J).", rank_steps(e, res.get("trained_counts") or {})] if e else []
    if "full" in counts and "0" in counts:
        out.append(f"On GPT-2 our LoRA increments {'equal' if res.get('gpt2_increments_match_paper') else 'differ from'} "
                   f"the paper's Table II; its full-fine-tuning row counts {theirs['full'][1]:,} parameters, "
                   f"{theirs['full'][1] - theirs[0][1]:,} more than its own r = 0 row, where full fine-tuning adds none (ours: "
                   f"{counts['full']['total']:,} at both).")
    return " ".join(out)


def rank_steps(e: dict[str, dict], counts: dict[str, dict]) -> str:
    """Page 07's settings in the order of their means, each step's paired interval in MB/J and its outcome, which
    decide, then the step seed by seed (review 6, item 6: the claim row judges the best point; the steps between the
    others went unsaid; review 16, B16-4: a count of seeds is no paired reading), and what each setting trains."""
    from .backbone_pages import rank_words

    order = sorted(e, key=lambda k: -e[k]["mean"])
    per = {k: dict(enumerate(e[k].get("values") or [])) for k in order}
    pairs = {f"{rank_words(a)} − {rank_words(b)}": (a, b) for a, b in zip(order, order[1:])
             if len(per[a]) > 1 and len(per[a]) == len(per[b])}
    steps = [f"{paired_intervals({k: (e[a], e[b])}, sep=': ')}, {WORD[outcome(e[a], e[b])]}, and seed by seed "
             + seeds_above_words(per[a], per[b], rank_words(a), rank_words(b)) for k, (a, b) in pairs.items()]
    trains = [f"{rank_words(k)}: {counts[k]['trainable']:,}" for k in order if k in counts]
    return (("Each step down that order, paired by seed (the interval that decides): " + "; ".join(steps) + "."
             if steps else "") + (f" The parameters each setting trains: {', '.join(trains)}." if trains else "")).strip()


def height_shapes(res: dict) -> str:
    """The height curves' shapes, LLM-CRDT's and the planner's, by their means (paper Fig. 5 (d) claims a peak)."""
    h, planner = res["methods"]["llm_crdt"], {v: p["planner"] for v, p in (res.get("reference") or {}).items()}
    vals = sorted(h, key=float)
    words = [shape_words(vals, [h[v]["mean"] for v in vals], "LLM-CRDT", per=h)]
    if all(v in planner for v in vals):
        p = [planner[v]["mean"] for v in vals]
        steps = [100 * (b / a - 1) for a, b in zip(p, p[1:]) if a > 0]
        level = len(steps) == len(p) - 1 and all(abs(x) <= 100 * EQUAL_MARGIN for x in steps)
        # steps inside the margin are no turn, as the per-seed rule reads a seed there (review 8, B-9)
        words.append(f"the planner is level from {point_words('height', vals[0])} to {point_words('height', vals[-1])} "
                     f"(each step within ±{100 * EQUAL_MARGIN:g} %: {', '.join(map(signed, steps))})" if level else
                     shape_words(vals, p, "the planner"))
        peak = max(vals, key=lambda v: planner[v]["mean"])
        if not level and peak not in (vals[0], vals[-1]) and all(overlap(planner[peak], planner[v]) for v in (vals[0], vals[-1])):
            words[-1] += (", but its peak lies within the 95 % intervals of both ends (over the evaluation episodes): "
                          "the means alone show its turn")
    return ("By the means (LLM-CRDT's also seed by seed), " + "; ".join(words) + ". The verdict above judges LLM-CRDT's curve on "
            "its intervals, and only where its models are at plateau; the planner's is not judged.")   # no ") (": B23-3


def ceiling_groups_words(rows: list[dict], landing: bool = False) -> str:
    """The ceiling audit's two groups of the paper's efficiencies (in the claims page's ``rows``), one sentence for the
    landing page and the claims page's closing (review 15, B15-10): ruled out even for a single draw, and only as a mean,
    by the share of single draws that reach each (review 14, B14-1); the ``landing`` page adds the figures."""
    from .audit import MEAN_OF_EPISODES, SINGLE_EPISODE, beyond_draws_words, reached_words, single_draw_words
    single, means = ([r for r in rows if r.get("above_ceiling") == k] for k in (SINGLE_EPISODE, MEAN_OF_EPISODES))
    what = lambda r: r["claim"].removeprefix(CEILING_PREFIX)  # noqa: E731  (ClaimRow.audited, on the row's dict)
    which = "; ".join(f"{what(r)}: {r['paper']}, {r['ours']}" if landing else what(r) for r in single)
    head = (f"{len(single)} of the efficiencies the paper reports {beyond_draws_words(single)} ({which}): "
            f"{single_draw_words(len(single))}, and so as a mean over episodes whose data are drawn anew (the paper "
            "says neither how many episodes it averaged nor whether it redrew them)." if single else "")
    return " ".join(filter(None, [head, (
        f"{'; '.join(map(what, means))} {'lies' if len(means) == 1 else 'lie'} above the expected ceiling"
        f"{' too' * bool(single)}, but {reached_words(means)}: ruled out only as a mean over enough episodes whose "
        f"data are drawn anew ({'the claims page says' if landing else 'the audit table says'} how many)." if means else "")]))


def _audit_words(rows: list[dict]) -> str:
    """The claims page's own finding about the paper: the landing page's groups (:func:`ceiling_groups_words`)."""
    return (f"**The page's audit of the paper itself.** {words} The audit rows of {{numref}}`tbl-p09-audit` set each "
            "against the ceiling.") if (words := ceiling_groups_words(rows)) else ""


def build_points(profile: str) -> list[tuple[str, str, dict[str, dict]]]:
    """Every distinct point at which the DT family trained, pages 03-05: (its name, the behaviour agent whose data it
    trained on, {method: summary}); a point two pages share (the main comparison's) counts once, by its first name."""
    out, seen = [], set()

    def add(name: str, data: str, methods: dict[str, dict]) -> None:
        key = tuple(tuple(round(x, 12) for x in (methods.get(m) or {}).get("values") or []) for m in ("dt", "llm_dt"))
        if {"dt", "llm_dt"} <= set(methods) and key not in seen:
            seen.add(key)
            out.append((name, data, methods))
    add("the main comparison's point", "sac", (results.load_results("03_offline_comparison", profile) or {}).get("methods") or {})
    for sweep in ("n_devices", "d_max", "omega_max", "height"):
        res = results.load_results(f"04_system_settings_{sweep}", profile) or {}
        for v in (res.get("methods") or {}).get("dt") or {}:
            add(point_words(sweep, v), "sac", {m: per[v] for m, per in res["methods"].items() if v in per})
    r05 = results.load_results("05_dataset_quality", profile) or {}
    for data, methods in (r05.get("quality") or {}).items():
        add(f"the {data.upper()} data", data, methods)
    for share, methods in (r05.get("quantity") or {}).items():
        add(f"the {100 * float(share):g} % share", "sac", methods)
    return out


def learned_words(profile: str) -> str:
    """The claims page's closing findings across the pages (review 8, B-13): LLM-DT against DT seed by seed and paired
    at every SAC-data point and on the TD3 data (:func:`over_dt_seed_words`), where the critic's paired effect lies
    within the margin and seed by seed (:func:`critic_pairs_words`), the untrained reference and whether the SAC data's
    own collector lies above it (:func:`~.behaviour_page.collector_trained_words`), and the quality premise."""
    pts, m = build_points(profile), f"±{100 * EQUAL_MARGIN:g} %"
    out = [over_dt_seed_words(pts)]
    both = [(name, paired_difference(ms["llm_crdt"], ms["llm_dt"]), ms["llm_dt"]["mean"]) for name, _, ms in pts
            if "llm_crdt" in ms]
    both = [(name, paired_outcome(d, ref)) for name, d, ref in both if d]
    if both:
        within = [name for name, o in both if o == WITHIN]
        rest = {WORD[o]: [name for name, x in both if x == o] for _, o in both if o != WITHIN}
        out.append(f"LLM-CRDT − LLM-DT, paired by seed, lies within {m} of LLM-DT's mean at {len(within)} of the "
                   f"{len(both)} distinct points that train both" + "".join(f"; {w} at {and_list(names)}"
                                                                              for w, names in rest.items()) + "."
                   + critic_pairs_words({name: ms for name, _, ms in pts if "llm_crdt" in ms}))
    r03 = results.load_results("03_offline_comparison", profile) or {}
    r02 = results.load_results("02_behaviour_policies", profile) or {}
    floor = untrained_reference_words(r03.get("methods") or {}, r03.get("curves") or {})
    out += [f"On the main comparison's point: {floor[0].lower()}{floor[1:]}"] if floor else []
    # the data behind that floor: their own collector may fly level with the untrained actor (review 10, B10-1)
    collector = collector_trained_words(r02.get("collecting"), "sac", (r02.get("curves") or {}).get("sac"))
    out += [f"{collector}."] if collector else []
    out.append(quality_premise_words(r02))
    return ("**What the build found across the pages.** " + " ".join(filter(None, out))) if any(out) else ""


def over_dt_seed_words(pts: list[tuple[str, str, dict[str, dict]]]) -> str:
    """LLM-DT against DT at every SAC-data point of ``pts`` (:func:`build_points`), its count of (point, seed) pairs and
    beside it on how many points the paired interval, which decides, lies each way (review 16, B16-1: the count alone
    read as the gain over DT the paper claims, where the smoke build's intervals leave 6 of its 7 points undecided);
    on the TD3 data its seeds beside its interval."""
    sac = {name: (ms["llm_dt"], ms["dt"]) for name, data, ms in pts if data == "sac"}
    sides, paired = [s for ab in sac.values() for s in seed_sides(*ab)], points_words(sac)
    if not sides:
        return ""
    n = len(sac)
    head = (f"LLM-DT lies above DT on every seed at every point trained on SAC data ({len(sides)} of {len(sides)} "
            f"point-seed pairs, at {n} distinct points)" if set(sides) == {1} else
            f"LLM-DT against DT at the {n} distinct points trained on SAC data, per (point, seed) pair: above "
            f"{sides.count(1)}, level {sides.count(0)}, below {sides.count(-1)} (of {len(sides)})")
    agree = set(paired_groups({k: ab for k, ab in sac.items() if paired_difference(*ab)})) == {1}
    head += (f"{(', and' if agree else ', but') if set(sides) == {1} else ';'} paired by seed (the interval that decides) "
             f"LLM-DT − DT is {paired}" if paired else "")
    td3 = [(ms["llm_dt"], ms["dt"]) for _, data, ms in pts if data == "td3"]
    if td3 and (w := sides_words(*td3[0])):
        head += f"; on the TD3 data {w}" + paired_beside(outcome(*td3[0]), seeds_side(*td3[0]), paired_intervals({"": td3[0]}))
    return head + "."


def critic_pairs_words(points: dict[str, dict[str, dict]]) -> str:
    """LLM-CRDT against LLM-DT seed by seed at every point of ``points`` ({name: {method: summary}}), by the one
    per-seed rule (:func:`~.rules.pairs_words`), naming each pair off the level and each point whose interval is
    undecided although every seed lies level (review 10, B10-2): the intervals alone read "undecided" there."""
    a, b = ({k: ms[x] for k, ms in points.items()} for x in ("llm_crdt", "llm_dt"))
    count = pairs_words(a, b, "LLM-CRDT", "LLM-DT")
    if not count:
        return ""
    off = {1: [], -1: []}
    for k in a:
        for i, (g, s) in enumerate(zip(own_gains(a[k], b[k]), seed_sides(a[k], b[k]))):
            off.get(s, []).append(f"at {k} on seed {i} ({signed(g)})")
    named = ", ".join(f"{WORD[s]} {and_list(xs)}" for s, xs in off.items() if xs)
    level = [k for k in a if (sides := seed_sides(a[k], b[k])) and set(sides) == {0}
             and (d := paired_difference(a[k], b[k])) and paired_outcome(d, b[k]["mean"]) == 0]
    return (f" By the one per-seed rule, {count}" + (f"; off the level: {named}" if named else "") + "."
            + (f" At {and_list(level)} every seed lies level (each seed's own gain inside ±{100 * EQUAL_MARGIN:g} %), "
               "though the paired interval is undecided." if level else ""))   # the rules table's "level" (review 16, B16-3)


def _found_without_claims(page: str, profile: str, r: dict | None) -> str | None:
    """The closing section of a page that no claim is judged on, from its own results: page 02's
    behaviour agents against the random policy and its datasets' returns; the claims page's tally."""
    if page == CLAIMS_PAGE and r:
        judged = [row for row in r["rows"] if row["verdict"] != "measured"]
        tally = ", ".join(f"{sum(row['verdict'] == v for row in judged)} {v}"
                          for v in dict.fromkeys(row["verdict"] for row in judged))
        named = [f"{v}: " + "; ".join(row["claim"] for row in judged if row["verdict"] == v)
                 for v in (HELD, NO_EFFECT, NOT_HELD, INCONCLUSIVE)
                 if any(row["verdict"] == v for row in judged)]
        body = f"Of the {len(judged)} claims of the paper on this page, {tally} (profile **{profile}**)."
        return (f"## {FOUND_HEADING}\n\n{body}\n\n" + "".join(f"* {n}.\n" for n in named)   # then the page's audit of the paper
                + "".join(f"\n{x}\n" for x in (learned_words(profile), _audit_words(r["rows"])) if x))
    r02 = results.load_results(page, profile) if page == "02_behaviour_policies" else None
    if not r02:
        return None
    floor = untrained_words(r02["methods"], untrained_scores(r02.get("curves") or {}), r02["reference"]["random"])
    return (f"## {FOUND_HEADING}\n\n{random_words(r02['methods'], r02['reference']['random'])}\n"
            + "".join(f"\n{x}\n" for x in (floor, behaviour_found(r02)) if x))


def seeds_above_words(a: dict, b: dict, name: str = "", other: str = "") -> str:
    """On how many seeds ``a`` lies above ``b`` ({seed: value}) by the one per-seed rule (:func:`~.rules.seed_sides`):
    "on every seed (2 of 2)", "on 1 of the 2 seeds (0; seed 1 level, its own gain inside ±5 %)", "on no seed (of 2; seed 1
    below)", and "the seeds disagree (seed 0 above, seed 1 below)" as :func:`~.rules.sides_words` (review 9, B9-5).
    With ``name`` and ``other``, the clause: "r = 0 lies above r = 4 on …", "r = 4 against r = 16: the seeds …"."""
    common = [s for s in a if s in b]
    sides = seed_sides({"values": [a[s] for s in common]}, {"values": [b[s] for s in common]}) \
        or [1 if a[s] > b[s] else -1 for s in common]   # one seed: no margin to speak of
    up, down, level = ([s for s, side in zip(common, sides) if side == k] for k in (1, -1, 0))
    n, lead = len(common), f"{name} lies above {other} " if name else ""
    said = lambda ss, w: f"seed{'s' * (len(ss) > 1)} {', '.join(map(str, ss))} {w}" if ss else ""  # noqa: E731
    own = f"level, {'its own gain' if len(level) == 1 else 'their own gains'} inside ±{100 * EQUAL_MARGIN:g} %"   # B16-3
    rest = "; ".join(filter(None, [said(level, own), said(down, "below")]))
    if up and down:
        return (f"{name} against {other}: " if name else "") + "the seeds disagree (" + ", ".join(
            filter(None, [said(up, "above"), said(down, "below"), said(level, "level")])) + ")"
    if len(up) == n:
        return f"{lead}on every seed ({n} of {n})"
    head = f"{len(up)} of the {n} seeds ({', '.join(map(str, up))}" if up else f"no seed (of {n}"
    return f"{lead}on {head}" + (f"; {rest})" if rest else ")")


def behaviour_found(r02: dict) -> str:
    """Page 02's comparison of its two agents, which paper Fig. 6 (a) draws and Fig. 6 (b) takes as its premise, seed
    by seed (review 6, item 7): SAC against TD3 as the last checkpoints the page scores, as the checkpoints that
    collected the datasets, and as every seed's datasets, which the dataset-quality page takes up."""
    m, col, data = r02["methods"], r02.get("collecting"), r02.get("seed_datasets") or {}
    if not {"sac", "td3"} <= set(m):
        return ""
    seeds = ((r02.get("profile_sections") or {}).get("evaluation") or {}).get("train_seeds") \
        or list(range(len(m["sac"].get("values") or [])))
    per = lambda vals: dict(zip(map(str, seeds), vals or []))  # noqa: E731

    def line(what: str, sac: dict, td3: dict) -> str:
        vals = "; ".join(f"seed {s}: SAC {sac[s]:.3f}, TD3 {td3[s]:.3f}" for s in sac if s in td3)
        return f"{what}, {vals}: {seeds_above_words(sac, td3, 'SAC', 'TD3')}."

    if not all((last := {a: per(m[a].get("values")) for a in ("sac", "td3")}).values()):
        return ""   # a file without per-seed values: nothing to compare seed by seed
    out = [line("SAC against TD3, seed by seed (MB/J). The last checkpoints this page scores, on the evaluation "
                "episodes", last["sac"], last["td3"])]
    if col:
        how = "; ".join(f"{a.upper()} {collecting_how(col, a)}" for a in ("sac", "td3"))
        out.append(line(f"The checkpoints that collected the datasets ({how}), on the same episodes",
                        *(per(col[a]["values"]) for a in ("sac", "td3"))))
    sets = {a: {s: d["mean return (MB/J)"] for s, d in data.get(a, {}).items()} for a in ("sac", "td3")}
    if not (sets["sac"] and sets["td3"]):
        return " ".join(out)
    out.append(line("Every seed's datasets, the mean return of their episodes", sets["sac"], sets["td3"]))
    out.append(f"Each training seed's offline models train on that seed's datasets; "
               f"{doc_link('05_dataset_quality', 'the dataset-quality page')} asks what they learn from each.")
    if seeds_above_words(last["sac"], last["td3"]) != seeds_above_words(sets["sac"], sets["td3"]):
        other = col and any(x["steps"] != x["of_steps"] for a in col for x in col[a]["per_seed"])
        noisy = "deterministic" not in {d.get("collection mode") for d in (r02.get("datasets") or {}).values()}
        why = [w for w, on in (("by another checkpoint than the last", other),
                               ("with sampled (SAC) or noisy (TD3) actions", noisy)) if on]
        out.append("The agents' order does not carry over to their datasets on every seed" + (
            f": a dataset is flown {' and '.join(why)}, so an agent's score does not fix its data's." if why else "."))
    return " ".join(out)

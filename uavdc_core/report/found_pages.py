"""Each page's closing section, "What this page found" (:func:`page_found`): one sentence per claim
the claims page judges on it, then what the page's own results say beyond its claim rows
(:func:`page_remarks`); a page without claims ends with its own findings. The build appends it to
the executed page (:func:`~uavdc_core.report.book.write_page_verdicts`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # writes words from results; editing it retrains nothing (see cache.code_version)

__all__ = ["CLAIMS_PAGE", "FOUND_TAG", "FOUND_HEADING", "page_found", "page_remarks", "offline_found", "scheduler_found",
           "lora_found", "height_shapes", "behaviour_found", "seeds_above_words", "quality_found", "greedy_found", "rank_steps",
           "untrained_cause", "untrained_reference_words", "build_points", "learned_words"]

CLAIMS_PAGE = "09_claims"
"""The page that reads every other page's results: the build runs it last."""

FOUND_TAG = "found"
"""The tag of the closing cell that :func:`~.book.write_page_verdicts` appends to a page with claims."""
FOUND_HEADING = "What this page found"


def page_found(page: str, profile: str, r: dict | None, forest: list | None = None) -> str | None:
    """The closing section of ``page``: one sentence per claim the claims page (results ``r``)
    judges on it, its verdict and ours against the paper's figure (the forest plot's per-seed gain
    where the landing page's figure shows the claim); None for a page without claims. ``forest``:
    the figure's rows (:func:`~.forest.forest_rows`), read here when not given."""
    from .forest import claim_sentence, forest_rows
    from .pages import doc_link

    rows = [row for row in (r or {}).get("rows", []) if row["page"] == page and row["verdict"] != "measured"]
    if not rows:
        return _found_without_claims(page, profile, r)
    from ..profiles import load_profile
    from .pages import is_table_i

    gains: dict[str, list] = {}   # a claim may have several rows (LoRA: r = 16 and full fine-tuning)
    for f in (forest_rows(profile) if forest is None else forest):
        if f.has_interval:
            gains.setdefault(f.claim, []).append(f)
    # the paper's figures are Table I's: beside ours from another system they are what it claims, not a measurement of ours
    theirs = "" if is_table_i(load_profile(profile).system) else " (at its Table I; ours at this build's system)"
    lines = [f"## {FOUND_HEADING}", ""]
    for row in rows:
        fs = gains.get(row["claim"])
        against = claim_sentence(fs, theirs) if fs else f"ours: {row['ours']}; the paper: {row['paper']}"
        # a row names its page for the claims page ("page 01's instances"); on that page it is "this page's"
        against = against.replace(f"page {page[:2]}'s ", "this page's ")
        if page == "01_system_model":  # the Remark 1 row names its page by what it shows
            against = against.replace("the system model page's ", "this page's ")
        lines += [f"* **{row['claim']}** — {row['verdict']}: {against}.", ""]
    lines += [x for words in page_remarks(page, profile) if words for x in (words, "")]
    lines.append(f"Each verdict is decided as on {doc_link('09_claims', 'the claims page')}, where the notes say why.")
    return "\n".join(lines) + "\n"


def page_remarks(page: str, profile: str) -> list[str]:
    """What a page's closing section says beyond its claim rows, from the page's own results: page
    01's reference policies, ceilings and LP cost; where LLM-CRDT stands among all the methods of a
    sweep (and the height curves' shapes); the order of the whole DT family on page 05; which way
    page 08's means move with K and depth."""
    from .results import load_results

    res = load_results(page, profile)
    if page == "01_system_model" and res:
        from ..profiles import load_profile
        from .behaviour_page import untrained_scores
        from .system_model_page import found_words
        r02 = load_results("02_behaviour_policies", profile) or {}   # the agents before any update: page 02's curves
        return [found_words(res, load_profile(profile).system, untrained_scores(r02.get("curves") or {}))]
    if page.startswith("04_system_settings_"):  # beyond DT: where LLM-CRDT stands among all the methods
        from .study_pages import over_dt_words, rise_words, standing_words
        res = res or {"methods": {"llm_crdt": {}}}
        shape = page == "04_system_settings_height" and res["methods"]["llm_crdt"]  # the shape the claim reads
        return [standing_words(res), height_shapes(res) if shape else rise_words(res), over_dt_words(res)]
    if page == "05_dataset_quality":  # §8.1 states the premise and the shifts: here what the data differ in, and the order
        from .study_pages import order_words
        return [quality_found(res or {}, load_results("02_behaviour_policies", profile) or {}), order_words(res or {})]
    if page == "08_context_and_backbone" and res:
        from .backbone_pages import context_found
        return [context_found(res)]
    remark = {"03_offline_comparison": offline_found, "06_scheduler_comparison": scheduler_found,
              "07_lora_rank": lora_found}.get(page)
    return [remark(res)] if remark and res else []


def offline_found(res: dict) -> str:
    """Page 03's own measurements beyond its claim rows: Q-guided inference's effect, read as the claims
    page reads a paired difference (:func:`~.rules.effect_words`), and the offline methods that lie
    above their own seed's dataset on every seed."""
    from ..pipeline.experiments import LABELS
    from .pages import fmt_ci
    from .rules import effect_words

    m, out = res["methods"], []   # the critic's own effect is in its claim row above
    steer = greedy_found(res.get("critic_greedy"), res.get("pull_ratio"))
    if steer:
        out.append(steer)
    q = ((res.get("q_guided") or {}).get("minus_algorithm_3"))
    if q:
        out.append(f"Q-guided inference against Algorithm 3, paired {fmt_ci(q, 5)} MB/J, "
                   + effect_words(q, m["llm_crdt"]["mean"], "LLM-CRDT", "Q-guided inference") + ".")
    above = [k for k, v in (res.get("above_own_dataset") or {}).items()
             if len(v.get("values") or []) > 1 and min(v["values"]) > 0]
    if above:
        n = len(res["above_own_dataset"][above[0]]["values"])
        clear = [LABELS.get(k, k) for k in above if res["above_own_dataset"][k].get("low", 0.0) > 0]
        out.append(f"{', '.join(LABELS.get(k, k) for k in above)} {'lies' if len(above) == 1 else 'lie'} above "
                   f"{'its' if len(above) == 1 else 'their'} own seed's dataset on every seed ({n} of {n}), paired"
                   + (f"; the interval lies clear of zero for {', '.join(clear)}." if clear else
                      ", though no paired interval lies clear of zero."))
    floor = untrained_reference_words(m, res.get("curves") or {})
    return " ".join(out + ([floor] if floor else []))


def untrained_reference_words(methods: dict[str, dict], curves: dict[str, list[dict]]) -> str:
    """Every method of ``methods`` against the stronger untrained behaviour agent (step 0 of its learning
    curve, ``curves`` as page 03's results hold them; review 8, B-1): which lie above it by the means,
    and which lie below it on every seed by the one per-seed rule (:func:`~.rules.seed_sides`)."""
    from ..pipeline.experiments import LABELS
    from .behaviour_page import untrained_scores
    from .rules import and_list, seed_sides
    from .verdicts import EQUAL_MARGIN
    untrained = untrained_scores(curves)
    if not untrained:
        return ""
    top = max(untrained, key=lambda a: untrained[a]["mean"])
    u, name = untrained[top], f"the untrained {LABELS[top]} actor"
    above = [LABELS.get(k, k) for k, v in methods.items() if v["mean"] > u["mean"]]
    below = [LABELS.get(k, k) for k, v in methods.items() if (sides := seed_sides(v, u)) and all(x == -1 for x in sides)]
    n = len(u.get("values") or [])
    return (f"Against {name} (step 0 of its learning curve, {u['mean']:.3f} MB/J on the same evaluation episodes): by "
            f"the means {and_list(above) + (' lies' if len(above) == 1 else ' lie') if above else 'no method lies'} "
            f"above it; {and_list(below) if below else 'no method'} {'lies' if len(below) == 1 else 'lie'} below it "
            f"on every seed ({n} of {n}, each beyond ±{100 * EQUAL_MARGIN:g} %)"
            + (": trained at this budget, they fly worse than an actor no gradient has touched." if below
               else "."))


def quality_found(r05: dict, r02: dict) -> str:
    """Page 05's reading of its quality study, which §8.1 states (the premise, each variant's paired shift
    from SAC to TD3 data) and this does not repeat (review 6, item 13): what the two datasets differ in
    beyond their returns, every seed's (page 02's spread of their returns and their largest heading
    share), and which decided shifts go with that difference."""
    from ..pipeline.experiments import DT_FAMILY, LABELS
    from .behaviour_page import SECTOR
    from .pages import doc_link
    from .rules import paired_difference
    from .verdicts import paired_outcome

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
    moved = {}
    for m in DT_FAMILY if q.get("td3") and q.get("sac") else ():
        d = paired_difference(q["td3"][m], q["sac"][m])
        o = paired_outcome(d, q["sac"][m]["mean"]) if d else None
        if o in (1, -1):
            moved[LABELS[m]] = o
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
    """The plain cause of narrow TD3 data where page 02's results (``r02``) show one: every seed's TD3
    datasets flown by the untrained actor (step 0) plus Gaussian noise of the profile's ``td3_sigma``,
    not by a trained agent as the paper's (review 7, item 2); "" where some seed's collector was trained.
    That cause explains the data, not what DT learns from them, so where ``dt_td3`` (DT trained on the
    TD3 data) is given it is set against that collector on the same evaluation episodes (review 8, B-4)."""
    from .behaviour_page import UNTRAINED_COLLECTOR
    per = ((r02.get("collecting") or {}).get("td3") or {}).get("per_seed") or []
    if not per or any(x["steps"] != 0 for x in per):
        return ""
    noise = "Gaussian exploration noise"
    from ..profiles import PROFILE_NAMES
    if r02.get("profile") in PROFILE_NAMES:   # the noise the profile's agents collect with (page 02's Table 2.1)
        from ..learn.agents import BehaviourConfig
        from ..profiles import load_profile
        noise = f"Gaussian noise of σ = {load_profile(r02['profile']).section('behaviour', BehaviourConfig).td3_sigma:g}"
    words = (f"A plainer cause comes first for the data themselves: on every seed ({len(per)} of {len(per)}) the TD3 "
             f"data are flown by {UNTRAINED_COLLECTOR['td3']}, an actor no update has shaped plus {noise} (the "
             f"behaviour policies page), where the paper's come from a trained TD3 agent; such a collector is the "
             f"first cause to suspect for data {kind}, before anything a decision transformer learns from them.")
    from .behaviour_page import collector_match_words
    return " ".join(filter(None, [words, collector_match_words(dt_td3, r02["collecting"]["td3"])]))


def greedy_found(g: dict | None, pull: float | None) -> str:
    """Page 03's answer to why the critic does not steer (review 6, item 6), from its own results: the
    critic-greedy probe's decided spreads (a paired interval clear of zero; uniform candidates ignore
    the base, so they are read once, against the first base, as the page's table reads them) and the
    share of eq. (25)'s MSE term's force that its critic term has late in training (``pull``)."""
    import math

    from .critic_trust_page import spread_words
    from .offline_comparison import GREEDY_BASE_WORDS
    from .pages import fmt_ci

    parts = []
    if g and g.get("minus_base"):
        first = next(iter(g["minus_base"]))
        decided, open_ = [], 0
        for base, per in g["minus_base"].items():
            for sp in g["spreads"][1:]:
                d = per.get(sp)
                if d is None or (sp == "uniform" and base != first):
                    continue
                ci = d.get("ci95")
                if ci is not None and math.isfinite(ci) and (d["low"] > 0 or d["high"] < 0):
                    n, vals = len(d["values"]), d["values"]
                    every = all(v < 0 for v in vals) if d["high"] < 0 else all(v > 0 for v in vals)
                    side = "below" if d["high"] < 0 else "above"
                    among = (f"uniform in the box, their choice lies {side} "
                             f"{GREEDY_BASE_WORDS[base].removeprefix('around ')}" if sp == "uniform" else
                             f"{spread_words(sp)} {GREEDY_BASE_WORDS[base]}, their choice lies {side} that action")
                    decided.append(f"among candidates {among}, {fmt_ci(d, sign=True)} MB/J"
                                   + (f" ({side} on every seed, {n} of {n})" if every else ""))
                else:
                    open_ += 1
        if decided:
            parts.append("Why the critic does not steer, by the critic-greedy probe (the critics fly the UAV themselves "
                         "on validation episodes; paired over training seeds): " + "; ".join(decided)
                         + (f"; at the {open_} other spreads and bases the paired interval contains zero, so their "
                            "ranking there is shown neither to hold nor to fail" if open_ else "") + ".")
        else:
            parts.append("The critic-greedy probe decides no spread: at every one its paired interval contains zero.")
    if pull is not None and math.isfinite(pull):
        parts.append(f"Over the last tenth of training eq. (25)'s critic term pulls the DT's actions with "
                     f"{100 * pull:.3g} % of the force of its MSE term (the critics' section above).")
    return " ".join(parts)


def scheduler_found(res: dict) -> str:
    """Page 06's own explanation of its small gains: along LLM-CRDT's flights no slot has more covered
    devices with data than RBs, so the schedulers rarely have a choice."""
    own, rb = res.get("rb_contention_llm_crdt"), res.get("rb_contention")
    if not own or not rb:
        return ""
    few = own["max_covered"] <= rb["n_rbs"]
    return (f"Why the gains are small here: along LLM-CRDT's flights a slot covers at most {own['max_covered']} devices "
            f"that still hold data, against M = {rb['n_rbs']} RBs, and more than M compete in "
            f"{100 * own['share_contended']:.1f} % of its slots"
            + (": every covered device gets an RB whichever scheduler runs, which leaves Algorithm 1 only the choice "
               "of which RB." if few else "."))


def lora_found(res: dict) -> str:
    """Page 07's own findings beyond its claim row: which setting is highest by the means, and the one
    count of the paper's Table II that ours cannot reproduce (its full-fine-tuning row)."""
    from . import paper
    from .backbone_pages import rank_words

    e, counts, theirs = res.get("efficiency") or {}, res.get("gpt2_counts") or {}, paper.TABLE_II
    out = []
    if e:
        best = max(e, key=lambda k: e[k]["mean"])
        out.append(f"By the means over training seeds, {rank_words(best)} is the highest of this page's settings "
                   f"({e[best]['mean']:.3f} MB/J).")
        out.append(rank_steps(e, res.get("trained_counts") or {}))
    if "full" in counts and "0" in counts:
        added = theirs["full"][1] - theirs[0][1]
        out.append(f"On GPT-2 our LoRA increments {'equal' if res.get('gpt2_increments_match_paper') else 'differ from'} "
                   f"the paper's Table II; its full-fine-tuning row counts {theirs['full'][1]:,} parameters, "
                   f"{added:,} more than its own r = 0 row, where full fine-tuning adds none (ours: "
                   f"{counts['full']['total']:,} at both).")
    return " ".join(out)


def rank_steps(e: dict[str, dict], counts: dict[str, dict]) -> str:
    """Page 07's settings in the order of their means, each step read seed by seed (review 6, item 6: the
    claim row judges the best point; the steps between the others went unsaid), and what each trains."""
    from .backbone_pages import rank_words

    order = sorted(e, key=lambda k: -e[k]["mean"])
    per = {k: dict(enumerate(e[k].get("values") or [])) for k in order}
    steps = [f"{rank_words(a)} lies above {rank_words(b)} {seeds_above_words(per[a], per[b])}" for a, b in zip(order, order[1:])
             if len(per[a]) > 1 and len(per[a]) == len(per[b])]
    trains = [f"{rank_words(k)}: {counts[k]['trainable']:,}" for k in order if k in counts]
    return (("Each step down that order, paired by seed: " + "; ".join(steps) + "." if steps else "")
            + (f" The parameters each setting trains: {', '.join(trains)}." if trains else "")).strip()


def height_shapes(res: dict) -> str:
    """The height curves' shapes, LLM-CRDT's and the planner's, by their means (paper Fig. 5 (d) claims a peak)."""
    from .rules import point_words, shape_words, signed
    from .verdicts import EQUAL_MARGIN, overlap
    h, planner = res["methods"]["llm_crdt"], {v: p["planner"] for v, p in (res.get("reference") or {}).items()}
    vals = sorted(h, key=float)
    words = [shape_words(vals, [h[v]["mean"] for v in vals], "LLM-CRDT")]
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
    return ("By the means alone, " + "; ".join(words) + " (the verdict above judges LLM-CRDT's curve on its "
            "intervals, and only where its models are at plateau; the planner's is not judged).")


def _audit_words(rows: list[dict]) -> str:
    """The claims page's own finding about the paper: which of its efficiencies lie above the expected
    ceiling of its own Table I system by more than its per-episode spread (the audit rows give each)."""
    from .audit import SINGLE_EPISODE
    from .verdicts import CEILING_PREFIX
    above = [row["claim"].removeprefix(CEILING_PREFIX) for row in rows if row.get("above_ceiling") == SINGLE_EPISODE]
    if not above:
        return ""
    return (f"**The page's audit of the paper itself.** {len(above)} of the efficiencies the paper reports "
            f"{'lies' if len(above) == 1 else 'lie'} above the expected efficiency ceiling of its own Table I system by "
            f"more than its per-episode spread: {'; '.join(above)}. The audit rows above set each against the ceiling.")


def build_points(profile: str) -> list[tuple[str, str, dict[str, dict]]]:
    """Every distinct point at which the DT family trained, across pages 03-05: (its name, the behaviour
    agent whose data it trained on, {method: summary}). A point two pages share (the main comparison's,
    on every sweep) is the same models, so it counts once, under the first page's name."""
    from .results import load_results
    from .rules import point_words
    out, seen = [], set()

    def add(name: str, data: str, methods: dict[str, dict]) -> None:
        key = tuple(tuple(round(x, 12) for x in (methods.get(m) or {}).get("values") or []) for m in ("dt", "llm_dt"))
        if {"dt", "llm_dt"} <= set(methods) and key not in seen:
            seen.add(key)
            out.append((name, data, methods))
    add("the main comparison's point", "sac", (load_results("03_offline_comparison", profile) or {}).get("methods") or {})
    for sweep in ("n_devices", "d_max", "omega_max", "height"):
        res = load_results(f"04_system_settings_{sweep}", profile) or {}
        for v in (res.get("methods") or {}).get("dt") or {}:
            add(point_words(sweep, v), "sac", {m: per[v] for m, per in res["methods"].items() if v in per})
    r05 = load_results("05_dataset_quality", profile) or {}
    for data, methods in (r05.get("quality") or {}).items():
        add(f"the {data.upper()} data", data, methods)
    for share, methods in (r05.get("quantity") or {}).items():
        add(f"the {100 * float(share):g} % share", "sac", methods)
    return out


def learned_words(profile: str) -> str:
    """The claims page's closing findings across the pages (review 8, B-13), each computed from the
    results: LLM-DT against DT seed by seed at every SAC-data point and on the TD3 data, where the
    critic's paired effect lies within the margin, the untrained reference, and the quality premise."""
    from .results import load_results
    from .rules import and_list, paired_difference, seed_sides, sides_words
    from .verdicts import EQUAL_MARGIN, WITHIN, WORD, paired_outcome
    pts, m = build_points(profile), f"±{100 * EQUAL_MARGIN:g} %"
    out = []
    sac = [s for _, data, ms in pts if data == "sac" for s in seed_sides(ms["llm_dt"], ms["dt"])]
    if sac:
        n = sum(data == "sac" for _, data, _ in pts)
        head = (f"LLM-DT lies above DT on every seed at every point trained on SAC data ({len(sac)} of {len(sac)} "
                f"point-seed pairs, at {n} distinct points)" if set(sac) == {1} else
                f"LLM-DT against DT at the {n} distinct points trained on SAC data, per (point, seed) pair: above "
                f"{sac.count(1)}, level {sac.count(0)}, below {sac.count(-1)} (of {len(sac)})")
        td3 = [sides_words(ms["llm_dt"], ms["dt"]) for _, data, ms in pts if data == "td3"]
        out.append(head + (f"; on the TD3 data {td3[0]}" if td3 and td3[0] else "") + ".")
    both = [(name, paired_difference(ms["llm_crdt"], ms["llm_dt"]), ms["llm_dt"]["mean"]) for name, _, ms in pts
            if "llm_crdt" in ms]
    both = [(name, paired_outcome(d, ref)) for name, d, ref in both if d]
    if both:
        within = [name for name, o in both if o == WITHIN]
        rest = {WORD[o]: [name for name, x in both if x == o] for _, o in both if o != WITHIN}
        out.append(f"LLM-CRDT − LLM-DT, paired by seed, lies within {m} of LLM-DT's mean at {len(within)} of the "
                   f"{len(both)} distinct points that train both" + "".join(f"; {w} at {and_list(names)}"
                                                                              for w, names in rest.items()) + ".")
    r03 = load_results("03_offline_comparison", profile) or {}
    floor = untrained_reference_words(r03.get("methods") or {}, r03.get("curves") or {})
    out += [f"On the main comparison's point: {floor[0].lower()}{floor[1:]}"] if floor else []
    from .behaviour_page import quality_premise_words
    out.append(quality_premise_words(load_results("02_behaviour_policies", profile) or {}))
    return ("**What the build found across the pages.** " + " ".join(filter(None, out))) if any(out) else ""


def _found_without_claims(page: str, profile: str, r: dict | None) -> str | None:
    """The closing section of a page that no claim is judged on, from its own results: page 02's
    behaviour agents against the random policy and its datasets' returns; the claims page's tally."""
    from .results import load_results

    if page == CLAIMS_PAGE and r:
        from .verdicts import HELD, INCONCLUSIVE, NO_EFFECT, NOT_HELD
        judged = [row for row in r["rows"] if row["verdict"] != "measured"]
        tally = ", ".join(f"{sum(row['verdict'] == v for row in judged)} {v}"
                          for v in dict.fromkeys(row["verdict"] for row in judged))
        named = [f"{v}: " + "; ".join(row["claim"] for row in judged if row["verdict"] == v)
                 for v in (HELD, NO_EFFECT, NOT_HELD, INCONCLUSIVE)
                 if any(row["verdict"] == v for row in judged)]
        body = f"Of the {len(judged)} claims of the paper on this page, {tally} (profile **{profile}**)."
        audit = _audit_words(r["rows"])   # the page's own audit of the paper's numbers against its ceiling
        learned = learned_words(profile)
        return (f"## {FOUND_HEADING}\n\n{body}\n\n" + "".join(f"* {n}.\n" for n in named)
                + "".join(f"\n{x}\n" for x in (learned, audit) if x))
    r02 = load_results(page, profile) if page == "02_behaviour_policies" else None
    if not r02:
        return None
    from .behaviour_page import random_words, untrained_scores, untrained_words
    more = behaviour_found(r02)
    floor = untrained_words(r02["methods"], untrained_scores(r02.get("curves") or {}), r02["reference"]["random"])
    return (f"## {FOUND_HEADING}\n\n{random_words(r02['methods'], r02['reference']['random'])}\n"
            + "".join(f"\n{x}\n" for x in (floor, more) if x))


def seeds_above_words(a: dict, b: dict) -> str:
    """On how many seeds ``a`` lies above ``b`` ({seed: value}, the same seeds), by the one per-seed rule
    (:func:`~.rules.seed_sides`: a seed within ±5 % is level, for neither side): "on every seed (2 of 2)",
    "on 1 of the 2 seeds (0; seed 1 level, within ±5 %)", "on no seed (of 2)"."""
    from .rules import seed_sides
    from .verdicts import EQUAL_MARGIN
    common = [s for s in a if s in b]
    sides = seed_sides({"values": [a[s] for s in common]}, {"values": [b[s] for s in common]}) \
        or [1 if a[s] > b[s] else -1 for s in common]   # one seed: no margin to speak of
    up = [s for s, side in zip(common, sides) if side == 1]
    level = [s for s, side in zip(common, sides) if side == 0]
    n = len(common)
    lv = (f"seed{'s' * (len(level) > 1)} {', '.join(map(str, level))} level, within ±{100 * EQUAL_MARGIN:g} %"
          if level else "")
    if len(up) == n:
        return f"on every seed ({n} of {n})"
    if not up:
        return f"on no seed (of {n}{'; ' + lv if lv else ''})"
    return f"on {len(up)} of the {n} seeds ({', '.join(map(str, up))}{'; ' + lv if lv else ''})"


def behaviour_found(r02: dict) -> str:
    """Page 02's comparison of its two agents, the one paper Fig. 6 (a) draws and Fig. 6 (b) takes as its
    premise, seed by seed (review 6, item 7): SAC against TD3 as the last checkpoints the page scores, as
    the checkpoints that collected the datasets, and as every seed's datasets; the dataset-quality page
    takes the datasets up."""
    from .behaviour_page import collecting_how
    from .pages import doc_link

    m, col, data = r02["methods"], r02.get("collecting"), r02.get("seed_datasets") or {}
    if not {"sac", "td3"} <= set(m):
        return ""
    seeds = ((r02.get("profile_sections") or {}).get("evaluation") or {}).get("train_seeds") \
        or list(range(len(m["sac"].get("values") or [])))
    per = lambda vals: dict(zip(map(str, seeds), vals or []))  # noqa: E731

    def line(what: str, sac: dict, td3: dict) -> str:
        vals = "; ".join(f"seed {s}: SAC {sac[s]:.3f}, TD3 {td3[s]:.3f}" for s in sac if s in td3)
        return f"{what}, {vals}: SAC above {seeds_above_words(sac, td3)}."

    last = {a: per(m[a].get("values")) for a in ("sac", "td3")}
    if not (last["sac"] and last["td3"]):   # a file without per-seed values: nothing to compare seed by seed
        return ""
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
        out.append("The agents' order does not carry over to their datasets on every seed"
                   + (f": a dataset is flown {' and '.join(why)}, so an agent's score does not fix its data's." if why
                      else "."))
    return " ".join(out)

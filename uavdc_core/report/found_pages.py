"""Each page's closing section, "What this page found" (:func:`page_found`): one sentence per claim
the claims page judges on it, then what the page's own results say beyond its claim rows
(:func:`page_remarks`); a page without claims ends with its own findings. The build appends it to
the executed page (:func:`~uavdc_core.report.book.write_page_verdicts`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # writes words from results; editing it retrains nothing (see cache.code_version)

__all__ = ["CLAIMS_PAGE", "FOUND_TAG", "FOUND_HEADING", "page_found", "page_remarks", "offline_found", "scheduler_found",
           "lora_found", "height_shapes"]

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
    from .forest import forest_rows, gain_words
    from .pages import doc_link

    rows = [row for row in (r or {}).get("rows", []) if row["page"] == page and row["verdict"] != "measured"]
    if not rows:
        return _found_without_claims(page, profile, r)
    from ..profiles import load_profile
    from .pages import is_table_i

    gains = {f.claim: f for f in (forest_rows(profile) if forest is None else forest) if f.has_interval}
    # the paper's figures are Table I's: beside ours from another system they are what it claims, not a measurement of ours
    theirs = "" if is_table_i(load_profile(profile).system) else " (at its Table I; ours at this build's system)"
    lines = [f"## {FOUND_HEADING}", ""]
    for row in rows:
        f = gains.get(row["claim"])
        against = (f"our paired gain ({f.where}) is {gain_words(f.ours)}, against the paper's {f.paper:g} %{theirs}"
                   if f else f"ours: {row['ours']}; the paper: {row['paper']}")
        # a row names its page for the claims page ("page 01's instances"); on that page it is "this page's"
        against = against.replace(f"page {page[:2]}'s ", "this page's ")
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
        from .system_model_page import found_words
        return [found_words(res, load_profile(profile).system)]
    if page.startswith("04_system_settings_"):  # beyond DT: where LLM-CRDT stands among all the methods
        from .study_pages import standing_words
        res = res or {"methods": {"llm_crdt": {}}}
        shape = page == "04_system_settings_height" and res["methods"]["llm_crdt"]  # the shape the claim reads
        return [standing_words(res), height_shapes(res) if shape else ""]
    if page == "05_dataset_quality":  # the premise, each variant across the datasets, the order among all three
        from .study_pages import order_words, premise_words, shift_words
        returns = (res or {}).get("dataset_returns")
        return [premise_words(returns) if returns else "",
                shift_words(res["quality"], returns) if res and res.get("quality") else "", order_words(res or {})]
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
    return " ".join(out)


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
    if "full" in counts and "0" in counts:
        added = theirs["full"][1] - theirs[0][1]
        out.append(f"On GPT-2 our LoRA increments {'equal' if res.get('gpt2_increments_match_paper') else 'differ from'} "
                   f"the paper's Table II; its full-fine-tuning row counts {theirs['full'][1]:,} parameters, "
                   f"{added:,} more than its own r = 0 row, where full fine-tuning adds none (ours: "
                   f"{counts['full']['total']:,} at both).")
    return " ".join(out)


def height_shapes(res: dict) -> str:
    """The height curves' shapes, LLM-CRDT's and the planner's, by their means (paper Fig. 5 (d) claims a peak)."""
    from .rules import shape_words
    from .verdicts import overlap
    h, planner = res["methods"]["llm_crdt"], {v: p["planner"] for v, p in (res.get("reference") or {}).items()}
    vals = sorted(h, key=float)
    words = [shape_words(vals, [h[v]["mean"] for v in vals], "LLM-CRDT")]
    if all(v in planner for v in vals):
        words.append(shape_words(vals, [planner[v]["mean"] for v in vals], "the planner"))
        peak = max(vals, key=lambda v: planner[v]["mean"])
        if peak not in (vals[0], vals[-1]) and all(overlap(planner[peak], planner[v]) for v in (vals[0], vals[-1])):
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
        return f"## {FOUND_HEADING}\n\n{body}\n\n" + "".join(f"* {n}.\n" for n in named) + (f"\n{audit}\n" if audit else "")
    r02 = load_results(page, profile) if page == "02_behaviour_policies" else None
    if not r02:
        return None
    from .behaviour_page import random_words
    data = "; ".join(f"the seed-0 {name} agent's dataset, whose episodes return {d['mean return (MB/J)']:.3f} MB/J on "
                     "average" for name, d in (r02.get("datasets") or {}).items())
    return (f"## {FOUND_HEADING}\n\n{random_words(r02['methods'], r02['reference']['random'])}"
            + (f" Offline learning starts from data like these: {data} (each training seed trains on its own "
               "seed's dataset).\n" if data else "\n"))



"""Review 9's findings on page 03 and the landing page: the critic-greedy probe read seed by seed (B9-4),
Table 3.5's segments drawn with replacement (B9-8) and the cross-page synthesis on the landing page (B9-10)."""
from types import SimpleNamespace

from uavdc_core.report import offline_comparison
from uavdc_core.sim.evaluation import mean_ci

SPREADS = ["0.0", "0.05", "0.1", "0.3", "uniform"]
RECORDS = {"llm_crdt": [{"log": {"step": list(range(20)), "grad/q_term": [0.02] * 20, "grad/dt": [1.0] * 20}}]}


def _greedy(per_seed: dict[int, dict[str, dict[str, float]]]) -> dict:
    """A critic-greedy summary of pipeline.critic.greedy_summary's shape from each seed's returns."""
    minus = {b: {sp: mean_ci([v[b][sp] - v[b][SPREADS[0]] for v in per_seed.values()]) for sp in SPREADS[1:]}
             for b in ("behaviour", "dt")}
    return {"per_seed": per_seed, "spreads": SPREADS, "minus_base": minus, "episodes": 20, "candidates": 64}


# page 03's recorded probe (review 9, B9-4), rounded: near the data no seed above, one below at every spread
SEED_0 = {"behaviour": dict(zip(SPREADS, [0.3209, 0.3277, 0.3292, 0.2628, 0.1129])),
          "dt": dict(zip(SPREADS, [0.1375, 0.2089, 0.2774, 0.3213, 0.1129]))}
SEED_1 = {"behaviour": dict(zip(SPREADS, [0.3128, 0.2598, 0.2809, 0.3040, 0.0994])),
          "dt": dict(zip(SPREADS, [0.3504, 0.3450, 0.3354, 0.2673, 0.0994]))}


def test_the_critic_greedy_text_reads_each_spread_seed_by_seed():
    text = offline_comparison.greedy_text(SimpleNamespace(records=RECORDS, greedy=_greedy({0: SEED_0, 1: SEED_1}))).markdown
    # the intervals stay, and beside them each spread's seeds by the ±5 % rule
    assert "σ = 0.05 undecided" in text
    assert "σ = 0.05 +2.1 %, −16.9 %: below on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +2.1 %)" in text
    assert "σ = 0.3 +133.7 %, −23.7 %: the seeds disagree" in text
    assert "uniform in the box −64.8 %, −68.2 %: below on every seed (2 of 2)" in text
    # uniform draws ignore the base: read once, against the SAC agent, as the table flies them
    assert text.count("uniform in the box −") == 1
    assert ("near the data (Gaussian candidates around the SAC agent's action) the critics' choice lies above the "
            "data's action on no seed at any spread and below it on 1 of 2 seeds at every spread: no seed shows "
            "their ranking improving on the data there") in text
    assert "they lift seed 0 (its base at 0.138 MB/J) by +51.9 % to +133.7 % over σ = 0.05–0.3" in text
    assert "lift seed 0 (its base at 0.138 MB/J) by +51.9 % to +133.7 % over σ = 0.05–0.3 and lower seed 1" in text
    assert "lift seed 1" not in text   # seed 1 lies level or below around its DT: not lifted, but lowered (B19-6)


def test_the_seeds_sentence_follows_the_seeds():
    # seed 1's critics now lift the data's action by 10 % at every spread; seed 0 lies below only at σ = 0.3
    lifted = {b: {sp: per["0.0"] * (1.0 if sp == "0.0" else 1.1) for sp in per} for b, per in SEED_1.items()}
    text = offline_comparison.greedy_text(SimpleNamespace(records=RECORDS, greedy=_greedy({0: SEED_0, 1: lifted}))).markdown
    assert "above the data's action on 1 of 2 seeds at every spread" in text and "no seed shows" not in text
    assert "below it on 0, 0 and 1 of 2 seeds at σ = 0.05, σ = 0.1 and σ = 0.3 respectively" in text
    assert "seed 1 (its base at 0.350 MB/J) by +10.0 % over σ = 0.05–0.3" in text  # one gain: said once
    # one seed's results alone: no per-seed reading, as every other paired comparison of the book
    one = offline_comparison.greedy_text(SimpleNamespace(records=RECORDS, greedy=_greedy({0: SEED_0}))).markdown
    assert "Per seed" not in one and "By the seeds" not in one


def test_table_3_5_says_its_segments_are_drawn_with_replacement_from_the_slots():
    from uavdc_core.pipeline.critic import HELD_OUT_EPISODES
    from uavdc_core.profiles import load_profile
    prof = load_profile("smoke")
    keys = ("q_over_return_half", "q_over_return_full", "q_over_return", "correlation", "pull", "pull_positive_share",
            "td_loss_half", "td_loss_full")
    ev = {s: {**dict.fromkeys(keys, 0.5), "segments": 2000} for s in (0, 1)}
    caption = offline_comparison.critic_table(SimpleNamespace(evidence=ev, profile=prof,
                                                              critic_check={"status": "ok"})).caption
    slots = HELD_OUT_EPISODES * prof.system.horizon
    assert (f"2000 segments drawn with replacement by Algorithm 2's sampler, each scored at its last step, from at "
            f"most {slots} distinct slots: {HELD_OUT_EPISODES} episodes × {prof.system.horizon} slots") in caption


def test_the_landing_page_carries_the_claims_pages_findings_across_the_pages(monkeypatch, tmp_path):
    from uavdc_core.report import book, found_pages
    r = {"counts": {"held": 1}, "profile": "smoke", "rows": []}
    monkeypatch.setattr(found_pages, "learned_words", lambda profile: f"**What the build found across the pages.** at {profile}")
    lines = book._verdicts_admonition(r, "smoke", tmp_path)
    assert "**What the build found across the pages.** at smoke" in lines
    monkeypatch.setattr(found_pages, "learned_words", lambda profile: "")
    assert not any("across the pages" in x for x in book._verdicts_admonition(r, "smoke", tmp_path))

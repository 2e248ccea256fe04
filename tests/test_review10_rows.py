"""Review 10's findings on the claims rows (B10-2 row part, B10-3, B10-6), each on a small record built to
break the rule it checks."""
from __future__ import annotations

from uavdc_core.report import claim_words

from claim_records import QUALITY, SECTIONS, claim_rows, main_page, seeds
from test_claims import scheduler_table
from test_review7_claims import _sweep

SCHEDULER = "The optimal scheduler beats the baselines (by up to 55 %)"
DEVICES = "LLM-CRDT over DT across device counts"
ABSTRACT = "LLM-CRDT up to 36.7 % more efficient than DT (the abstract)"


# -- B10-3: the quality row gives each comparison its outcome word and its seeds ----------------------------------
def test_the_quality_row_reads_each_comparison_by_its_outcome_and_its_seeds(tmp_path, monkeypatch):
    # LLM-CRDT(TD3) against itself on SAC: +44.0 %, −48.6 % (the seeds disagree); against DT(SAC): above on both
    sac = {"llm_crdt": seeds(0.141, 0.358), "llm_dt": seeds(0.141, 0.358), "dt": seeds(0.106, 0.079)}
    page = {"profile_sections": SECTIONS, "quality": {"sac": sac, "td3": {**sac, "llm_crdt": seeds(0.203, 0.184)}},
            "quantity": {"1.0": sac}, "fractions": [1.0],
            "budget_check": {m: {"at_plateau": True} for m in sac}}
    ours = claim_rows(tmp_path, monkeypatch, {"05_dataset_quality": page})[QUALITY].ours
    assert "LLM-CRDT(TD3) − LLM-CRDT(SAC) paired −0.056 ± 1.4" in ours
    assert ": undecided; per seed +0.062 (+44.0 %), −0.174 (−48.6 %): the seeds disagree, equal within ±5 % on no " \
           "seed (of 2); LLM-CRDT(TD3) − LLM-DT(SAC)" in ours
    # the one decided comparison has its word
    assert "LLM-CRDT(TD3) − DT(SAC) paired +0.101 ± 0.0" in ours
    assert "MB/J: above; per seed +0.097 (+91.5 %), +0.105 (+132.9 %): above on every seed (2 of 2)" in ours


def test_an_equality_says_on_how_many_seeds_it_is_level():
    assert claim_words.level_seeds_words(seeds(1.0, 2.0), seeds(1.01, 2.5)) == ", equal within ±5 % on 1 seed (of 2)"
    assert claim_words.level_seeds_words(seeds(1.0, 2.0), seeds(1.01, 2.01)) == ", equal within ±5 % on every seed (of 2)"
    assert claim_words.level_seeds_words(seeds(1.0), seeds(1.0)) == ""


_NO_SWEEP = {"results": {}, "gain_pct": {}}


# -- B10-3: the scheduler row gives each baseline its outcome word and its seeds, as page 06 reads them -----------
def test_the_scheduler_row_reads_each_baseline_by_its_outcome_and_its_seeds(tmp_path, monkeypatch):
    page = scheduler_table([1.0595, 1.0112], [1.0, 1.0], ("random", "gain_aware")) | _NO_SWEEP  # +5.95, +1.12 %
    ours = claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main_page(),
                                              "06_scheduler_comparison": page})[SCHEDULER].ours
    # two baselines with the same gains are named together, said once (review 18, B18-9)
    assert "Algorithm 1's paired gain: +3.5 % (−27.2 to +34.2 %) over each of random and channel-gain-aware: undecided, per seed " \
           "+5.95 %, +1.12 %: above on 1 of 2 seeds (one seed level, its own gain inside ±5 %: +1.12 %)" in ours
    assert "the two identical here" not in ours   # page 06's reason is the twins', not random's
    # a baseline level on every seed is said so
    page = scheduler_table([1.0112, 0.9893], [1.0, 1.0], ("random",)) | _NO_SWEEP
    ours = claim_rows(tmp_path / "b", monkeypatch, {"03_offline_comparison": main_page(),
                                                    "06_scheduler_comparison": page})[SCHEDULER].ours
    assert "over random: undecided, per seed +1.12 %, −1.07 %: level on every seed (each seed's own gain inside ±5 %)" in ours


# -- B10-6: a seed within 5 points of the paper's number is level with it, as every per-seed count --------------
def test_a_seed_within_five_points_of_the_papers_number_is_level_with_it():
    one = {"10": seeds(1.0, 1.0), "20": seeds(1.0, 1.0)}
    devices = {"10": seeds(2.925, 3.377), "20": seeds(1.332, 4.548)}      # +192.5, +237.7, +33.2, +354.8 %
    assert claim_words.paper_pairs_words(devices, one, 29.5, "n_devices", [0, 1]) == \
        "; over the whole sweep, each seed's own gain lies above the paper's 29.5 % at 3 of 4 (point, seed) pairs " \
        "(seed 0 at N = 20: +33.2 %, level: within ±5 points of it)"
    level = {"10": seeds(1.31, 1.27), "20": seeds(1.33, 1.30)}
    assert claim_words.paper_pairs_words(level, one, 29.5, "n_devices") == \
        "; over the whole sweep, every seed's own gain lies level with the paper's 29.5 % (within ±5 points of it) at " \
        "every point (4 of 4 (point, seed) pairs)"
    g = {"mean": 194.0, "ci95": 300.0, "low": -100.0, "high": 494.0}
    assert claim_words.paper_seeds_words(seeds(1.332, 4.548), seeds(1.0, 1.0), 36.7, g) == \
        "; each seed's own gain lies above the paper's 36.7 % on 1 of 2 seeds (seed 0: +33.2 %, level: within ±5 " \
        "points of it)"
    assert claim_words.paper_seeds_words(seeds(0.441, 1.622), seeds(1.0, 1.0), 36.7, g) == \
        "; the seeds' own gains lie on both sides of the paper's 36.7 %"
    assert claim_words.paper_side([33.2, 354.8], 36.7) == "on both sides of"
    assert claim_words.paper_side([42.0, 354.8], 36.7) == "above"


def test_the_device_and_abstract_rows_count_a_seed_near_the_papers_number_as_level(tmp_path, monkeypatch):
    crdt = [seeds(2.925, 3.377), seeds(1.332, 4.548)]
    dt = [seeds(1.0, 1.0), seeds(1.0, 1.0)]
    rows = claim_rows(tmp_path, monkeypatch, {
        "04_system_settings_n_devices": _sweep(crdt, crdt, dt, dt) | {"seeds": [0, 1]},
        "04_system_settings_omega_max": _sweep([seeds(1.5, 1.6), crdt[1]], [seeds(1.5, 1.6), crdt[1]], dt, dt,
                                               ("0.8", "1.0")) | {"seeds": [0, 1]}})
    assert "every seed's own gain lies above the paper's 29.5 %" not in rows[DEVICES].ours
    assert "at 3 of 4 (point, seed) pairs (seed 0 at N = 20: +33.2 %, level: within ±5 points of it)" \
        in rows[DEVICES].ours
    assert "; each seed's own gain lies above the paper's 36.7 % on 1 of 2 seeds (seed 0: +33.2 %, level: within ±5 " \
           "points of it)" in rows[ABSTRACT].ours
    assert "both sides of the paper's 36.7 %" not in rows[ABSTRACT].ours


# -- B10-2: an undecided critic interval gives its seeds ----------------------------------------------------------
def test_an_undecided_critic_interval_gives_its_seeds():
    # ω_max = 0.8 rad: −4.2 %, −0.0 %: the interval is wide, but both seeds lie within ±5 %
    methods = {"llm_crdt": {"0.8": seeds(0.1149, 0.3583), "1.0": seeds(0.1408, 0.3583)},
               "llm_dt": {"0.8": seeds(0.1200, 0.35834), "1.0": seeds(0.1408, 0.3583)},
               "dt": {"0.8": seeds(0.05, 0.06), "1.0": seeds(0.05, 0.06)}}
    words = claim_words.critic_share_words(methods, "omega_max")
    assert words.startswith("LLM-CRDT − LLM-DT at ω_max = 0.8 rad paired −0.003 ± 0.0")   # review 14, B14-4
    assert "MB/J: undecided, per seed −4.2 %, −0.0 %: level on every seed (each seed's own gain inside ±5 %); LLM-CRDT − LLM-DT at " \
           "ω_max = 1.0 rad paired +0.000 ± 0.000 MB/J: within ±5 %, per seed 0.0 %, 0.0 %: level on every seed" in words

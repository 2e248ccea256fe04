"""Review 9's findings on the claims rows (B9-6, B9-7), each on a small record built to break the rule
it checks."""
from __future__ import annotations

from uavdc_core.report import claim_words

from claim_records import claim_rows, seeds
from test_review7_claims import _sweep

CONTEXT = "Longer contexts help, saturating near K = 20"
HEIGHT = "LLM-CRDT over DT across heights"
AZIMUTH = "LLM-CRDT over the benchmarks across azimuth angles"


# -- B9-6: the context-length row gives each depth's outcome and per-seed reading ----------------------------
def test_the_context_row_reads_each_depth_by_its_outcome_and_its_seeds(tmp_path, monkeypatch):
    # 1 layer: −4.7 % (level), +92.8 %; 2 layers: −9.5 %, +47.2 %; the means rise at both depths
    grid = ((1, 3, [0.1477, 0.1858]), (1, 5, [0.1408, 0.3583]), (2, 3, [0.2340, 0.2274]), (2, 5, [0.2117, 0.3347]))
    page = {"context_lens": [3, 5], "layers": [1, 2], "backbones": {}, "used": [], "efficiency": {},
            "smollm2": [{"layers": n, "context_len": k, **seeds(*v)} for n, k, v in grid],
            "profile_sections": {"system": {}, "studies": {"overrides": {"dt.steps": 5}}}}
    ours = claim_rows(tmp_path, monkeypatch, {"08_context_and_backbone": page})[CONTEXT].ours
    assert "mean over depths" not in ours
    assert ours.startswith("at each depth, the means by K and K = 5 − K = 3: 1 layer: K = 3 0.167 ± 0.242 → K = 5 "
                           "0.250 ± 1.382 MB/J, ")   # each mean with its interval (review 14, B14-5)
    assert "K = 5 0.250 ± 1.382 MB/J, K = 5 − K = 3 paired +0.083 ± 1.1" in ours
    assert ": undecided; per seed −0.007 (−4.7 %), +0.173 (+92.8 %): above on 1 of 2 seeds (one seed level, its own gain inside " \
           "±5 %: −4.7 %); 2 layers: " in ours
    assert ours.endswith("per seed −0.022 (−9.5 %), +0.107 (+47.2 %): the seeds disagree")


# -- B9-7: a number the paper states of a whole sweep is set against every (point, seed) pair -----------------
def test_a_whole_sweep_number_counts_every_point_and_seed_against_it():
    a = {"60.0": seeds(0.0766, 0.0693), "100.0": seeds(0.1408, 0.3583), "150.0": seeds(0.3383, 0.3354)}
    b = {"60.0": seeds(0.0643, 0.0399), "100.0": seeds(0.1057, 0.0788), "150.0": seeds(0.1817, 0.0868)}
    words = claim_words.paper_pairs_words(a, b, 25.0, "height", [0, 1])
    assert words == "; over the whole sweep, each seed's own gain lies above the paper's 25 % at 5 of 6 (point, seed) " \
                    "pairs (seed 0 at H = 60 m: +19.1 %, below it)"
    assert "every" not in words
    # the seed is named by its training seed, not its place in the list
    assert "(seed 3 at H = 60 m: +19.1 %, below it)" in claim_words.paper_pairs_words(a, b, 25.0, "height", [3, 7])
    devices = {"10": seeds(2.925, 3.377), "20": seeds(1.432, 4.548)}   # +43.2 %: beyond 5 points of 29.5 %
    assert claim_words.paper_pairs_words(devices, {"10": seeds(1.0, 1.0), "20": seeds(1.0, 1.0)}, 29.5, "n_devices") \
        == "; over the whole sweep, every seed's own gain lies above the paper's 29.5 % at every point (4 of 4 " \
           "(point, seed) pairs)"
    assert claim_words.paper_pairs_words({"10": seeds(1.0)}, {"10": seeds(1.0)}, 29.5, "n_devices") == ""


def test_the_height_row_counts_the_whole_sweep_and_an_up_to_row_its_best_point(tmp_path, monkeypatch):
    crdt = [seeds(0.0766, 0.0693), seeds(0.1408, 0.3583), seeds(0.3383, 0.3354)]
    dt = [seeds(0.0643, 0.0399), seeds(0.1057, 0.0788), seeds(0.1817, 0.0868)]
    sac = [seeds(0.2, 0.1), seeds(0.2, 0.1), seeds(0.2, 0.1)]
    height = _sweep(crdt, crdt, dt, sac, ("60.0", "100.0", "150.0")) | {"seeds": [0, 1]}
    azimuth = _sweep(crdt[:2], crdt[:2], dt[:2], sac[:2], ("0.8", "1.0"))
    rows = claim_rows(tmp_path, monkeypatch, {"04_system_settings_height": height,
                                             "04_system_settings_omega_max": azimuth})
    ours = rows[HEIGHT].ours
    assert "every seed's own gain lies above the paper's 25 %" not in ours      # seed 0 at H = 60 m: +19.1 %
    assert "each seed's own gain lies above the paper's 25 % at 5 of 6 (point, seed) pairs (seed 0 at H = 60 m: +19.1 %, " \
           "below it)" in ours
    # an "up to" is read at our point of largest gain, as the rules table says
    assert "(point, seed) pairs" not in rows[AZIMUTH].ours and "the paper's 36.7 %" in rows[AZIMUTH].lead

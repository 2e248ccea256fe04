"""Review 10, B10-1 in the Theorem 1 row: a collecting checkpoint that no update lifted beyond ±5 % of its
seed's step 0 is named there, because the row judges DT against that checkpoint as a trained behaviour policy."""
from claim_records import THEOREM1, claim_rows, main_page, seeds
from test_review7_claims import _collecting, _page02

from uavdc_core.sim.evaluation import mean_ci


def _row(tmp_path, monkeypatch, untrained):
    main = main_page(dt=seeds(0.1057, 0.0788), sac=seeds(0.3194, 0.2209)) | {
        "behaviour_dataset": seeds(0.1, 0.08), "above_own_dataset": {"dt": mean_ci([0.0057, -0.0012])}}
    col = _collecting({"sac": ([400, 400], [0.3214, 0.3242])})
    for x, u in zip(col["sac"]["per_seed"], untrained):
        x["untrained"] = u
    return claim_rows(tmp_path, monkeypatch, {"03_offline_comparison": main, "02_behaviour_policies": _page02(col)})[THEOREM1]


def test_a_collector_level_with_its_untrained_actor_is_named_in_the_theorem_1_row(tmp_path, monkeypatch):
    row = _row(tmp_path, monkeypatch, [0.2933, 0.3204])                 # +9.6 %, +1.2 % (review 10's smoke numbers)
    assert ("the behaviour policy DT is judged against is, by the ±5 % rule, on seed 1 level with the untrained SAC "
            "agent (+1.2 % over its step 0)") in row.ours
    assert "or below" not in row.ours                                  # its own side, not a fixed phrase (B11-4)
    below = _row(tmp_path, monkeypatch, [0.2933, 0.3500]).ours          # −7.4 %: below
    assert "on seed 1 below the untrained SAC agent (−7.4 % over its step 0)" in below
    assert "seed 0, level" not in row.ours
    assert "untrained SAC agent" not in _row(tmp_path, monkeypatch, [0.2933, 0.2900]).ours   # both lifted beyond 5 %


def test_the_height_row_states_how_it_decides_a_peak(tmp_path, monkeypatch):
    """Review 11, B11-3: the height row's note says its rule, as the backbone row says its own."""
    from test_claims import _every_page
    from uavdc_core.report.claims import HEIGHT_RULE, claims_table
    _every_page(tmp_path, monkeypatch)
    row = next(r for r in claims_table("syn") if r.claim == "Efficiency rises then falls with height")
    assert row.note.endswith(HEIGHT_RULE) and "above both ends, paired by seed" in HEIGHT_RULE

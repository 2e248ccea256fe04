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
    assert ("the behaviour policy DT is judged against is, on seed 1, level with or below an untrained SAC actor "
            "(+1.2 % over its step 0, by the ±5 % rule)") in row.ours
    assert "seed 0, level" not in row.ours
    assert "untrained SAC actor" not in _row(tmp_path, monkeypatch, [0.2933, 0.2900]).ours   # both lifted beyond 5 %

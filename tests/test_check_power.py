"""The budget check's power (report.check_power) against the check itself, run on simulated seeds."""
import numpy as np
import pytest

from uavdc_core.pipeline.experiments import plateau_test
from uavdc_core.pipeline.experiments import LABELS
from uavdc_core.report.check_power import plateau_power, pooled_spread, power_table


@pytest.mark.parametrize("n, spread, drift", [(3, 0.4, 0.0), (3, 0.25, 0.5), (5, 0.4, 0.25)])
def test_the_power_is_how_often_plateau_test_reads_at_plateau(n, spread, drift):
    rng = np.random.default_rng(7)
    draws = 2000
    passed = sum(plateau_test(rng.normal(drift, spread, n).tolist(), [0.0] * n, margin=1.0)["at_plateau"]
                 for _ in range(draws))
    p = plateau_power(n, spread, drift)
    assert abs(passed / draws - p) < 4 * np.sqrt(p * (1 - p) / draws) + 1e-3, (passed / draws, p)


def test_more_seeds_and_less_drift_make_a_stronger_check():
    assert plateau_power(3, 0.4) < plateau_power(5, 0.4) < plateau_power(8, 0.4)
    assert plateau_power(5, 0.4, 0.5) < plateau_power(5, 0.4, 0.0)
    assert plateau_power(1, 0.1) == 0.0   # one seed gives no interval


def test_the_spread_is_pooled_about_each_methods_own_mean_in_margins():
    checks = {"dt": {"per_seed_change": [0.1, 0.3], "margin": 0.1},          # z = 1, 3: about 2, ss 2
              "llm_dt": {"per_seed_change": [5.0, 5.0, 5.0], "margin": 0.5},  # a shift alone adds nothing
              "td3": {"per_seed_change": [0.0, 9.0], "margin": 0.1}}          # not a decision transformer
    spread, df = pooled_spread(checks)
    assert df == 3 and spread == pytest.approx(np.sqrt(2 / 3))


def test_the_table_marks_this_builds_seeds_and_says_when_nothing_was_measured():
    checks = {"dt": {"per_seed_change": [0.01, -0.02, 0.03, 0.0], "margin": 0.08}}
    rows = power_table(checks, 4, LABELS, "t").rows
    assert "4 seeds (this build)" in rows and "3 seeds" in rows
    one = power_table({"dt": {"per_seed_change": [0.01], "margin": 0.08}}, 1, LABELS, "t")
    assert set(one.rows["1 seed (this build)"].values()) == {"–"}


def test_the_rules_table_sends_an_undetermined_check_to_the_power_table():
    from uavdc_core.report.rules import rules_rows
    text = " ".join(str(v) for row in rules_rows().values() for v in (row.values() if isinstance(row, dict) else [row]))
    assert "page 03's power table" in text

"""Each formula of Section II against values computed by hand from Table III."""
import math

import numpy as np
import pytest

from uavdc_core import SystemConfig
from uavdc_core.sim.physics import (achievable_rate, channel_gain, elevation_angle_deg, los_probability,
                                min_power_speed, noise_power_w, propulsion_power)
from uavdc_core.sim.policies import energy_efficiency_upper_bound

CFG = SystemConfig()


def test_hover_power_is_p1_plus_p2():
    assert propulsion_power(0.0) == pytest.approx(168.49, abs=1e-9)


def test_propulsion_power_at_10_mps_by_hand():
    # blade 79.86 (1 + 300/14400) = 81.524; induced 88.63 sqrt(sqrt(1 + 1e4/1055.07) - 100/32.482) = 35.27;
    # parasite 0.5 * 0.6 * 1.225 * 0.05 * 0.503 * 1000 = 9.242
    assert propulsion_power(10.0) == pytest.approx(81.524 + 35.267 + 9.242, abs=0.02)


def test_propulsion_power_is_vectorised_and_has_an_interior_minimum():
    v = np.linspace(0, 25, 51)
    p = propulsion_power(v)
    assert p.shape == v.shape
    v_star, p_star = min_power_speed(CFG)
    assert 0 < v_star < CFG.v_max
    assert p_star <= p.min() + 1e-9 and p_star < propulsion_power(0.0)


def test_elevation_and_los():
    assert elevation_angle_deg(0.0) == pytest.approx(90.0)
    assert elevation_angle_deg(100.0) == pytest.approx(45.0)
    # at omega = a the exponent vanishes: 1 / (1 + a)
    assert los_probability(15.0) == pytest.approx(1 / 16)
    assert los_probability(90.0) == pytest.approx(1.0, abs=1e-12)


def test_channel_gain_overhead_by_hand():
    # g0 = 1e-5, P_LoS ~ 1, distance^iota = 100^2.2 = 10^4.4
    assert channel_gain(0.0) == pytest.approx(1e-5 / 10**4.4, rel=1e-9)
    # NLoS-dominated far away: the gain falls faster than the path loss alone
    far = channel_gain(2000.0)
    assert far < 1e-5 / (100**2 + 2000**2) ** 1.1 * 0.5


def test_rate_is_bandwidth_at_snr_one():
    noise = noise_power_w(CFG)
    assert noise == pytest.approx(10 ** (-20.4) * 1e6)
    g = noise / CFG.tx_power_w  # p g / (I + W N0) = 1
    assert achievable_rate(g, 0.0) == pytest.approx(CFG.bandwidth_hz)
    # interference equal to the noise halves the SNR: W log2(1.5)
    assert achievable_rate(g, noise) == pytest.approx(CFG.bandwidth_hz * math.log2(1.5))


def test_rate_broadcasts_devices_against_rbs():
    r = achievable_rate(np.array([1e-10, 2e-10])[:, None], np.array([0.0, 1e-13, 1e-12]))
    assert r.shape == (2, 3)
    assert np.all(np.diff(r, axis=1) < 0) and np.all(r[1] > r[0])


def test_coverage_radius_and_upper_bound():
    assert CFG.coverage_radius == pytest.approx(100 * math.tan(1.0))
    assert CFG.coverage_radius == pytest.approx(155.74, abs=0.01)
    assert energy_efficiency_upper_bound(CFG, 1500.0) == pytest.approx(1500 / (5 * min_power_speed(CFG)[1]))


@pytest.mark.parametrize("field,value", [("height", -1.0), ("n_rbs", 0), ("omega_max", 1.6), ("omega_max", 0.0),
                                         ("kappa", 1.0), ("n_devices", 2.5), ("slot_s", float("nan")),
                                         ("start_xy", (2000.0, 0.0)), ("interference_dbm", float("inf"))])
def test_invalid_config_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SystemConfig(**{field: value})


def test_replace_rejects_unknown_fields_and_round_trips():
    with pytest.raises(ValueError, match="n_device"):
        CFG.replace(n_device=3)
    assert SystemConfig.from_dict(CFG.replace(height=120.0).to_dict()) == CFG.replace(height=120.0)

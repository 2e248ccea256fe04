"""Section II of the paper: propulsion power, the probabilistic LoS channel and the achievable rate.

Every function is vectorised over numpy arrays and takes the system parameters from a
:class:`~uavdc_core.sim.config.SystemConfig` (Table I by default).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.optimize import minimize_scalar

from .config import SystemConfig

__all__ = ["propulsion_power", "min_power_speed", "max_range_speed", "elevation_angle_deg",
           "los_probability", "channel_gain", "noise_power_w", "achievable_rate", "db_to_linear",
           "dbm_to_watt"]

_DEFAULT = SystemConfig()


def db_to_linear(db):
    return 10.0 ** (np.asarray(db, dtype=float) / 10.0)


def dbm_to_watt(dbm):
    return 10.0 ** ((np.asarray(dbm, dtype=float) - 30.0) / 10.0)


def propulsion_power(v, cfg: SystemConfig = _DEFAULT):
    """Rotary-wing propulsion power P(v), eq. (2): blade profile + induced + parasite, in watts.

    ``P(0) = P1 + P2`` is the hovering power (168.49 W with Table I).
    """
    v = np.asarray(v, dtype=float)
    blade = cfg.P1 * (1.0 + 3.0 * v**2 / cfg.U_tip**2)
    induced = cfg.P2 * np.sqrt(np.sqrt(1.0 + v**4 / (4.0 * cfg.v0**4)) - v**2 / (2.0 * cfg.v0**2))
    parasite = 0.5 * cfg.d0 * cfg.rho * cfg.solidity * cfg.rotor_area * v**3
    return blade + induced + parasite


@lru_cache(maxsize=64)
def min_power_speed(cfg: SystemConfig = _DEFAULT) -> tuple[float, float]:
    """The speed in [0, V_max] that minimises P(v) (maximum endurance) and that power: (v*, P(v*))."""
    res = minimize_scalar(lambda v: float(propulsion_power(v, cfg)), bounds=(0.0, cfg.v_max),
                          method="bounded", options={"xatol": 1e-6})
    return float(res.x), float(res.fun)


@lru_cache(maxsize=64)
def max_range_speed(cfg: SystemConfig = _DEFAULT) -> tuple[float, float]:
    """The speed in (0, V_max] that minimises energy per metre P(v)/v, and that P(v)/v in J/m."""
    res = minimize_scalar(lambda v: float(propulsion_power(v, cfg)) / v, bounds=(1e-3, cfg.v_max),
                          method="bounded", options={"xatol": 1e-6})
    return float(res.x), float(res.fun)


def elevation_angle_deg(horizontal_distance, cfg: SystemConfig = _DEFAULT):
    """omega_{n,t} = (180/pi) arctan(H / d), eq. (5), in degrees."""
    d = np.asarray(horizontal_distance, dtype=float)
    return np.degrees(np.arctan2(cfg.height, d))


def los_probability(elevation_deg, cfg: SystemConfig = _DEFAULT):
    """P^LoS = 1 / (1 + a exp(-b (omega - a))), eq. (4), with omega in degrees."""
    omega = np.asarray(elevation_deg, dtype=float)
    return 1.0 / (1.0 + cfg.los_a * np.exp(-cfg.los_b * (omega - cfg.los_a)))


def channel_gain(horizontal_distance, cfg: SystemConfig = _DEFAULT):
    """Expected channel gain g_{n,t}, eq. (6): g0 (P^LoS + (1 - P^LoS) kappa) / (H^2 + d^2)^(iota/2)."""
    d = np.asarray(horizontal_distance, dtype=float)
    p_los = los_probability(elevation_angle_deg(d, cfg), cfg)
    return db_to_linear(cfg.g0_db) * (p_los + (1.0 - p_los) * cfg.kappa) \
        / (cfg.height**2 + d**2) ** (cfg.path_loss_exp / 2.0)


def noise_power_w(cfg: SystemConfig = _DEFAULT) -> float:
    """W N_0, the noise power in one RB, watts."""
    return float(dbm_to_watt(cfg.noise_dbm_hz)) * cfg.bandwidth_hz


def achievable_rate(gain, interference_w, cfg: SystemConfig = _DEFAULT):
    """r_{n,m} = W log2(1 + p g / (I_m + W N_0)), eq. (7), in bit/s.

    ``gain`` and ``interference_w`` broadcast: (N, 1) gains against (M,) interference give (N, M).
    """
    g = np.asarray(gain, dtype=float)
    interference = np.asarray(interference_w, dtype=float)
    snr = cfg.tx_power_w * g / (interference + noise_power_w(cfg))
    return cfg.bandwidth_hz * np.log2(1.0 + snr)

"""The system model's parameters: Table I of the paper, validated on construction."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..checks import Checked, integer, number, seq, spec

__all__ = ["SystemConfig"]


@dataclass(frozen=True)
class SystemConfig(Checked):
    """Table I of the paper. Units are in the names; data amounts are in MB = ``data_unit_bits`` bits.

    Every field carries its rule (:mod:`~uavdc_core.checks`); a bad value raises ``ValueError``
    naming the field (``system.<name>``) and what is allowed.
    """

    SECTION = "system"

    n_devices: int = spec(100, integer(1))
    """N, IoT devices placed uniformly at random in the region (positions fixed by ``layout_seed``)."""
    x_max: float = spec(1000.0, number(0, low_open=True))
    """X_max, side of the region along x, metres."""
    y_max: float = spec(1000.0, number(0, low_open=True))
    """Y_max, side of the region along y, metres."""
    height: float = spec(100.0, number(0, low_open=True))
    """H, constant flight altitude, metres."""
    v_max: float = spec(25.0, number(0, low_open=True))
    """V_max, maximal flight speed, m/s."""
    d_max: float = spec(20.0, number(0, low_open=True))
    """D_max, maximal data per device in MB; D_n ~ U[0.5 D_max, D_max] at every reset."""
    n_rbs: int = spec(10, integer(1))
    """M, resource blocks (OFDMA chunks) per slot."""
    bandwidth_hz: float = spec(1e6, number(0, low_open=True))
    """W, bandwidth of one RB, Hz."""
    noise_dbm_hz: float = spec(-174.0, number())
    """N_0, noise power spectral density, dBm/Hz."""
    tx_power_w: float = spec(0.1, number(0, low_open=True))
    """p_n, transmit power of every device, W."""
    g0_db: float = spec(-50.0, number())
    """g_0, channel gain at the reference distance of 1 m, dB."""
    path_loss_exp: float = spec(2.2, number(0, low_open=True))
    """iota, path-loss exponent."""
    kappa: float = spec(0.2, number(0, 1, low_open=True, high_open=True))
    """Additional NLoS attenuation, in (0, 1)."""
    los_a: float = spec(15.0, number(0, low_open=True))
    """a, environment constant of the LoS probability (eq. 4)."""
    los_b: float = spec(0.5, number(0, low_open=True))
    """b, environment constant of the LoS probability (eq. 4)."""
    omega_max: float = spec(1.0, number(0, math.pi / 2, low_open=True, high_open=True))
    """Maximal azimuth angle, radians: coverage radius R_max = H tan(omega_max) (eq. 10)."""
    horizon: int = spec(500, integer(1))
    """T, slots per episode."""
    slot_s: float = spec(5.0, number(0, low_open=True))
    """delta, slot duration, seconds."""
    interference_dbm: float | None = spec(-100.0, number(optional=True))
    """Mean co-channel interference per RB (the paper leaves it open: our assumption, drawn
    exponentially per RB per slot); None disables it."""
    data_unit_bits: float = spec(1e6, number(0, low_open=True))
    """Bits in the paper's "MB" (the paper does not say): 1e6 is this book's choice; the claims page's ceiling
    audit gives the hover-aware ceiling under 1e6 and 8e6 (the data unit sets the upload rate, not the ceiling)."""
    start_xy: tuple[float, float] = spec((0.0, 0.0), seq(number()))
    """Where the UAV starts every episode, metres."""
    # Rotor constants of the propulsion model, eq. (2).
    P1: float = spec(79.86, number(0, low_open=True))
    """Blade profile power in hover, W."""
    P2: float = spec(88.63, number(0, low_open=True))
    """Induced power in hover, W."""
    U_tip: float = spec(120.0, number(0, low_open=True))
    """Tip speed of the rotor blade, m/s."""
    v0: float = spec(4.03, number(0, low_open=True))
    """Mean rotor induced velocity in hover, m/s."""
    d0: float = spec(0.6, number(0, low_open=True))
    """Fuselage drag ratio."""
    rho: float = spec(1.225, number(0, low_open=True))
    """Air density, kg/m^3."""
    solidity: float = spec(0.05, number(0, low_open=True))
    """Rotor solidity (the paper's g in eq. 2 and Table I)."""
    rotor_area: float = spec(0.503, number(0, low_open=True))
    """Rotor disc area A, m^2."""

    def check_together(self) -> None:
        object.__setattr__(self, "start_xy", tuple(float(c) for c in self.start_xy))
        x, y = self.start_xy if len(self.start_xy) == 2 else (-1.0, -1.0)
        if not (0 <= x <= self.x_max and 0 <= y <= self.y_max):
            raise ValueError(f"{self.field_name('start_xy')} must be a point inside [0, x_max] x [0, y_max], "
                             f"got {self.start_xy!r}")

    @property
    def coverage_radius(self) -> float:
        """R_max = H tan(omega_max), eq. (10), metres."""
        return self.height * math.tan(self.omega_max)

    @property
    def hover_power_w(self) -> float:
        """P(0) = P1 + P2, the hovering power, W."""
        return self.P1 + self.P2

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "SystemConfig":
        return cls().replace(**d)

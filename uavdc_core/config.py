"""The system model's parameters: Table I of the paper, validated on construction."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

__all__ = ["SystemConfig"]


@dataclass(frozen=True)
class SystemConfig:
    """Table I of the paper. Units are in the names; data amounts are in MB = ``data_unit_bits`` bits.

    Every field is checked in ``__post_init__``; a bad value raises ``ValueError`` naming the field
    and the allowed range.
    """

    n_devices: int = 100
    """N, IoT devices placed uniformly at random in the region (positions fixed by ``layout_seed``)."""
    x_max: float = 1000.0
    """X_max, side of the region along x, metres."""
    y_max: float = 1000.0
    """Y_max, side of the region along y, metres."""
    height: float = 100.0
    """H, constant flight altitude, metres."""
    v_max: float = 25.0
    """V_max, maximal flight speed, m/s."""
    d_max: float = 20.0
    """D_max, maximal data per device in MB; D_n ~ U[0.5 D_max, D_max] at every reset."""
    n_rbs: int = 10
    """M, resource blocks (OFDMA chunks) per slot."""
    bandwidth_hz: float = 1e6
    """W, bandwidth of one RB, Hz."""
    noise_dbm_hz: float = -174.0
    """N_0, noise power spectral density, dBm/Hz."""
    tx_power_w: float = 0.1
    """p_n, transmit power of every device, W."""
    g0_db: float = -50.0
    """g_0, channel gain at the reference distance of 1 m, dB."""
    path_loss_exp: float = 2.2
    """iota, path-loss exponent."""
    kappa: float = 0.2
    """Additional NLoS attenuation, in (0, 1)."""
    los_a: float = 15.0
    """a, environment constant of the LoS probability (eq. 4)."""
    los_b: float = 0.5
    """b, environment constant of the LoS probability (eq. 4)."""
    omega_max: float = 1.0
    """Maximal azimuth angle, radians: coverage radius R_max = H tan(omega_max) (eq. 10)."""
    horizon: int = 500
    """T, slots per episode."""
    slot_s: float = 5.0
    """delta, slot duration, seconds."""
    interference_dbm: float | None = -100.0
    """Mean co-channel interference per RB (the paper leaves it open: our assumption, drawn
    exponentially per RB per slot); None disables it."""
    data_unit_bits: float = 1e6
    """Bits in the paper's "MB". 1e6 fits the paper's reported efficiencies (see the book)."""
    start_xy: tuple[float, float] = (0.0, 0.0)
    """Where the UAV starts every episode, metres."""
    # Rotor constants of the propulsion model, eq. (2).
    P1: float = 79.86
    """Blade profile power in hover, W."""
    P2: float = 88.63
    """Induced power in hover, W."""
    U_tip: float = 120.0
    """Tip speed of the rotor blade, m/s."""
    v0: float = 4.03
    """Mean rotor induced velocity in hover, m/s."""
    d0: float = 0.6
    """Fuselage drag ratio."""
    rho: float = 1.225
    """Air density, kg/m^3."""
    solidity: float = 0.05
    """Rotor solidity (the paper's g in eq. 2 and Table I)."""
    rotor_area: float = 0.503
    """Rotor disc area A, m^2."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "start_xy", tuple(float(c) for c in self.start_xy))
        ints = {"n_devices": 1, "n_rbs": 1, "horizon": 1}
        for name, lo in ints.items():
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < lo:
                raise ValueError(f"SystemConfig.{name} must be an integer >= {lo}, got {value!r}")
        positive = ["x_max", "y_max", "height", "v_max", "d_max", "bandwidth_hz", "tx_power_w",
                    "path_loss_exp", "los_a", "los_b", "slot_s", "data_unit_bits", "P1", "P2",
                    "U_tip", "v0", "d0", "rho", "solidity", "rotor_area"]
        for name in positive:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value <= 0:
                raise ValueError(f"SystemConfig.{name} must be a finite number > 0, got {value!r}")
        for name in ["noise_dbm_hz", "g0_db"]:
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"SystemConfig.{name} must be a finite number, got {value!r}")
        if not 0.0 < self.kappa < 1.0:
            raise ValueError(f"SystemConfig.kappa must lie in (0, 1), got {self.kappa!r}")
        if not 0.0 < self.omega_max < math.pi / 2:
            raise ValueError(f"SystemConfig.omega_max must lie in (0, pi/2) radians, got {self.omega_max!r}")
        if self.interference_dbm is not None and not math.isfinite(self.interference_dbm):
            raise ValueError(f"SystemConfig.interference_dbm must be a finite dBm value or None, "
                             f"got {self.interference_dbm!r}")
        x, y = self.start_xy
        if len(self.start_xy) != 2 or not (0 <= x <= self.x_max and 0 <= y <= self.y_max):
            raise ValueError(f"SystemConfig.start_xy must be a point inside [0, x_max] x [0, y_max], "
                             f"got {self.start_xy!r}")

    @property
    def coverage_radius(self) -> float:
        """R_max = H tan(omega_max), eq. (10), metres."""
        return self.height * math.tan(self.omega_max)

    @property
    def hover_power_w(self) -> float:
        """P(0) = P1 + P2, the hovering power, W."""
        return self.P1 + self.P2

    def replace(self, **changes: Any) -> "SystemConfig":
        """A copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise ValueError(f"SystemConfig has no field(s) {sorted(unknown)}; "
                             f"allowed: {[f.name for f in dataclasses.fields(self)]}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        d["start_xy"] = list(self.start_xy)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "SystemConfig":
        return cls().replace(**d)

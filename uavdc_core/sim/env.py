"""The UAV-enabled data-collection MDP of Section III-B as a Gymnasium environment."""
from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .allocator import METHODS, SCHEDULERS, edge_weights, schedule
from .config import SystemConfig
from .physics import achievable_rate, channel_gain, dbm_to_watt, propulsion_power

__all__ = ["UAVDataCollectionEnv", "action_to_control", "control_to_action", "ENV_ID"]

ENV_ID = "uavdc/UAVDataCollection-v0"


def action_to_control(action: np.ndarray, cfg: SystemConfig) -> tuple[float, float, float]:
    """Map a normalised action in [-1, 1]^3 to (theta, v, delta_fly) within constraints (a)-(c).

    theta = pi a_0 (mod 2 pi): east is a_0 = 0 and the seam where a_0 = -1 and +1 meet is west.
    The UAV starts in the south-west corner, where every useful heading lies in [0, pi/2]; with
    the seam there (theta = pi (a_0 + 1)) a regression learner that sees both a_0 = -1 and +1
    for "east" predicts their mean, west, and SAC's squashed Gaussian must sit at its edge.
    """
    a = np.clip(np.asarray(action, dtype=float).reshape(3), -1.0, 1.0)
    theta = np.mod(a[0] * np.pi, 2 * np.pi)
    v = (a[1] + 1.0) / 2.0 * cfg.v_max
    fly = (a[2] + 1.0) / 2.0 * cfg.slot_s
    return float(theta), float(v), float(fly)


def control_to_action(theta: float, v: float, fly_s: float, cfg: SystemConfig) -> np.ndarray:
    """Inverse of :func:`action_to_control` (theta taken modulo 2 pi)."""
    theta = float(np.mod(theta + np.pi, 2 * np.pi) - np.pi)  # in [-pi, pi)
    return np.array([theta / np.pi, 2.0 * v / cfg.v_max - 1.0, 2.0 * fly_s / cfg.slot_s - 1.0],
                    dtype=np.float32).clip(-1.0, 1.0)


class UAVDataCollectionEnv(gym.Env):
    """A rotary-wing UAV collects data from N ground IoT devices (Sections II and III-B).

    ## Description
    In every slot of length delta the UAV picks a flight direction, a speed and a flight time,
    flies, then hovers for the rest of the slot while the covered devices upload over M RBs.
    Which devices upload on which RB is decided by a scheduler, by default the optimal one of
    Algorithm 1 (:mod:`uavdc_core.sim.allocator`).

    ## Action Space
    ``Box(-1, 1, (3,), float32)``:

    | index | meaning | mapped to |
    |---|---|---|
    | 0 | flight direction theta | pi a_0 mod 2 pi (east at 0, west at the ends) |
    | 1 | speed v | [0, V_max] m/s |
    | 2 | flight time delta_fly | [0, delta] s |

    ## Observation Space
    ``Box(0, 1, (2 + 2N,), float32)``: the UAV's x / X_max and y / Y_max, every device's remaining
    data / D_max, and every device's coverage indicator at the UAV's current position (eq. 20).

    ## Rewards
    The slot's energy efficiency, eq. (22): data collected (MB) / E_t (J), with
    E_t = delta_fly P(v) + delta_hover (P1 + P2) (eq. 3).

    ## Starting State
    The UAV at ``cfg.start_xy``; device data D_n ~ U[0.5 D_max, D_max] drawn from the reset seed.
    Device positions are fixed for the instance by ``layout_seed`` (the paper's state holds no
    positions, so they must not change between episodes).

    ## Episode End
    ``terminated`` when every device is empty; ``truncated`` after ``cfg.horizon`` slots.

    ## Arguments
    ``cfg`` (:class:`SystemConfig` or its ``to_dict()``), ``layout_seed``, ``scheduler`` (one of
    :data:`~uavdc_core.sim.allocator.SCHEDULERS`), ``method`` (exact solver of the optimal
    scheduler: ``"hungarian"`` or ``"lp"``), ``render_mode`` (``"rgb_array"`` or None).

    ## Interference (our assumption)
    I_{m,t} is drawn per RB per slot from an exponential law with mean ``cfg.interference_dbm``.

    ## Version History
    * v0: first version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, cfg: SystemConfig | None = None, layout_seed: int = 0, scheduler: str = "optimal",
                 method: str = "hungarian", render_mode: str | None = None):
        if isinstance(cfg, dict):  # e.g. from a Minari env spec, stored as JSON
            cfg = SystemConfig.from_dict(cfg)
        self.cfg = cfg if cfg is not None else SystemConfig()
        if not isinstance(self.cfg, SystemConfig):
            raise ValueError(f"cfg must be a SystemConfig, got {type(self.cfg).__name__}")
        if scheduler not in SCHEDULERS:
            raise ValueError(f"scheduler must be one of {SCHEDULERS}, got {scheduler!r}")
        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {method!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.layout_seed = int(layout_seed)
        self.scheduler = scheduler
        self.method = method
        self.render_mode = render_mode
        n = self.cfg.n_devices
        layout_rng = np.random.default_rng(self.layout_seed)
        self.device_xy = layout_rng.uniform((0.0, 0.0), (self.cfg.x_max, self.cfg.y_max), size=(n, 2))
        self.observation_space = spaces.Box(0.0, 1.0, shape=(2 + 2 * n,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self._scale_xy = np.array([self.cfg.x_max, self.cfg.y_max])
        self._mean_interference_w = (None if self.cfg.interference_dbm is None
                                     else float(dbm_to_watt(self.cfg.interference_dbm)))
        self.uav_xy = np.array(self.cfg.start_xy, dtype=float)
        self.remaining = np.zeros(n)
        self.initial_data = np.zeros(n)
        self.t = 0
        self.trajectory: list[np.ndarray] = []

    # -- helpers -------------------------------------------------------------------------------
    def horizontal_distance(self, xy: np.ndarray | None = None) -> np.ndarray:
        """d_t^n from a point (the UAV by default) to every device, metres."""
        p = self.uav_xy if xy is None else np.asarray(xy, dtype=float)
        return np.hypot(self.device_xy[:, 0] - p[0], self.device_xy[:, 1] - p[1])

    def covered(self, xy: np.ndarray | None = None) -> np.ndarray:
        """Coverage indicator of eq. (9): d_t^n <= R_max."""
        return self.horizontal_distance(xy) <= self.cfg.coverage_radius

    def _obs(self) -> np.ndarray:
        return np.concatenate([self.uav_xy / self._scale_xy, self.remaining / self.cfg.d_max,
                               self.covered().astype(float)]).astype(np.float32)

    def _draw_interference(self) -> np.ndarray:
        if self._mean_interference_w is None:
            return np.zeros(self.cfg.n_rbs)
        return self.np_random.exponential(self._mean_interference_w, size=self.cfg.n_rbs)

    # -- Gymnasium API -------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        cfg = self.cfg
        self.initial_data = self.np_random.uniform(0.5 * cfg.d_max, cfg.d_max, size=cfg.n_devices)
        self.remaining = self.initial_data.copy()
        self.uav_xy = np.array(cfg.start_xy, dtype=float)
        self.t = 0
        self.trajectory = [self.uav_xy.copy()]
        return self._obs(), {"total_data": float(self.initial_data.sum())}

    def step(self, action):
        cfg = self.cfg
        a = np.asarray(action, dtype=float)
        if a.shape != (3,):
            raise ValueError(f"action must have shape (3,) (heading, speed, flight time), got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a.tolist()}")
        theta, v, fly = action_to_control(a, cfg)
        hover = cfg.slot_s - fly
        # Eq. (1), clipped to the region: constraints (d) and (e).
        self.uav_xy = np.clip(self.uav_xy + v * fly * np.array([np.cos(theta), np.sin(theta)]),
                              0.0, self._scale_xy)
        dist = self.horizontal_distance()
        covered_idx = np.nonzero((dist <= cfg.coverage_radius) & (self.remaining > 0))[0]
        interference = self._draw_interference()
        collected = np.zeros(cfg.n_devices)
        assignment = np.zeros((0, 2), dtype=int)
        if covered_idx.size and hover > 0:
            gains = channel_gain(dist[covered_idx], cfg)
            rates = achievable_rate(gains[:, None], interference[None, :], cfg)
            omega = edge_weights(rates, self.remaining[covered_idx], hover, cfg.data_unit_bits)
            rows, cols = schedule(self.scheduler, omega, self.remaining[covered_idx], gains,
                                  self.np_random, self.method)
            collected[covered_idx[rows]] = omega[rows, cols]      # eq. (11)
            assignment = np.stack([covered_idx[rows], cols], axis=1)
        self.remaining = np.maximum(self.remaining - collected, 0.0)  # eq. (12)
        energy = fly * float(propulsion_power(v, cfg)) + hover * cfg.hover_power_w  # eq. (3)
        total = float(collected.sum())
        reward = total / energy  # eq. (13): energy efficiency of the slot, MB/J
        self.t += 1
        self.trajectory.append(self.uav_xy.copy())
        terminated = bool(np.all(self.remaining <= 0.0))
        truncated = bool(self.t >= cfg.horizon) and not terminated
        info = {"collected": total, "energy": energy, "hover_s": hover, "fly_s": fly, "speed": v,
                "theta": theta, "assignment": assignment, "n_covered": int(covered_idx.size),
                "uav_xy": self.uav_xy.copy()}
        return self._obs(), float(reward), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(5, 5), dpi=80)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        self.draw(ax)
        fig.canvas.draw()
        frame = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
        return frame

    def draw(self, ax, show_coverage: bool = True) -> None:
        """Draw the layout (colour = remaining data), the trajectory and the coverage disc."""
        from matplotlib.patches import Circle

        cfg = self.cfg
        frac = self.remaining / np.maximum(self.initial_data, 1e-12) if self.initial_data.any() \
            else np.ones(cfg.n_devices)
        ax.scatter(self.device_xy[:, 0], self.device_xy[:, 1], c=frac, cmap="viridis", vmin=0, vmax=1,
                   s=14, label="devices (remaining fraction)")
        path = np.array(self.trajectory) if self.trajectory else self.uav_xy[None]
        ax.plot(path[:, 0], path[:, 1], "-", color="tab:red", lw=1, label="UAV trajectory")
        ax.plot(*self.uav_xy, "^", color="tab:red", ms=8)
        if show_coverage:
            ax.add_patch(Circle(tuple(self.uav_xy), cfg.coverage_radius, fill=False, ls="--",
                                color="tab:red"))
        ax.set_xlim(0, cfg.x_max)
        ax.set_ylim(0, cfg.y_max)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")

"""Reference policies that put the learned methods in context, and the efficiency ceiling.

None of the paper's methods uses these. The planner reads the device positions, which the
paper's state hides, so it is a full-knowledge reference, not a competitor.
"""
from __future__ import annotations

import numpy as np

from .config import SystemConfig
from .env import control_to_action
from .physics import achievable_rate, channel_gain, dbm_to_watt, max_range_speed, min_power_speed

__all__ = ["RandomPolicy", "HoverPlanner", "energy_efficiency_upper_bound"]


def energy_efficiency_upper_bound(cfg: SystemConfig, total_data: float) -> float:
    """No slot costs less than delta * min_v P(v), so an episode return is at most
    total data / (delta * min_v P(v)) MB/J (every slot with data spends at least that energy)."""
    return float(total_data) / (cfg.slot_s * min_power_speed(cfg)[1])


class RandomPolicy:
    """Uniform random actions in the action box (SB3 ``predict`` convention)."""

    def __init__(self, action_space, seed: int = 0):
        self.action_space = action_space
        self.rng = np.random.default_rng(seed)

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        low, high = self.action_space.low, self.action_space.high
        return self.rng.uniform(low, high).astype(np.float32), state


class HoverPlanner:
    """A greedy full-knowledge planner: pick a hover point, approach it for free, hover only as needed.

    Each slot it scores every device position with data left as a hover point: the data that M RBs
    could collect there in one slot, divided by the slots it takes to get there. A slot that
    collects nothing earns reward 0 whatever its energy, so the planner crosses the distance in
    transit slots and stops a short hop away; the collecting slot then hovers only as long as the
    slowest of the best M covered devices needs (at mean interference) and spends the rest of the
    slot on that hop at the minimum-power speed v*, cheaper than hovering.
    """

    def __init__(self, cfg: SystemConfig | None = None):
        self.cfg = cfg
        self.env = None

    def begin_episode(self, env) -> None:
        self.env = env.unwrapped
        self.cfg = self.env.cfg
        i_w = 0.0 if self.cfg.interference_dbm is None else float(dbm_to_watt(self.cfg.interference_dbm))
        self._mean_interference = i_w

    def observe(self, reward: float) -> None:
        pass

    def _hover_need(self, point: np.ndarray, remaining: np.ndarray) -> tuple[float, float]:
        """(data collectable in one full slot at ``point``, hover seconds that takes)."""
        cfg, env = self.cfg, self.env
        dist = env.horizontal_distance(point)
        idx = np.nonzero((dist <= cfg.coverage_radius) & (remaining > 0))[0]
        if idx.size == 0:
            return 0.0, 0.0
        rate_mb = achievable_rate(channel_gain(dist[idx], cfg), self._mean_interference, cfg) / cfg.data_unit_bits
        per_slot = np.minimum(rate_mb * cfg.slot_s, remaining[idx])
        best = np.argsort(-per_slot)[: cfg.n_rbs]
        need = float(np.max(remaining[idx][best] / rate_mb[best]))
        return float(per_slot[best].sum()), min(need, cfg.slot_s)

    def act(self, obs) -> np.ndarray:
        cfg, env = self.cfg, self.env
        remaining = env.remaining
        live = np.nonzero(remaining > 0)[0]
        if live.size == 0:
            return control_to_action(0.0, 0.0, 0.0, cfg)
        cand = env.device_xy[live]
        d_to = np.hypot(*(cand - env.uav_xy).T)
        # Data reachable from each candidate (one slot, top-M by the cheap upper bound D_n).
        dd = np.hypot(cand[:, None, 0] - env.device_xy[None, live, 0], cand[:, None, 1] - env.device_xy[None, live, 1])
        cover = dd <= cfg.coverage_radius
        data = np.where(cover, remaining[live][None, :], 0.0)
        top = -np.sort(-data, axis=1)[:, : cfg.n_rbs].sum(axis=1)
        slots = 1.0 + d_to / (cfg.v_max * cfg.slot_s)
        target = cand[int(np.argmax(top / slots))]
        gap = target - env.uav_xy
        dist = float(np.hypot(*gap))
        theta = float(np.arctan2(gap[1], gap[0]))
        _, hover = self._hover_need(target, remaining)
        fly = cfg.slot_s - hover
        v_star, _ = min_power_speed(cfg)
        v_fast, _ = max_range_speed(cfg)   # P(v) stays below the hover power up to here
        if dist > v_fast * fly:
            # A slot that collects nothing earns reward 0 whatever it costs, so approach in
            # transit slots and stop v* * fly short of the target: the collecting slot then
            # flies its spare time at the cheapest speed instead of rushing at V_max.
            approach = dist - v_star * fly
            if approach <= cfg.v_max * cfg.slot_s:
                return control_to_action(theta, approach / cfg.slot_s, cfg.slot_s, cfg)
            return control_to_action(theta, cfg.v_max, cfg.slot_s, cfg)
        if dist < 1e-6:
            # Already there (more data than one slot): shuttle across the target at v*.
            self._shuttle = getattr(self, "_shuttle", 0.0) + np.pi
            return control_to_action(self._shuttle, v_star if fly > 0 else 0.0, fly, cfg)
        return control_to_action(theta, dist / fly if fly > 0 else 0.0, fly, cfg)

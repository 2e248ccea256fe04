"""The evaluation protocol shared by every figure: one function evaluates any policy.

Energy efficiency of a policy = mean episode return (sum over slots of the slot efficiency,
MB/J) over fixed evaluation seeds, disjoint from every training and collection seed. Across
training seeds we report the mean and a 95 % confidence interval (Student t).

A policy is either
* a *controller* with ``begin_episode(env)``, ``act(obs) -> action`` and ``observe(reward)``
  (history-dependent policies such as the decision transformers and the planner), or
* anything with the stable-baselines3 ``predict(obs, deterministic=True)`` method.

A controller that also has ``begin_episodes(envs)``, ``act_batch(obs)`` and
``observe_batch(rewards)`` is evaluated on all seeds at once, in lockstep (the decision
transformers: one forward pass per slot instead of one per slot and episode). The episodes and
their returns are the same as one at a time.
"""
from __future__ import annotations

import contextlib
import copy
from dataclasses import dataclass, field
from typing import Any, Iterable, Protocol, Sequence

import numpy as np
from scipy import stats

__all__ = ["Controller", "as_controller", "EpisodeResult", "run_episode", "evaluate", "mean_ci",
           "make_env", "fixed_threads", "curve_fn"]


@contextlib.contextmanager
def fixed_threads(n: int):
    """Run the block with ``n`` torch intra-op threads, whatever the caller had.

    Float reductions (matmuls, sums) are split differently across threads, and RL training
    amplifies a last-bit difference into a different policy. Every cached job therefore fixes
    its own thread count (part of its key) instead of inheriting one from where it runs: a pool
    worker or a notebook kernel then give the same numbers.
    """
    import torch
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"torch_threads must be an integer >= 1, got {n!r}")
    before = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def curve_fn(system, layout_seed: int, seeds: Sequence[int]):
    """A learning-curve evaluation: ``policy -> mean return`` on ``seeds`` (None when empty)."""
    if not seeds:
        return None
    env = make_env(system, layout_seed=layout_seed)
    seeds = list(seeds)
    return lambda policy: float(np.mean(evaluate(policy, env, seeds)))


class Controller(Protocol):
    def begin_episode(self, env) -> None: ...
    def act(self, obs: np.ndarray) -> np.ndarray: ...
    def observe(self, reward: float) -> None: ...


class _PredictController:
    """Wraps an SB3-style ``predict`` policy as a controller (deterministic actions).

    A stable-baselines3 model is called through its policy's ``_predict`` with the policy put in
    evaluation mode once per episode: ``predict`` itself re-sets the mode of every module on each
    call, which is most of its cost on one observation. The actions are those of ``predict``.
    """

    def __init__(self, model, deterministic: bool = True):
        self.model, self.deterministic = model, deterministic
        policy = getattr(model, "policy", None)
        self.sb3 = policy is not None and hasattr(policy, "_predict") and hasattr(policy, "unscale_action")

    def begin_episode(self, env) -> None:
        if self.sb3:
            self.model.policy.set_training_mode(False)

    def act(self, obs):
        if not self.sb3:
            action, _ = self.model.predict(obs, deterministic=self.deterministic)
            return action
        import torch
        policy = self.model.policy
        with torch.no_grad():
            obs_t = torch.as_tensor(np.asarray(obs, dtype=np.float32)[None], device=policy.device)
            action = policy._predict(obs_t, deterministic=self.deterministic).cpu().numpy()[0]
        if policy.squash_output:
            return policy.unscale_action(action)
        return np.clip(action, policy.action_space.low, policy.action_space.high)

    def observe(self, reward: float) -> None:
        pass


def as_controller(policy, deterministic: bool = True) -> Controller:
    if all(hasattr(policy, m) for m in ("begin_episode", "act", "observe")):
        return policy
    if hasattr(policy, "predict"):
        return _PredictController(policy, deterministic)
    raise TypeError(f"policy must have predict() or begin_episode/act/observe, got {type(policy).__name__}")


def make_env(cfg=None, layout_seed: int = 0, scheduler: str = "optimal", method: str = "hungarian"):
    from .env import UAVDataCollectionEnv
    return UAVDataCollectionEnv(cfg, layout_seed=layout_seed, scheduler=scheduler, method=method)


@dataclass
class EpisodeResult:
    seed: int
    episode_return: float
    length: int
    collected: float
    total_data: float
    energy: float
    trajectory: np.ndarray = field(repr=False)
    rewards: np.ndarray = field(repr=False)
    transitions: dict[str, np.ndarray] | None = field(default=None, repr=False)
    """With ``run_episode(..., transitions=True)``: the episode in
    :meth:`~uavdc_core.datasets.OfflineDataset.from_episodes` form."""

    @property
    def collected_fraction(self) -> float:
        return self.collected / self.total_data


def run_episode(env, policy, seed: int, record: bool = True, transitions: bool = False) -> EpisodeResult:
    """Run one episode from ``env.reset(seed=seed)`` to termination or truncation.

    :param record: keep the UAV's trajectory.
    :param transitions: also keep every (s, a, r, done) for an offline dataset.
    """
    ctrl = as_controller(policy)
    obs, info = env.reset(seed=int(seed))
    ctrl.begin_episode(env)
    rewards, collected, energy = [], 0.0, 0.0
    ep = {"observations": [obs], "actions": [], "terminations": [], "truncations": []}
    done = False
    while not done:
        action = np.asarray(ctrl.act(obs), dtype=np.float32)
        obs, reward, terminated, truncated, step_info = env.step(action)
        ctrl.observe(reward)
        rewards.append(reward)
        collected += step_info["collected"]
        energy += step_info["energy"]
        done = terminated or truncated
        if transitions:
            for key, value in zip(ep, (obs, action, terminated, truncated)):
                ep[key].append(value)
    unwrapped = env.unwrapped
    traj = np.array(unwrapped.trajectory) if record else np.zeros((0, 2))
    arrays = ({**{k: np.asarray(v) for k, v in ep.items()}, "rewards": np.asarray(rewards, dtype=np.float32)}
              if transitions else None)
    return EpisodeResult(int(seed), float(np.sum(rewards)), len(rewards), collected,
                         info["total_data"], energy, traj, np.asarray(rewards), arrays)


def evaluate(policy, env, seeds: Iterable[int], progress: bool = False) -> np.ndarray:
    """Episode returns (MB/J) of ``policy`` on the fixed evaluation ``seeds``, in order."""
    seeds = list(seeds)
    if len(seeds) > 1 and all(hasattr(policy, m) for m in ("begin_episodes", "act_batch", "observe_batch")):
        return _evaluate_lockstep(policy, env, seeds)
    it = seeds
    if progress:
        from tqdm.auto import tqdm
        it = tqdm(seeds, desc="evaluate", leave=False)
    return np.array([run_episode(env, policy, s, record=False).episode_return for s in it])


def _evaluate_lockstep(policy, env, seeds: list[int]) -> np.ndarray:
    """:func:`evaluate` for a batched controller: one copy of ``env`` per seed, all stepped
    together; an episode that has ended is no longer stepped (its slot of the batch idles)."""
    envs = [env] + [copy.deepcopy(env) for _ in seeds[1:]]
    obs = np.stack([e.reset(seed=int(s))[0] for e, s in zip(envs, seeds)])
    policy.begin_episodes(envs)
    rewards: list[list[float]] = [[] for _ in seeds]
    active = np.ones(len(seeds), dtype=bool)
    while active.any():
        actions = np.asarray(policy.act_batch(obs), dtype=np.float32)
        step_rewards = np.zeros(len(seeds))
        for i in np.flatnonzero(active):
            obs[i], step_rewards[i], terminated, truncated, _ = envs[i].step(actions[i])
            rewards[i].append(step_rewards[i])
            active[i] = not (terminated or truncated)
        policy.observe_batch(step_rewards)
    return np.array([float(np.sum(r)) for r in rewards])


def mean_ci(values: Sequence[float], confidence: float = 0.95) -> dict[str, Any]:
    """Mean and Student-t confidence half-width over independent runs (e.g. training seeds)."""
    v = np.asarray(values, dtype=float)
    n = v.size
    if n == 0:
        raise ValueError("mean_ci needs at least one value")
    mean = float(v.mean())
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1) * v.std(ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    return {"mean": mean, "ci95": half, "low": mean - half, "high": mean + half, "n": int(n),
            "values": v.tolist()}

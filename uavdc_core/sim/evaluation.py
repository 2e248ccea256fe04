"""The evaluation protocol shared by every figure: one function evaluates any policy.

Energy efficiency of a policy = mean episode return (sum over slots of the slot efficiency,
MB/J) over fixed evaluation seeds, disjoint from every training and collection seed. Across
training seeds we report the mean and a 95 % confidence interval (Student t).

A policy is either
* a *controller* with ``begin_episode(env)``, ``act(obs) -> action`` and ``observe(reward)``
  (history-dependent policies such as the decision transformers and the planner), or
* anything with the stable-baselines3 ``predict(obs, deterministic=True)`` method.

A controller that also has ``begin_episodes(envs)``, ``act_batch(obs, active)`` and
``observe_batch(rewards)`` runs all seeds at once, in lockstep (the decision transformers: one
forward pass per slot instead of one per slot and episode). The episodes and their returns are
the same as one at a time. :func:`run_episodes` is the one loop: evaluation, learning curves and
dataset collection (which records the transitions) all run there.
"""
from __future__ import annotations

import contextlib
import copy
from dataclasses import dataclass, field
from typing import Any, Iterable, Protocol, Sequence

import numpy as np
from scipy import stats

__all__ = ["Controller", "as_controller", "EpisodeResult", "run_episodes", "run_episode", "evaluate", "mean_ci",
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
    :meth:`~uavdc_core.data.offline_data.OfflineDataset.from_episodes` form."""

    @property
    def collected_fraction(self) -> float:
        return self.collected / self.total_data


class _OneAtATime:
    """A single-episode controller seen as a batch of one, so that :func:`run_episodes` is the one
    loop for every policy. Its episodes run one after another, in seed order, as the controller
    expects (a random policy draws from one generator across them)."""

    def __init__(self, controller: Controller):
        self.controller = controller

    def begin_episodes(self, envs: list) -> None:
        self.controller.begin_episode(envs[0])

    def act_batch(self, obs: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        return np.asarray(self.controller.act(obs[0].copy()), dtype=np.float32)[None]

    def observe_batch(self, rewards: np.ndarray) -> None:
        self.controller.observe(float(rewards[0]))


def _as_batched(policy) -> tuple[Any, bool]:
    """(a batched controller, whether it runs several episodes at once)."""
    if all(hasattr(policy, m) for m in ("begin_episodes", "act_batch", "observe_batch")):
        return policy, True
    return _OneAtATime(as_controller(policy)), False


def run_episodes(policy, env, seeds: Iterable[int], *, record: bool = True, transitions: bool = False,
                 batch: int | None = None, progress: str | None = None) -> list[EpisodeResult]:
    """The one episode loop of the package: every evaluation, curve point and dataset runs here.

    One episode per reset seed, from ``env.reset(seed=seed)`` to termination or truncation. A
    batched controller (``begin_episodes`` / ``act_batch(obs, active)`` / ``observe_batch``: the
    decision transformers, a behaviour agent collecting data) runs ``batch`` episodes (default:
    all) in lockstep, one copy of ``env`` each, with one policy call per slot; an ended episode's
    row idles (``active`` is False) until its group is done. Any other policy runs its episodes
    one at a time on ``env``. Either way an episode is the same as if it ran alone.

    :param record: keep each UAV trajectory.
    :param transitions: also keep every (s, a, r, done), in
        :meth:`~uavdc_core.data.offline_data.OfflineDataset.from_episodes` form.
    :param progress: a progress-bar label (None: no bar), counted in finished episodes.
    """
    from tqdm.auto import tqdm

    seeds = [int(s) for s in seeds]
    ctrl, batched = _as_batched(policy)
    width = max(1, min(batch or len(seeds), len(seeds))) if batched else 1
    envs = [env] + [copy.deepcopy(env) for _ in range(width - 1)]
    results: list[EpisodeResult] = []
    with tqdm(total=len(seeds), desc=progress, unit="episode", leave=False, disable=progress is None) as bar:
        for start in range(0, len(seeds), width):
            group = seeds[start:start + width]
            results += _lockstep(ctrl, envs[:len(group)], group, record, transitions, bar)
    return results


def _lockstep(ctrl, envs: list, seeds: list[int], record: bool, transitions: bool, bar) -> list[EpisodeResult]:
    n = len(seeds)
    first = [e.reset(seed=s) for e, s in zip(envs, seeds)]
    obs = np.stack([o for o, _ in first])
    ctrl.begin_episodes(envs)
    rewards: list[list[float]] = [[] for _ in range(n)]
    collected, energy = np.zeros(n), np.zeros(n)
    eps = [{"observations": [o], "actions": [], "terminations": [], "truncations": []} for o, _ in first]
    active = np.ones(n, dtype=bool)
    while active.any():
        actions = np.asarray(ctrl.act_batch(obs, active), dtype=np.float32)
        step_rewards = np.zeros(n)
        for i in np.flatnonzero(active):
            obs[i], step_rewards[i], terminated, truncated, info = envs[i].step(actions[i])
            rewards[i].append(step_rewards[i])
            collected[i] += info["collected"]
            energy[i] += info["energy"]
            if transitions:
                for key, value in zip(eps[i], (obs[i].copy(), actions[i], terminated, truncated)):
                    eps[i][key].append(value)
            active[i] = not (terminated or truncated)
            if not active[i]:
                bar.update(1)  # the bar counts finished episodes
        ctrl.observe_batch(step_rewards)
    out = []
    for i, (env, seed) in enumerate(zip(envs, seeds)):
        traj = np.array(env.unwrapped.trajectory) if record else np.zeros((0, 2))
        r = np.asarray(rewards[i])
        arrays = ({**{k: np.asarray(v) for k, v in eps[i].items()}, "rewards": r.astype(np.float32)}
                  if transitions else None)
        out.append(EpisodeResult(seed, float(np.sum(rewards[i])), len(r), float(collected[i]),
                                 first[i][1]["total_data"], float(energy[i]), traj, r, arrays))
    return out


def run_episode(env, policy, seed: int, record: bool = True, transitions: bool = False) -> EpisodeResult:
    """One episode of :func:`run_episodes`."""
    return run_episodes(policy, env, [seed], record=record, transitions=transitions)[0]


def evaluate(policy, env, seeds: Iterable[int], progress: bool = False) -> np.ndarray:
    """Episode returns (MB/J) of ``policy`` on the fixed evaluation ``seeds``, in order."""
    episodes = run_episodes(policy, env, seeds, record=False, progress="evaluate" if progress else None)
    return np.array([e.episode_return for e in episodes])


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

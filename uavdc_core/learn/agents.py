"""The online behaviour agents that collect the offline datasets: SAC and TD3.

The paper trains its offline methods on trajectories collected by online agents (Section V,
Fig. 6 (a): SAC learns a better policy than TD3, so its datasets are better). Here the agents
are SAC and TD3 on :class:`~uavdc_core.sim.env.UAVDataCollectionEnv`, trained by the config's
``backend``: :mod:`uavdc_core.learn.online_rl` ("lean", the default) or stable-baselines3
(:mod:`uavdc_core.learn.sb3_agents`). This module is what both share: the config, the seeds of
training, validation and evaluation, the learning curve, the cache entry.

The slot reward (energy efficiency, eq. 22) is of order 1e-3 MB/J, far below the scale the
algorithms' defaults are tuned for; training therefore sees the reward multiplied by ``reward_scale``
(:class:`ScaledReward`). Every number this module reports (the learning curve, the final
efficiency) and every dataset uses the true reward.

The learning curve evaluates the deterministic policy every ``eval_every`` steps on the fixed
evaluation seeds. Online deep RL here is jumpy from one checkpoint to the next, so with
``keep_best`` the returned agent is the curve checkpoint best on separate *validation* seeds
(from the training seed range, as SB3's ``EvalCallback`` keeps its best model); its final
efficiency is then measured on the evaluation seeds.

A trained agent is a cache entry (:func:`uavdc_core.cache.cached_dir`): the model's zip (the last,
half-budget and selected checkpoints), the learning curve and the wall time. Loading it never retrains.
"""
from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from .. import cache
from ..checks import Checked, choice, flag, integer, number, seq, spec, text
from ..sim.env import UAVDataCollectionEnv
from ..sim.evaluation import evaluate

__all__ = ["ALGOS", "BACKENDS", "BehaviourConfig", "BehaviourAgent", "ScaledReward", "SeededResets", "train_behaviour",
           "load_behaviour", "training_seeds", "validation_seeds", "curve_seeds", "make_behaviour_env"]

ALGOS = ("sac", "td3")
CHECKPOINTS = ("last", "selected")
FEATURES = ("raw", "covered_data")
BACKENDS = ("lean", "sb3")
TRAIN_SEED_STRIDE = 10_000
"""Training episode k of training seed s resets with seed s * TRAIN_SEED_STRIDE + k."""


@dataclass(frozen=True)
class BehaviourConfig(Checked):
    """Knobs of the online behaviour agents (the ``behaviour`` section of a profile)."""

    SECTION = "behaviour"

    total_timesteps: int = spec(300_000, integer(1))
    """Environment steps of online training."""
    reward_scale: float = spec(100.0, number(0, low_open=True))
    """Training reward = reward_scale * slot efficiency (training only; curves use the true reward)."""
    net_arch: tuple[int, ...] = spec((256, 256), seq(integer(1)))
    """Hidden layers of the actor and of each critic."""
    features: str = spec("raw", choice(*FEATURES))
    """Network input: "raw" (the observation) or "covered_data" (it, plus the data left on each
    covered device, coverage x remaining: a product an MLP finds hard to learn)."""
    td3_features: str | None = spec(None, choice(*FEATURES, optional=True))
    """TD3's network input if it differs from ``features`` (None: ``features``)."""
    learning_rate: float = spec(3e-4, number(0, low_open=True))
    """Adam learning rate of actor and critics."""
    batch_size: int = spec(256, integer(1))
    """Minibatch size of each gradient step."""
    buffer_size: int = spec(300_000, integer(1))
    """Replay buffer capacity, transitions."""
    learning_starts: int = spec(5_000, integer(0))
    """Random-action steps before the first update."""
    train_freq: int = spec(4, integer(1))
    """Environment steps between update phases."""
    gradient_steps: int = spec(2, integer(1))
    """Gradient steps per update phase."""
    gamma: float = spec(0.99, number(0, 1, high_open=True))
    """Discount factor."""
    tau: float = spec(0.005, number(0, low_open=True))
    """Polyak coefficient of the target networks (eq. 26's form)."""
    ent_coef: str | float = "auto"
    """SAC entropy coefficient: a float, or "auto" / "auto_<init>" to tune it."""
    target_entropy: str | float = "auto"
    """SAC target entropy: "auto" (= -action_dim) or a float."""
    td3_sigma: float = spec(0.1, number(0))
    """TD3 Gaussian exploration noise (std, in action units) during training."""
    td3_noise: str = spec("normal", choice("normal", "ou"))
    """TD3 exploration noise: "normal" (i.i.d. Gaussian) or "ou" (Ornstein-Uhlenbeck, correlated in time)."""
    td3_policy_delay: int = spec(2, integer(1))
    """TD3 actor update delay."""
    td3_gamma: float | None = spec(None, number(0, 1, high_open=True, optional=True))
    """TD3's discount factor if it differs from ``gamma`` (None: ``gamma``)."""
    td3_reward_scale: float | None = spec(None, number(0, low_open=True, optional=True))
    """TD3's training reward scale if it differs from ``reward_scale`` (None: ``reward_scale``)."""
    eval_every: int = spec(10_000, integer(1))
    """Environment steps between learning-curve evaluations."""
    eval_episodes: int = spec(5, integer(1))
    """Episodes per learning-curve point (the first of the fixed evaluation seeds)."""
    keep_best: bool = spec(True, flag())
    """Also keep the curve checkpoint best on the validation seeds, to collect the datasets with
    (the agent as a compared method is always its last checkpoint)."""
    val_episodes: int = spec(5, integer(1))
    """Validation episodes per curve point for ``keep_best`` (training-range seeds, not evaluation)."""
    backend: str = spec("lean", choice(*BACKENDS))
    """"lean" (:mod:`uavdc_core.learn.online_rl`: the same algorithms, a SAC update of the cpu profile
    3.5 ms against SB3's ~7, an agent 1.3-1.6x cheaper) or "sb3" (stable-baselines3's SAC and TD3,
    :mod:`uavdc_core.learn.sb3_agents`)."""
    device: str = spec("cpu", text())
    """torch device of an SB3 model ("cpu", "cuda", "auto"; the lean backend trains on the CPU):
    small MLPs are often fastest there."""
    torch_threads: int = spec(1, integer(1))
    """torch intra-op threads while training (small nets: one thread is fastest and leaves cores free)."""

    def check_together(self) -> None:
        ent = self.ent_coef
        auto_init = isinstance(ent, str) and ent.startswith("auto_")
        if (isinstance(ent, str) and not ent.startswith("auto")) or (auto_init and not _positive(ent[5:])) \
                or (not isinstance(ent, str) and not ent >= 0):  # SB3's forms
            raise ValueError(f"{self.field_name('ent_coef')} must be a number >= 0, 'auto' or 'auto_<init>' "
                             f"with <init> > 0, got {ent!r}")
        if self.backend == "lean" and len(set(self.net_arch)) != 1:
            raise ValueError(f"{self.field_name('net_arch')} must repeat one width for the lean backend "
                             f"(its twin critics are one batched network), got {list(self.net_arch)}")

    def gamma_of(self, algo: str) -> float:
        """The discount factor ``algo`` trains with."""
        return self.td3_gamma if algo == "td3" and self.td3_gamma is not None else self.gamma

    def reward_scale_of(self, algo: str) -> float:
        """The training reward scale of ``algo``."""
        return self.td3_reward_scale if algo == "td3" and self.td3_reward_scale is not None \
            else self.reward_scale

    def features_of(self, algo: str) -> str:
        """The network input of ``algo``."""
        return self.td3_features if algo == "td3" and self.td3_features is not None else self.features

    def for_algo(self, algo: str) -> dict[str, Any]:
        """The fields that determine ``algo``'s agent (the other algorithm's knobs left out, so
        tuning TD3 does not invalidate a cached SAC agent)."""
        other = ALGO_ONLY["td3" if _check_algo(algo) == "sac" else "sac"]
        return {k: v for k, v in self.to_dict().items() if k not in other}


def _positive(text: str) -> bool:
    try:
        return float(text) > 0
    except ValueError:
        return False


ALGO_ONLY = {"sac": ("ent_coef", "target_entropy"),
             "td3": ("td3_sigma", "td3_noise", "td3_policy_delay", "td3_gamma", "td3_reward_scale",
                     "td3_features")}
"""Fields of :class:`BehaviourConfig` that only one algorithm reads."""


class ScaledReward(gym.RewardWrapper):
    """Multiplies the reward by ``scale``: used for training only, never for data or evaluation."""

    def __init__(self, env: gym.Env, scale: float):
        super().__init__(env)
        self.scale = float(scale)

    def reward(self, reward: float) -> float:
        return self.scale * float(reward)


class SeededResets(gym.Wrapper):
    """Resets episode k with seed ``first_seed + k``: training episodes are reproducible and,
    being far below the evaluation ``seed_base``, disjoint from the evaluation episodes."""

    def __init__(self, env: gym.Env, first_seed: int):
        super().__init__(env)
        self.next_seed = int(first_seed)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        # SB3 passes its own seed on the first reset; our explicit sequence overrides it.
        obs, info = self.env.reset(seed=self.next_seed, options=options)
        info = dict(info, episode_seed=self.next_seed)
        self.next_seed += 1
        return obs, info


def training_seeds(seed: int, episodes: int) -> list[int]:
    """The reset seeds of the first ``episodes`` training episodes of training seed ``seed``."""
    return [seed * TRAIN_SEED_STRIDE + k for k in range(episodes)]


def validation_seeds(seed: int, episodes: int) -> list[int]:
    """Checkpoint-selection seeds: the top of training seed ``seed``'s range (training never gets there)."""
    top = (seed + 1) * TRAIN_SEED_STRIDE
    return list(range(top - episodes, top))


def curve_seeds(profile, cfg: BehaviourConfig) -> list[int]:
    """The learning-curve episode seeds: the first ``eval_episodes`` fixed evaluation seeds."""
    return [profile.evaluation.seed_base + i for i in range(cfg.eval_episodes)]


def make_behaviour_env(profile) -> UAVDataCollectionEnv:
    """The profile's environment (its system, its fixed layout), with the true reward."""
    return UAVDataCollectionEnv(profile.system, layout_seed=profile.evaluation.layout_seed)


@dataclass
class BehaviourAgent:
    """A trained behaviour agent, as loaded from its cache entry."""

    algo: str
    """"sac" or "td3"."""
    model: Any
    """The trained model (``predict(obs, deterministic=...)``): an :class:`~uavdc_core.learn.online_rl.OffPolicyAgent`
    or, with ``backend: sb3``, an SB3 model."""
    curve: dict[str, np.ndarray]
    """Learning curve: ``steps`` (env steps), ``mean_return`` and ``returns`` (MB/J, true reward)."""
    wall_s: float
    """Wall time of training (learning-curve evaluations included), seconds."""
    cache_key: str
    """Name of the cache entry folder."""
    config: BehaviourConfig
    """The knobs it was trained with."""
    seed: int
    """Training seed."""
    final_returns: np.ndarray
    """Returns (MB/J) of the returned (selected) deterministic policy on the profile's evaluation seeds."""
    selected_steps: int
    """Env steps of the loaded checkpoint."""
    path: Path
    """The cache entry folder."""

    @property
    def final_efficiency(self) -> float:
        """Mean of :attr:`final_returns`: the agent's energy efficiency, MB/J."""
        return float(np.mean(self.final_returns))

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """SB3's ``predict``, so the agent itself is a policy for :func:`evaluation.evaluate`."""
        return self.model.predict(obs, state=state, episode_start=episode_start,
                                  deterministic=deterministic)


def _check_algo(algo: str) -> str:
    if algo not in ALGOS:
        raise ValueError(f"algo must be one of {ALGOS}, got {algo!r}")
    return algo


def _load_model(algo: str, backend: str, path: Path):
    if backend == "sb3":
        from .sb3_agents import load_model
        return load_model(algo, path)
    from .online_rl import OffPolicyAgent
    return OffPolicyAgent.load(path)


class _Curve:
    """The learning curve and the checkpoints a run keeps, as hooks either backend calls: the
    deterministic policy evaluated at 0, every ``eval_every`` env steps and at the end; the state of
    the half-budget step (the budget check's); the curve point best on the validation seeds."""

    def __init__(self, cfg: BehaviourConfig, eval_env: gym.Env, seeds: list[int], val_seeds: list[int]):
        from tqdm.auto import tqdm

        self.cfg, self.eval_env, self.seeds, self.val_seeds = cfg, eval_env, seeds, val_seeds
        self.points: list[dict] = []
        self.best: dict[str, Any] = {}
        self.bar = tqdm(total=cfg.total_timesteps, desc="behaviour", unit="step", leave=False)

    def evaluate(self, model, steps: int) -> None:
        point = {"steps": int(steps), "returns": evaluate(model, self.eval_env, self.seeds).tolist()}
        if self.cfg.keep_best:
            point["val_return"] = float(evaluate(model, self.eval_env, self.val_seeds).mean())
            if point["val_return"] > self.best.get("val_return", -np.inf):
                self.best.update(val_return=point["val_return"], steps=point["steps"],
                                 state=copy.deepcopy(model.policy.state_dict()))
        self.points.append(point)
        self.bar.set_postfix(eval=f"{np.mean(point['returns']):.3f}", refresh=False)

    def start(self, model) -> None:
        self.evaluate(model, 0)

    def step(self, model, steps: int) -> None:
        self.bar.update(1)
        if steps % self.cfg.eval_every == 0:
            self.evaluate(model, steps)
        if steps == self.cfg.total_timesteps // 2:
            self.best["half"] = copy.deepcopy(model.policy.state_dict())

    def end(self, model, steps: int) -> None:
        if self.points[-1]["steps"] != steps:
            self.evaluate(model, steps)
        self.bar.close()


def _learn(algo: str, cfg: BehaviourConfig, train_env: gym.Env, seed: int, curve: _Curve):
    """The trained model of the config's backend, the curve's hooks called as it goes."""
    if cfg.backend == "sb3":
        from .sb3_agents import build_model, curve_callback
        model = build_model(algo, cfg, train_env, seed)
        return model.learn(cfg.total_timesteps, callback=curve_callback(curve))
    from .online_rl import AGENT_CLASSES
    model = AGENT_CLASSES[algo](cfg, train_env.observation_space.shape[0], train_env.action_space.shape[0], seed)
    curve.start(model)
    model.learn(train_env, cfg.total_timesteps, on_step=lambda m: curve.step(m, m.num_timesteps))
    curve.end(model, model.num_timesteps)
    return model


def _train(profile, algo: str, cfg: BehaviourConfig, seed: int, folder: Path) -> None:
    import torch

    system_env = make_behaviour_env(profile)
    train_env = SeededResets(ScaledReward(make_behaviour_env(profile), cfg.reward_scale_of(algo)),
                             first_seed=training_seeds(seed, 1)[0])
    val_seeds = validation_seeds(seed, cfg.val_episodes)
    threads = torch.get_num_threads()
    torch.set_num_threads(cfg.torch_threads)
    try:
        start = time.perf_counter()
        curve = _Curve(cfg, system_env, curve_seeds(profile, cfg), val_seeds)
        model = _learn(algo, cfg, train_env, seed, curve)
        wall = time.perf_counter() - start
        points, best = curve.points, curve.best
        # The method "SAC"/"TD3" of the comparison is the last checkpoint; the validation-selected
        # one (keep_best) is only the data-collection policy of the offline datasets.
        final = evaluate(model, system_env, profile.evaluation.seeds)
        model.save(folder / "model.zip")
        if "half" in best:
            last_state = copy.deepcopy(model.policy.state_dict())
            model.policy.load_state_dict(best["half"])
            model.save(folder / "model_half.zip")
            model.policy.load_state_dict(last_state)
        selected = final
        if cfg.keep_best:
            model.policy.load_state_dict(best["state"])
            model.save(folder / "model_selected.zip")
            selected = evaluate(model, system_env, profile.evaluation.seeds)
    finally:
        torch.set_num_threads(threads)
    episodes = train_env.next_seed - training_seeds(seed, 1)[0]
    if training_seeds(seed, episodes)[-1] >= min(profile.evaluation.seed_base, val_seeds[0]):
        raise ValueError(f"training used {episodes} episodes: their seeds would reach the evaluation "
                         f"seeds or the next training seed's range; lower total_timesteps")
    steps = np.array([p["steps"] for p in points], dtype=np.int64)
    returns = np.array([p["returns"] for p in points], dtype=float)
    np.savez(folder / "curve.npz", steps=steps, returns=returns, mean_return=returns.mean(axis=1),
             val_return=np.array([p.get("val_return", np.nan) for p in points], dtype=float))
    (folder / "result.json").write_text(json.dumps({
        "algo": algo, "seed": seed, "wall_s": wall, "steps_per_s": cfg.total_timesteps / wall,
        "training_episodes": episodes, "final_returns": final.tolist(),
        "final_efficiency": float(final.mean()), "eval_seeds": list(profile.evaluation.seeds),
        "selected_returns": selected.tolist(),
        "selected_steps": best.get("steps", int(steps[-1])), "validation_seeds": val_seeds,
        "val_returns": [p.get("val_return") for p in points],
        "curve": {"steps": steps.tolist(), "mean_return": returns.mean(axis=1).tolist()},
        "config": cfg.to_dict(),
    }, indent=1))


def _entry_config(profile, algo: str, cfg: BehaviourConfig, seed: int) -> dict[str, Any]:
    return {"system": profile.system.to_dict(), "behaviour": cfg.for_algo(algo), "algo": algo,
            "layout_seed": profile.evaluation.layout_seed, "seed": int(seed),
            "eval_seeds": list(profile.evaluation.seeds), "seed_base": profile.evaluation.seed_base}


def behaviour_key(profile, algo: str, seed: int = 0) -> str:
    """The cache key of a behaviour agent, computed from its inputs alone (nothing is loaded or
    trained): the datasets it collects and the jobs that use it are keyed by it."""
    from ..profiles import load_profile

    profile = load_profile(profile)
    cfg = profile.section("behaviour", BehaviourConfig, variant=algo)
    return cache.entry_key(f"behaviour-{_check_algo(algo)}", _entry_config(profile, algo, cfg, _check_seed(seed)),
                           cache.code_version([__name__]))


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    return int(seed)


def train_behaviour(profile, algo: str, seed: int = 0, checkpoint: str = "last") -> BehaviourAgent:
    """Train (or load from the cache) the ``algo`` behaviour agent of a profile.

    :param profile: a :class:`~uavdc_core.profiles.Profile` or a profile name.
    :param algo: ``"sac"`` or ``"td3"``.
    :param seed: training seed (network init, exploration, training episodes).
    :param checkpoint: ``"last"`` (default; the method SAC/TD3 of every comparison),
        or ``"selected"`` (best on validation seeds; what collects the datasets). The half-budget
        checkpoint of the budget check is the compared method's (:func:`load_job`).
    :return: the trained agent, its learning curve and its wall time.
    """
    from ..profiles import load_profile

    _check_algo(algo)
    seed = _check_seed(seed)
    profile = load_profile(profile)
    cfg = profile.section("behaviour", BehaviourConfig, variant=algo)
    entry = cache.cached_dir(f"behaviour-{algo}", _entry_config(profile, algo, cfg, seed),
                             lambda folder: _train(profile, algo, cfg, seed, folder), code=[__name__])
    return load_behaviour(entry, checkpoint)


def load_behaviour(entry: str | Path, checkpoint: str = "last") -> BehaviourAgent:
    """Load a trained agent from its cache entry folder (no training).

    :param checkpoint: ``"last"`` (the method of the comparison) or ``"selected"`` (the checkpoint
        best on the validation seeds, which collects the datasets; the last one without keep_best).
    """
    if checkpoint not in CHECKPOINTS:
        raise ValueError(f"checkpoint must be one of {CHECKPOINTS}, got {checkpoint!r}")
    entry = Path(entry)
    result = json.loads((entry / "result.json").read_text())
    use_selected = checkpoint == "selected" and (entry / "model_selected.zip").is_file()
    curve_npz = np.load(entry / "curve.npz")
    curve = {k: curve_npz[k] for k in curve_npz.files}
    cfg_dict = dict(result["config"])
    cfg_dict.setdefault("backend", "sb3")  # entries from before the lean backend are SB3's
    model = _load_model(result["algo"], cfg_dict["backend"],
                        entry / ("model_selected.zip" if use_selected else "model.zip"))
    cfg_dict["net_arch"] = tuple(cfg_dict["net_arch"])
    return BehaviourAgent(algo=result["algo"], model=model, curve=curve, wall_s=float(result["wall_s"]),
                          cache_key=entry.name, config=BehaviourConfig(**cfg_dict), seed=int(result["seed"]),
                          final_returns=np.asarray(result["selected_returns" if use_selected else "final_returns"]),
                          selected_steps=int(result["selected_steps"] if use_selected else result["curve"]["steps"][-1]),
                          path=entry)


# -- the learner interface of the experiments (uavdc_core.pipeline.experiments.LEARNERS) ---------------------
def train_job(method: str, cfg: BehaviourConfig, inputs, folder: Path) -> dict[str, Any]:
    """SAC or TD3 as a compared method: the behaviour agent of ``inputs.seed`` (trained, or found
    in the cache, where it is also what collects the datasets), its last and half-budget
    checkpoints copied into ``folder`` so the job's entry stands on its own."""
    import shutil

    agent = train_behaviour(inputs.profile, method, seed=inputs.seed)
    for name in ("model.zip", "model_half.zip"):
        if (agent.path / name).is_file():
            shutil.copy(agent.path / name, folder / name)
    (folder / "algo.txt").write_text(method)
    (folder / "backend.txt").write_text(agent.config.backend)
    n = int(sum(p.numel() for p in agent.model.policy.parameters()))
    return {"wall_s": agent.wall_s, "n_trainable": n, "n_total": n,
            "curve": {"steps": agent.curve["steps"].tolist(), "returns": agent.curve["mean_return"].tolist()},
            "log": {}, "info": {"behaviour_key": agent.cache_key}}


def load_job(folder: Path, checkpoint: str = "last"):
    """The model of a :func:`train_job` entry (``checkpoint`` "last" or "half")."""
    from ..checks import checkpoint_file
    path = checkpoint_file(folder, checkpoint, {"last": "model.zip", "half": "model_half.zip"})
    backend = folder / "backend.txt"
    return _load_model((folder / "algo.txt").read_text(), backend.read_text() if backend.is_file() else "sb3", path)

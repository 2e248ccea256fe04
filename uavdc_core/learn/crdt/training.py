"""Algorithm 2's loop: sample segments, update, repeat for ``cfg.steps`` steps.

What happens around the steps -- the averaged weights, the learning curve, the budget check's
half-budget checkpoint, a report of the step time -- are callbacks (:class:`Callback`), so a
script that needs another hook (a probe of several averages, a benchmark) passes its own instead of
copying the loop. Callbacks read the model; none changes the training's arithmetic or its random
draws, except :class:`AveragedWeights`, which installs the average at the end.
"""
from __future__ import annotations

import time
from contextlib import nullcontext
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ...data.offline_data import OfflineDataset
from .averaging import WeightAverage
from .checkpoint import TrainedDT, trainable_state
from .config import DTConfig, dt_method
from .control import DTController
from .learner import LOG_KEYS, WARMUP_KEY, CRDTLearner
from .segments import returns_to_go, sample_segments

__all__ = ["Run", "Callback", "AveragedWeights", "StepTimeReport", "LearningCurve", "HalfCheckpoint",
           "prepare", "train_dt", "episode_horizon"]


@dataclass
class Run:
    """A training run in progress, as callbacks see it."""

    learner: CRDTLearner
    trained: TrainedDT
    dataset: OfflineDataset
    average: WeightAverage | None = None
    """The averaged weights, where :class:`AveragedWeights` keeps them: what the run reports."""
    eval_s: float = 0.0
    """Seconds spent evaluating (left out of the training's wall time)."""
    step_started: float = 0.0
    log: dict[str, list[float]] = field(default_factory=dict)

    @property
    def cfg(self) -> DTConfig:
        return self.learner.cfg

    def reported(self):
        """A context in which the model holds the weights the run reports (the average, if any)."""
        return self.average.swapped() if self.average else nullcontext()


class Callback:
    """A hook of :func:`train_dt`: ``on_start`` before the first step, ``on_step`` after each update
    (1-based ``step``), ``on_end`` after the last."""

    def on_start(self, run: Run) -> None:
        pass

    def on_step(self, run: Run, step: int) -> None:
        pass

    def on_end(self, run: Run) -> None:
        pass


class AveragedWeights(Callback):
    """``cfg.ema``: Polyak averaging of the trainable weights; the curve, the half-budget checkpoint
    and the saved model hold the average."""

    def __init__(self, decay: float):
        self.decay = decay

    def on_start(self, run: Run) -> None:
        run.average = WeightAverage(run.learner.model, self.decay)

    def on_step(self, run: Run, step: int) -> None:
        run.average.update()

    def on_end(self, run: Run) -> None:
        run.average.install()


class StepTimeReport(Callback):
    """Say once per process how long a training step takes against what the plan assumed, so that a
    machine much slower than planned shows in the first minute, not after an hour. The second step
    is timed: the first also pays for one-off set-up."""

    reported = False

    def __init__(self, estimate_s: float):
        self.estimate_s = estimate_s

    def on_step(self, run: Run, step: int) -> None:
        if step != 2 or StepTimeReport.reported:
            return
        StepTimeReport.reported = True
        from ...provenance import cpu_family
        seconds = time.perf_counter() - run.step_started
        ratio = seconds / max(self.estimate_s, 1e-9)
        verdict = f" -- {ratio:.1f}x slower than planned" if ratio > 1.5 else ""
        print(f"[{run.learner.method}] a training step takes {seconds:.2f} s here ({cpu_family()}, "
              f"{run.cfg.precision}); the plan assumed {self.estimate_s:.2f} s{verdict}", flush=True)


class LearningCurve(Callback):
    """``eval_fn(controller)`` every ``cfg.eval_every`` steps and after the last: ``trained.curve``."""

    def __init__(self, eval_fn: Callable[[DTController], float]):
        self.eval_fn = eval_fn

    def on_step(self, run: Run, step: int) -> None:
        every = run.cfg.eval_every
        if every and step % every == 0 and step != run.cfg.steps:
            self.evaluate(run, step)

    def on_end(self, run: Run) -> None:
        self.evaluate(run, run.cfg.steps)

    def evaluate(self, run: Run, step: int) -> None:
        t = time.perf_counter()
        model = run.learner.model
        model.eval()
        with run.reported():
            run.trained.curve.append((step, float(self.eval_fn(run.trained.controller()))))
        model.train()
        run.eval_s += time.perf_counter() - t


class HalfCheckpoint(Callback):
    """The budget check's checkpoint: the reported weights at half the steps (``trained.half_state``)."""

    def on_step(self, run: Run, step: int) -> None:
        if step == run.cfg.steps // 2:
            with run.reported():
                run.trained.half_state = {k: v.clone() for k, v in trainable_state(run.learner.model).items()}


def episode_horizon(data: OfflineDataset, horizon: int | None = None) -> int:
    """The episode horizon T (the time embedding's size): ``horizon``, else the dataset's system
    metadata, else its longest episode."""
    if horizon is not None:
        return int(horizon)
    system = data.metadata.get("system") or {}
    if isinstance(system, dict) and "horizon" in system:
        return int(system["horizon"])
    return int(data.lengths.max())


def prepare(method: str, dataset: OfflineDataset, cfg: DTConfig | None = None, seed: int = 0,
            horizon: int | None = None) -> Run:
    """Algorithm 2, lines 1-3: the networks of a run (built and frozen as the method says), before
    its first step; the critics' warm-up (departure ``critic_warmup``) runs here."""
    dt_method(method)
    cfg = cfg or DTConfig()
    if not isinstance(dataset, OfflineDataset):
        raise ValueError(f"dataset must be an OfflineDataset, got {type(dataset).__name__}")
    obs_dim, act_dim, T = dataset.obs_dim, dataset.act_dim, episode_horizon(dataset, horizon)
    returns = dataset.returns
    rtg_scale = float(cfg.rtg_scale or max(float(np.abs(returns).max()), 1e-6))
    target_return = float(cfg.target_return if cfg.target_return is not None else returns.max())
    learner = CRDTLearner(method, cfg, obs_dim, act_dim, T, rtg_scale, seed)
    trained = TrainedDT(method, cfg, learner.model, learner.critics, obs_dim, act_dim, T, rtg_scale,
                        target_return, seed)
    run = Run(learner, trained, dataset, log={"step": [], **{k: [] for k in LOG_KEYS}})
    if learner.regularised and cfg.critic_warmup:  # its own random stream: the segments stay LLM-DT's
        run.log[WARMUP_KEY] = learner.warm_up_critics(dataset, np.random.default_rng([seed, 1]))
    return run


def train_dt(method: str, dataset: OfflineDataset, cfg: DTConfig | None = None, seed: int = 0, *,
             horizon: int | None = None, eval_fn: Callable[[DTController], float] | None = None,
             progress: bool = False, step_estimate_s: float | None = None,
             callbacks: Sequence[Callback] = ()) -> TrainedDT:
    """Train one of the three decision transformers on an offline dataset (Algorithm 2).

    :param method: ``"dt"``, ``"llm_dt"`` or ``"llm_crdt"``.
    :param dataset: the offline trajectories D (a view: only its episodes are sampled).
    :param cfg: the ``dt`` section of a profile (default: the paper's values).
    :param seed: seeds every random initialisation and the segment sampler.
    :param horizon: the episode horizon T (:func:`episode_horizon`).
    :param eval_fn: ``eval_fn(controller) -> float`` every ``cfg.eval_every`` steps and after the last
        step (:class:`LearningCurve`). The last model is returned, never the best of the curve.
    :param step_estimate_s: the seconds a step was planned to take (:class:`StepTimeReport`).
    :param callbacks: more hooks, called after the built-in ones.
    :return: the trained model (with ``cfg.ema``: its averaged weights); ``log`` holds one entry per
        step of ``step`` and :data:`~.learner.LOG_KEYS` (NaN where a method has no critic).
    """
    t0 = time.perf_counter()
    run = prepare(method, dataset, cfg, seed, horizon)
    cfg, learner = run.cfg, run.learner
    hooks = [AveragedWeights(cfg.ema)] if cfg.ema else []
    hooks += [StepTimeReport(step_estimate_s)] if step_estimate_s else []
    hooks += [LearningCurve(eval_fn)] if eval_fn is not None else []
    hooks += [HalfCheckpoint(), *callbacks]
    for hook in hooks:
        hook.on_start(run)
    rng, rtg = np.random.default_rng(seed), returns_to_go(dataset)
    steps = range(1, cfg.steps + 1)
    if progress:
        from tqdm.auto import tqdm
        steps = tqdm(steps, desc=f"{method} seed {seed}", leave=False)
    for step in steps:
        run.step_started = time.perf_counter()
        row = learner.update(learner.batch(sample_segments(dataset, rtg, cfg.batch_size, cfg.context_len, rng)))
        run.log["step"].append(step)
        for k in LOG_KEYS:
            run.log[k].append(row[k])
        for hook in hooks:
            hook.on_step(run, step)
    for hook in hooks:
        hook.on_end(run)
    learner.model.eval()
    run.trained.log = run.log
    run.trained.wall_s = time.perf_counter() - t0 - run.eval_s  # building + training, evaluation excluded
    return run.trained

"""DT, LLM-DT and LLM-CRDT: training (Algorithm 2) and inference (Algorithm 3), in the paper's order.

* :mod:`.config` -- :class:`DTConfig` (Section V's knobs) and the three registered methods;
* :mod:`.segments` -- Algorithm 2, lines 5-8: segments of K steps and the n-step TD targets (eq. 23);
* :mod:`.build` -- the DT of Fig. 3 around its backbone, and the twin critics;
* :mod:`.learner` -- one update, lines 7-12: eqs. (23), (24), (25) and (26) in the algorithm's order;
* :mod:`.training` -- the loop and its callbacks (averaged weights, curve, half-budget checkpoint);
* :mod:`.averaging` -- Polyak averaging of the trainable weights;
* :mod:`.control` -- Algorithm 3's controller, Q-guided inference beyond the paper, and the critic-greedy probe;
* :mod:`.checkpoint` -- :class:`TrainedDT`, save and load;
* :mod:`.parameters` -- parameter counts (Table II);
* :mod:`.jobs` -- ``train_job`` / ``load_job``, the interface of the experiments.

The three methods:

* ``"dt"`` -- the decision transformer with a randomly initialised backbone of the same
  architecture, every parameter trained, DT loss only;
* ``"llm_dt"`` -- a pre-trained causal LM, frozen and adapted with LoRA, DT loss only;
* ``"llm_crdt"`` -- ``llm_dt`` plus critic regularisation: twin critics learn n-step TD targets
  inside the context window (eqs. 23-24) and the DT loss subtracts lambda Q_phi1(s_i, a^_i)
  (eq. 25); target critics and a target DT follow by soft updates (eq. 26).

One "epoch" of the paper (1000 of them) is read as one pass over the trajectories: E / B
batches (1000 / 128, i.e. 8), hence the paper profile's 8000 steps.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # a facade: its modules decide results (see cache.code_version)

from .averaging import WeightAverage
from .build import TOKEN_EMBEDDINGS, build_critics, build_dt, critic_autocast
from .checkpoint import TrainedDT, trainable_state
from .config import DT_METHODS, LAM_MODES, METHODS, DTConfig, DTMethod, dt_method
from .control import DEFAULT_FACTORS, UNIFORM, CriticGreedyController, DTController, QGuidedController
from .jobs import load_job, train_job
from .learner import LOG_KEYS, WARMUP_KEY, CRDTLearner
from .parameters import count_parameters, parameter_counts
from .segments import discounted_returns, masked_mean, n_step_td_targets, returns_to_go, sample_segments
from .training import (AveragedWeights, Callback, HalfCheckpoint, LearningCurve, Run, StepTimeReport,
                       prepare, train_dt)

__all__ = ["METHODS", "DT_METHODS", "DTMethod", "dt_method", "LAM_MODES", "LOG_KEYS", "WARMUP_KEY", "DTConfig",
           "TrainedDT", "DTController", "QGuidedController", "DEFAULT_FACTORS", "CriticGreedyController", "UNIFORM", "CRDTLearner", "WeightAverage",
           "train_dt", "prepare", "Run", "Callback", "AveragedWeights", "StepTimeReport", "LearningCurve",
           "HalfCheckpoint", "TOKEN_EMBEDDINGS", "build_dt", "build_critics", "critic_autocast", "trainable_state",
           "sample_segments", "returns_to_go", "discounted_returns", "n_step_td_targets", "masked_mean",
           "count_parameters", "parameter_counts", "train_job", "load_job"]

"""uavdc_core: the simulator, the optimal scheduler, the datasets and the decision transformers of
"Large Language Model-Empowered Decision Transformer for UAV-Enabled Data Collection" (LLM-CRDT).

Modules (one concept each): ``config`` (Table I), ``physics`` (Section II), ``allocator``
(Algorithm 1), ``env`` (the MDP of Section III-B), ``policies`` (reference policies and the
ceiling), ``evaluation`` (the shared protocol), ``agents`` (SAC/TD3 behaviour agents),
``datasets`` (offline datasets, Minari), ``networks`` and ``baselines`` (BC, TD3+BC, SAC-N),
``backbones``, ``dt`` and ``crdt`` (DT, LLM-DT, LLM-CRDT: Algorithms 2 and 3), ``experiments``
and ``studies`` (cached jobs behind every figure), ``claims``, ``profiles``, ``cache``,
``results``, ``checks`` and ``plotting``.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import gymnasium as _gym

from .allocator import allocate, edge_weights, schedule
from .config import SystemConfig
from .env import ENV_ID, UAVDataCollectionEnv
from .evaluation import evaluate, mean_ci, run_episode
from .physics import achievable_rate, channel_gain, los_probability, propulsion_power
from .policies import HoverPlanner, RandomPolicy, energy_efficiency_upper_bound
from .profiles import load_profile

__all__ = ["SystemConfig", "UAVDataCollectionEnv", "ENV_ID", "allocate", "edge_weights", "schedule",
           "propulsion_power", "los_probability", "channel_gain", "achievable_rate", "evaluate",
           "run_episode", "mean_ci", "HoverPlanner", "RandomPolicy", "energy_efficiency_upper_bound",
           "load_profile", "DTConfig", "TrainedDT", "count_parameters", "train_dt"]

# The decision transformers pull in torch and transformers (seconds): they load on first use, so
# `import uavdc_core` stays cheap for the pages and scripts that never touch them.
_LAZY = {"DTConfig", "TrainedDT", "count_parameters", "train_dt"}


def __getattr__(name: str):
    if name in _LAZY:
        from . import crdt
        return getattr(crdt, name)
    raise AttributeError(f"module 'uavdc_core' has no attribute {name!r}")


if ENV_ID not in _gym.registry:
    _gym.register(id=ENV_ID, entry_point="uavdc_core.env:UAVDataCollectionEnv")

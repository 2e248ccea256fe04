"""uavdc_core: the simulator, the optimal scheduler, the datasets and the decision transformers of
"Large Language Model-Empowered Decision Transformer for UAV-Enabled Data Collection" (LLM-CRDT).

Folders are layers, imports point down them: ``checks`` and ``cache`` (the foundation), ``sim``
(Table I, physics, Algorithm 1, the MDP, reference policies, the one episode loop), ``profiles``,
``data`` (the offline-dataset container, collection, Minari), ``learn`` (behaviour agents, the MLP
baselines, backbones, DT / LLM-DT / LLM-CRDT), ``pipeline`` (cached jobs, studies, the job graph, the
``uavdc`` command) and ``report`` (the paper's numbers, results, claims, figures).
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import gymnasium as _gym

from .sim.allocator import allocate, edge_weights, schedule
from .sim.config import SystemConfig
from .sim.env import ENV_ID, UAVDataCollectionEnv
from .sim.evaluation import evaluate, mean_ci, run_episode
from .sim.physics import achievable_rate, channel_gain, los_probability, propulsion_power
from .sim.policies import HoverPlanner, RandomPolicy, energy_efficiency_upper_bound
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
        from .learn import crdt
        return getattr(crdt, name)
    raise AttributeError(f"module 'uavdc_core' has no attribute {name!r}")


if ENV_ID not in _gym.registry:
    _gym.register(id=ENV_ID, entry_point="uavdc_core.sim.env:UAVDataCollectionEnv")

"""The behaviour agents on stable-baselines3 (``behaviour.backend: sb3``): SB3's SAC and TD3 with
the profile's knobs, the ``covered_data`` features as an SB3 features extractor, and the learning
curve's hooks as SB3 callbacks. :mod:`uavdc_core.learn.online_rl` is the default backend; this one
stays for the SB3 agents a reader knows, and as the reference ``benchmarks/bench_agents.py`` times."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

__all__ = ["build_model", "load_model", "curve_callback"]


def _covered_data_extractor():
    from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

    from .online_rl import covered_data, feature_dim

    class CoveredDataExtractor(BaseFeaturesExtractor):
        """:func:`~uavdc_core.learn.online_rl.covered_data` as SB3's features extractor."""

        def __init__(self, observation_space: gym.spaces.Box):
            super().__init__(observation_space, features_dim=feature_dim(observation_space.shape[0], "covered_data"))

        def forward(self, obs):
            return covered_data(obs)  # (B, 2 + 3N)

    return CoveredDataExtractor


def _model_class(algo: str):
    from stable_baselines3 import SAC, TD3
    return {"sac": SAC, "td3": TD3}[algo]


def build_model(algo: str, cfg, env: gym.Env, seed: int):
    """SB3's ``algo`` model on ``env`` with the config's knobs."""
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    # Adam's multi-tensor step: the per-tensor loop's arithmetic in fewer kernel calls, which is
    # what these small networks' updates are bound by.
    policy_kwargs: dict[str, Any] = {"net_arch": list(cfg.net_arch), "optimizer_kwargs": {"foreach": True}}
    if cfg.features_of(algo) == "covered_data":
        policy_kwargs["features_extractor_class"] = _covered_data_extractor()
    common = dict(learning_rate=cfg.learning_rate, buffer_size=cfg.buffer_size,
                  learning_starts=cfg.learning_starts, batch_size=cfg.batch_size, tau=cfg.tau,
                  gamma=cfg.gamma_of(algo), train_freq=cfg.train_freq, gradient_steps=cfg.gradient_steps,
                  policy_kwargs=policy_kwargs, seed=seed, device=cfg.device, verbose=0)
    if algo == "sac":
        return _model_class(algo)("MlpPolicy", env, ent_coef=cfg.ent_coef,
                                  target_entropy=cfg.target_entropy, **common)
    n = env.action_space.shape[0]
    noise_cls = NormalActionNoise if cfg.td3_noise == "normal" else OrnsteinUhlenbeckActionNoise
    noise = noise_cls(np.zeros(n), cfg.td3_sigma * np.ones(n))
    return _model_class(algo)("MlpPolicy", env, action_noise=noise, policy_delay=cfg.td3_policy_delay,
                              **common)


def load_model(algo: str, path: Path):
    """A saved SB3 model, on the CPU."""
    return _model_class(algo).load(path, device="cpu")


def curve_callback(hooks):
    """``hooks`` (start(model), step(model, steps), end(model, steps)) as an SB3 callback."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Hooks(BaseCallback):
        def _on_training_start(self) -> None:
            hooks.start(self.model)

        def _on_step(self) -> bool:
            hooks.step(self.model, int(self.num_timesteps))
            return True

        def _on_training_end(self) -> None:
            hooks.end(self.model, int(self.num_timesteps))

    return Hooks()

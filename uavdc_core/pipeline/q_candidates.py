"""Why Q-guided inference flies as Algorithm 3 does: how far apart its candidates lie.

:class:`~uavdc_core.learn.crdt.QGuidedController` asks the DT for the actions of several returns
(each factor times the returns-to-go track) and flies the critics' choice among them. Where the
DT's action hardly depends on the return it is asked for, every candidate is close to Algorithm 3's
own action, and no choice of the critics can steer the UAV onto another policy (over a long episode
the small steps still add up: at cpu, AVX2, the two rows differ by up to 0.055 MB/J a seed with
candidates within 0.012 of each other). This probe flies Q-guided inference on
validation episodes of each training seed and records, slot by slot:

- the candidates' spread: the largest component distance of any candidate from the factor-1
  candidate (Algorithm 3's ask), in the action's normalised units ([-1, 1] a component);
- the critics' spread: the largest min_h Q among the candidates less the smallest, as a share of
  the mean |Q|;
- which factor the critics picked (and so how often another than 1).

It is cached under its own kind (:data:`KIND`), with the model's key. The page reads it beside the paired
difference of Q-guided inference and Algorithm 3 (:func:`~uavdc_core.pipeline.critic.q_guided_summary`).
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import torch

from ..learn.crdt import DEFAULT_FACTORS, QGuidedController, TrainedDT, critic_autocast

RESULT_NEUTRAL = True  # reads trained models; retrains nothing (its own entries hash this module)
__all__ = ["CandidateRecorder", "KIND", "EPISODES", "candidate_spread", "spread_summary", "spread_keys"]

KIND = "q_candidates"
"""Its cache entries' kind: a dict of statistics, not an evaluation's array of returns (an "eval-" entry
holds returns, which :func:`~uavdc_core.pipeline.jobgraph.numbers` compares across executors)."""
EPISODES = 10
"""Validation episodes of each training seed (the top of its seed range: never evaluation seeds)."""
_CODE = ["uavdc_core.learn.crdt.control", "uavdc_core.sim.evaluation", __name__]


class CandidateRecorder(QGuidedController):
    """Q-guided inference that keeps, for each slot, its candidates' spread, the critics' spread
    among them and the factor they picked (the flight itself is Q-guided inference's)."""

    def __init__(self, trained: TrainedDT, factors: Sequence[float] = DEFAULT_FACTORS):
        super().__init__(trained, factors=factors)
        if 1.0 not in self.factors:
            raise ValueError(f"factors must contain 1 (Algorithm 3's own ask), got {self.factors}")
        self.reference = self.factors.index(1.0)
        self.spreads: list[np.ndarray] = []
        self.q_spreads: list[np.ndarray] = []
        self.picks: list[np.ndarray] = []

    def actions_for(self, rtg: torch.Tensor) -> torch.Tensor:
        self._candidates = super().actions_for(rtg)   # decide()'s only call: its candidates, (E*M, act)
        return self._candidates

    def decide(self) -> torch.Tensor:
        chosen = super().decide()                                                    # (E, act)
        E, M = self.states.shape[0], len(self.factors)
        cand = self._candidates.view(E, M, -1)
        ref = cand[:, self.reference]
        self.spreads.append((cand - ref[:, None]).abs().amax(dim=(1, 2)).cpu().numpy())
        self.picks.append((cand - chosen[:, None]).abs().amax(dim=2).argmin(dim=1).cpu().numpy())
        s_t = self.states[:, -1].repeat_interleave(M, 0)
        with critic_autocast(self.trained.cfg, self.device):
            q = self.trained.critics(s_t, cand.reshape(E * M, -1).clamp(-1.0, 1.0)).float().min(dim=0).values
        q = q.view(E, M)
        self.q_spreads.append(((q.amax(dim=1) - q.amin(dim=1)) / q.abs().mean(dim=1).clamp_min(1e-12)).cpu().numpy())
        return chosen

    def summary(self) -> dict[str, float]:
        spread, picks = np.concatenate(self.spreads), np.concatenate(self.picks)
        return {"slots": int(spread.size), "mean_spread": float(spread.mean()), "max_spread": float(spread.max()),
                "mean_q_spread": float(np.concatenate(self.q_spreads).mean()),
                "other_pick_share": float(np.mean(picks != self.reference)),
                "pick_shares": [float(np.mean(picks == m)) for m in range(len(self.factors))]}


def _config(profile, seed: int, episodes: int) -> dict[str, Any]:
    from . import experiments as ex
    from ..learn.agents import validation_seeds
    from .registry import job_key
    ev = profile.evaluation
    return {"probe": "q-candidates", "entry": job_key(profile, ex.Job("llm_crdt", seed)),
            "factors": list(DEFAULT_FACTORS), "seeds": validation_seeds(seed, episodes),
            "system": profile.system.to_dict(), "torch_threads": ev.torch_threads}


def candidate_spread(profile, seed: int, episodes: int = EPISODES) -> dict[str, float]:
    """:meth:`CandidateRecorder.summary` of the main comparison's LLM-CRDT model of training seed
    ``seed`` on ``episodes`` of its validation episodes (cached)."""
    from .. import cache
    from . import experiments as ex
    from ..learn.agents import validation_seeds
    from ..sim.evaluation import evaluate, fixed_threads, make_env

    def compute():
        trained = ex.train(profile, ex.Job("llm_crdt", seed))
        recorder = CandidateRecorder(TrainedDT.load(trained.entry / "model"))
        env = make_env(profile.system, layout_seed=profile.evaluation.layout_seed)
        with fixed_threads(profile.evaluation.torch_threads):
            returns = evaluate(recorder, env, validation_seeds(seed, episodes))
        return {**recorder.summary(), "episodes": len(returns)}

    return cache.cached_value(KIND, _config(profile, seed, episodes), compute, _CODE)


def spread_summary(profile, seeds: Sequence[int]) -> dict[str, Any]:
    """Each training seed's :func:`candidate_spread`, the largest of each statistic over seeds and each
    factor's share of the picks, over seeds."""
    per_seed = {int(s): candidate_spread(profile, int(s)) for s in seeds}
    keys = ("mean_spread", "max_spread", "mean_q_spread", "other_pick_share")
    return {"per_seed": per_seed, "largest": {k: max(v[k] for v in per_seed.values()) for k in keys},
            "pick_shares": np.mean([v["pick_shares"] for v in per_seed.values()], axis=0).tolist(),
            "factors": list(DEFAULT_FACTORS), "episodes": EPISODES}


def spread_keys(profile) -> set[str]:
    """The cache keys of :func:`spread_summary`'s entries at ``profile``, so that ``uavdc cache gc`` keeps them."""
    from .. import cache
    code = cache.code_version(_CODE)
    return {cache.entry_key(KIND, _config(profile, s, EPISODES), code) for s in profile.evaluation.train_seeds}

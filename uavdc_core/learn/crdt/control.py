"""Algorithm 3, the autoregressive control loop of a trained DT, and Q-guided inference.

:class:`DTController` is Algorithm 3 as the paper writes it. :class:`QGuidedController` is beyond the
paper: QT's way of picking actions (Hu et al., "Q-value Regularized Transformer", ICML 2024), on our
DT and critics. The DT is asked for several returns at once -- the whole returns-to-go track of the
context scaled by each factor -- and the trained twin critics score the candidate actions; the UAV
flies the one with the largest min_h Q_phi_h(s_t, a). The track the context keeps is Algorithm 3's
own (R^_{t+1} = R^_t - r_t), so only the choice among candidates differs. The book reports it as its
own row, "LLM-CRDT + Q-guided inference", never in place of Algorithm 3.

:class:`CriticGreedyController` is a probe, not a method: it flies the critics' own choice among
actions drawn around a base policy's, and so measures how far from the data the critics' ranking of
actions holds (issue 33). Eq. (25) can pull the DT only where that ranking holds.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np
import torch

from ..dt import DecisionTransformer
from ..torch_support import autocast
from .build import critic_autocast
from .sliding import SlidingContext

if TYPE_CHECKING:
    from .checkpoint import TrainedDT

__all__ = ["DTController", "DEFAULT_FACTORS", "QGuidedController", "UNIFORM", "CriticGreedyController"]


class DTController:
    """Algorithm 3: the autoregressive control loop of a trained DT (an evaluation controller).

    The context holds the K most recent (R^_i, s_i, a_i); the current step contributes (R^_t, s_t)
    and a placeholder action (the state token cannot see it: causal attention), so only a^_t is
    computed (:meth:`~.dt.DecisionTransformer.last_action`). While t < K the
    context is left-padded and masked. R^_1 = ``target_return``; R^_{t+1} = R^_t - r_t.

    It runs E episodes in lockstep (``begin_episodes`` / ``act_batch`` / ``observe_batch``, used by
    :func:`uavdc_core.sim.evaluation.evaluate`): one forward pass serves all E contexts, and on a CPU
    that costs about what one context does. ``begin_episode`` / ``act`` / ``observe`` are the
    single-episode case, E = 1.
    """

    keep_keys = True
    """With a one-block Llama backbone, keep its keys and values from slot to slot
    (:class:`~.sliding.SlidingContext`); False: the full pass every slot (the same actions, slower)."""

    def __init__(self, model: DecisionTransformer, context_len: int, target_return: float,
                 precision: str = "fp32"):
        self.model, self.K, self.target_return = model, int(context_len), float(target_return)
        self.device = next(model.parameters()).device
        self.precision = precision
        self.begin_episodes([None])

    def begin_episodes(self, envs: list) -> None:
        for env in envs:
            if env is None:
                continue
            obs_dim = int(np.prod(env.observation_space.shape))
            if obs_dim != self.model.obs_dim:
                raise ValueError(f"the environment's observations have {obs_dim} entries but the DT "
                                 f"was trained on {self.model.obs_dim} (another n_devices?)")
        E, K, dev, m = len(envs), self.K, self.device, self.model
        self.rtg = torch.zeros(E, K, device=dev)
        self.states = torch.zeros(E, K, m.obs_dim, device=dev)
        self.actions = torch.zeros(E, K, m.act_dim, device=dev)
        self.timesteps = torch.zeros(E, K, dtype=torch.long, device=dev)
        self.mask = torch.zeros(E, K, dtype=torch.bool, device=dev)
        self.t, self.R = 0, np.full(E, self.target_return)  # float64, as the rewards
        # the one-block backbone's keys and values, kept from slot to slot within these episodes
        self.sliding = SlidingContext(m) if self.keep_keys and SlidingContext.applies(m) else None

    @torch.inference_mode()
    def act_batch(self, obs: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        """Actions (E, act_dim) for the current observations (E, obs_dim) of the E episodes (all
        E contexts advance together, so an ended episode's row, ``active`` False, is computed too)."""
        for buf in (self.rtg, self.states, self.actions, self.timesteps, self.mask):
            buf[:, :-1] = buf[:, 1:].clone()  # slide the window by one step
        self.rtg[:, -1] = torch.as_tensor(self.R, dtype=torch.float32, device=self.device)
        self.states[:, -1] = torch.as_tensor(np.asarray(obs, np.float32), device=self.device)
        self.actions[:, -1] = 0.0
        self.timesteps[:, -1] = self.t
        self.mask[:, -1] = True
        action = self.decide()
        self.actions[:, -1] = action
        return action.clamp(-1.0, 1.0).cpu().numpy().astype(np.float32)

    def decide(self) -> torch.Tensor:
        """a^_t (E, act_dim) from the current contexts (Algorithm 3, line 4)."""
        return self.actions_for(self.rtg)

    def actions_for(self, rtg: torch.Tensor) -> torch.Tensor:
        """a^_t for the current contexts with the returns-to-go track ``rtg`` (E', K); E' may be a
        multiple of E (the contexts repeated), as a controller that compares several asks needs."""
        reps = rtg.shape[0] // self.states.shape[0]
        ctx = [x.repeat_interleave(reps, 0) if reps > 1 else x
               for x in (self.states, self.actions, self.timesteps, self.mask)]
        was_training = self.model.training
        self.model.eval()
        with autocast(self.precision, self.device):  # a^_t alone: the full pass's last row, fewer FLOPs
            if reps == 1 and self.sliding is not None:
                action = self.sliding(rtg, *ctx)
            else:
                action = self.model.last_action(rtg, *ctx)
        self.model.train(was_training)
        return action.float()

    def observe_batch(self, rewards: np.ndarray) -> None:
        self.R = self.R - np.asarray(rewards, dtype=np.float64)
        self.t += 1

    def begin_episode(self, env) -> None:
        self.begin_episodes([env])

    def act(self, obs: np.ndarray) -> np.ndarray:
        return self.act_batch(np.asarray(obs)[None])[0]

    def observe(self, reward: float) -> None:
        self.observe_batch(np.array([reward]))


DEFAULT_FACTORS = (0.8, 0.9, 1.0, 1.1, 1.2)
"""The asks of each step, as multiples of Algorithm 3's returns-to-go."""


class QGuidedController(DTController):
    """Algorithm 3 with the action chosen among candidates by the critics (see the module)."""

    def __init__(self, trained: "TrainedDT", target_return: float | None = None,
                 factors: Sequence[float] = DEFAULT_FACTORS):
        if trained.critics is None:
            raise ValueError(f"Q-guided inference needs critics: a {trained.method} model has none")
        factors = tuple(float(f) for f in factors)
        if not factors or min(factors) <= 0:
            raise ValueError(f"factors must be positive multiples of the returns-to-go, got {factors}")
        self.trained, self.factors = trained, factors
        R1 = trained.default_target_return if target_return is None else float(target_return)
        super().__init__(trained.model, trained.cfg.context_len, R1, trained.cfg.precision)

    def decide(self) -> torch.Tensor:
        E, M = self.states.shape[0], len(self.factors)
        f = torch.tensor(self.factors, device=self.device).repeat(E)                     # (E*M,)
        candidates = self.actions_for(self.rtg.repeat_interleave(M, 0) * f[:, None])     # (E*M, act)
        s_t = self.states[:, -1].repeat_interleave(M, 0)                                 # (E*M, obs)
        with critic_autocast(self.trained.cfg, self.device):
            q = self.trained.critics(s_t, candidates.clamp(-1.0, 1.0)).float().min(dim=0).values  # (E*M,)
        best = q.view(E, M).argmax(dim=1)                                                # (E,)
        return candidates.view(E, M, -1)[torch.arange(E, device=self.device), best]


UNIFORM = "uniform"
"""The spread of :class:`CriticGreedyController` whose candidates are uniform in the action box."""


class CriticGreedyController:
    """The critics' choice among actions around a base policy's (a batched evaluation controller).

    In each slot the base proposes a_0; the candidates are a_0 and ``n_candidates`` - 1 draws
    clip(a_0 + spread * N(0, I), -1, 1), or ``n_candidates`` draws uniform in the box (spread
    :data:`UNIFORM`: the critics' argmax over the whole box); the UAV flies the candidate with the
    largest min_h Q_phi_h(s_t, a) of the twin critics. Spread 0 flies the base itself.

    The base is a :class:`DTController` (its context then records the action flown, as Algorithm 3
    records the action it takes) or any policy with SB3's ``predict`` (a behaviour agent,
    deterministic). ``seed`` fixes the draws.
    """

    def __init__(self, trained: "TrainedDT", base, spread: float | str, n_candidates: int = 64, seed: int = 0):
        if trained.critics is None:
            raise ValueError(f"critic-greedy actions need critics: a {trained.method} model has none")
        if spread != UNIFORM and (isinstance(spread, bool) or not isinstance(spread, (int, float)) or spread < 0):
            raise ValueError(f"spread must be a number >= 0 or {UNIFORM!r}, got {spread!r}")
        if isinstance(n_candidates, bool) or not isinstance(n_candidates, int) or n_candidates < 1:
            raise ValueError(f"n_candidates must be an integer >= 1, got {n_candidates!r}")
        self.trained, self.base, self.spread, self.n = trained, base, spread, n_candidates
        self.dt = isinstance(base, DTController)
        self.device = next(trained.critics.parameters()).device
        self.rng = np.random.default_rng(seed)

    def begin_episodes(self, envs: list) -> None:
        if self.dt:
            self.base.begin_episodes(envs)

    def act_batch(self, obs: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        obs = np.asarray(obs, np.float32)
        a0 = (self.base.act_batch(obs, active) if self.dt
              else np.asarray(self.base.predict(obs, deterministic=True)[0], np.float32))          # (E, act)
        if self.spread == 0:
            return a0
        E, A = a0.shape
        if self.spread == UNIFORM:
            cand = self.rng.uniform(-1.0, 1.0, (E, self.n, A))
        else:
            cand = np.clip(a0[:, None] + self.spread * self.rng.standard_normal((E, self.n, A)), -1.0, 1.0)
            cand[:, 0] = a0
        cand = torch.as_tensor(cand, dtype=torch.float32, device=self.device)                     # (E, n, act)
        s_t = torch.as_tensor(obs, device=self.device).repeat_interleave(self.n, 0)               # (E*n, obs)
        with torch.inference_mode(), critic_autocast(self.trained.cfg, self.device):
            q = self.trained.critics(s_t, cand.reshape(E * self.n, A)).float().min(dim=0).values  # (E*n,)
        chosen = cand[torch.arange(E, device=self.device), q.view(E, self.n).argmax(dim=1)]        # (E, act)
        if self.dt:
            self.base.actions[:, -1] = chosen
        return chosen.cpu().numpy().astype(np.float32)

    def observe_batch(self, rewards: np.ndarray) -> None:
        if self.dt:
            self.base.observe_batch(rewards)

"""Critics whose ranking of actions can be trusted (issue 33, item 2): each critic variant trained
alone, as Algorithm 2 trains LLM-CRDT's, then asked to improve on the policy it learned the value of.

Eq. (25) can pull the DT towards better actions only where the critics rank actions correctly. Page
03's critic-greedy probe (:func:`~.critic.critic_greedy`) measures how far from the data's own policy
the paper's twin critics rank them. Finding critics that rank further out does not need an LLM-CRDT
model per try, which costs about half an hour of CPU at ``cpu``: the critics' loss (eqs.
23-24, with the profile's warm-up and every departure of the ``dt`` section) does not read the DT
except through the action its target proposes at the window's last step.

So here that action is the behaviour agent's (:class:`BehaviourBootstrap`): the training seed's SAC
agent, deterministic, at the checkpoint that collected the dataset, whose noisy actions fill the data
and which the DT learns to imitate. The critics then learn Q of the very policy the critic-greedy
flight starts from, and one greedy step on a correct Q cannot fall below it (policy improvement). A
variant whose greedy flight at spread sigma falls below its base ranks actions wrongly at that
distance; one that beats its base there is *trusted* there. A variant costs 3 to 17 CPU minutes a
seed at ``cpu`` (AVX2, the twin critics the least, ten critics or a CQL penalty the most; no DT
trains); the flights use validation episodes of each training seed, never evaluation ones.

* :data:`TRUST_VARIANTS`: the candidates, each a set of ``dt`` fields (named departures);
* :func:`train_critics`: one variant's critics on one seed's dataset;
* :func:`trust_probe`: those critics flown greedily around the agent at each spread;
* :func:`trust_summary`: per variant and spread, the paired difference to the base over seeds;
* :func:`choice`: the spreads where each variant is trusted, and the variant chosen for LLM-CRDT;
* :func:`data_spread`: how far the data's own actions lie from the agent that collected them.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # no cache entry is computed here: scripts/probe_critic_trust.py commits its records

import time
from typing import Any, Sequence

import numpy as np
import torch

from .critic import GREEDY_CANDIDATES, GREEDY_EPISODES

__all__ = ["TRUST_VARIANTS", "TRUST_SPREADS", "TRUST_EPISODES", "TRUST_CANDIDATES", "BehaviourBootstrap",
           "DataBootstrap", "ExpectileValue", "BOOTSTRAP", "DATA", "EXPECTILE",
           "train_critics", "trust_probe", "trust_summary", "trusted_spreads", "failing_spreads", "PAPER_VARIANT",
           "choice", "data_spread", "candidate_distance"]

PAPER_VARIANT = "twin critics (the paper's)"
BOOTSTRAP, DATA, EXPECTILE = "bootstrap", "data", "expectile"
"""A variant's fields that are not the ``dt`` section's: ``{BOOTSTRAP: DATA}`` bootstraps eq. (23) from
the data's own action at the window's last step (:class:`DataBootstrap`, SARSA) instead of the agent's;
``{BOOTSTRAP: EXPECTILE, EXPECTILE: tau}`` replaces eq. (23) by IQL's one-step targets on a value
network fitted to the tau-expectile of Q over the data's actions (:class:`ExpectileValue`)."""
TRUST_VARIANTS: dict[str, dict[str, Any]] = {
    PAPER_VARIANT: {},
    "minimum of 10 critics (SAC-N)": {"n_critics": 10},
    "twin critics, CQL alpha 0.001": {"critic_cql": 0.001, "cql_samples": 4},
    "twin critics, CQL alpha 0.01": {"critic_cql": 0.01, "cql_samples": 4},
    "twin critics, CQL alpha 0.1": {"critic_cql": 0.1, "cql_samples": 4},
    "twin critics, SARSA (the data's next action)": {BOOTSTRAP: DATA},
    "twin critics, SARSA, 4 TD updates a step": {BOOTSTRAP: DATA, "critic_updates": 4},
    "twin critics (the paper's), twice the steps": {"steps": 6400},
    "twin critics, IQL (expectile 0.7 value, one-step targets)": {BOOTSTRAP: EXPECTILE, EXPECTILE: 0.7},
    "twin critics, IQL (expectile 0.9 value, one-step targets)": {BOOTSTRAP: EXPECTILE, EXPECTILE: 0.9},
}
"""The critic variants: ``dt`` fields over the profile's LLM-CRDT config (:class:`~uavdc_core.learn.crdt.DTConfig`).
CQL's alpha is in Q's units, and at ``cpu`` Q is ~0.08 MB/J (rewards as they are): the penalty lifts Q
at the data's actions by about alpha / (2 (1 - gamma)) above the TD targets, 0.05 MB/J at alpha 0.001,
so the larger alphas are there to show the penalty's failure, not to be chosen. 4 uniform actions a
state, not CQL's 10: the penalty's passes multiply a critic step's rows by 1 + cql_samples."""
TRUST_SPREADS = (0.0, 0.05, 0.1, 0.3, "uniform")
"""The critic-greedy spreads (:class:`~uavdc_core.learn.crdt.CriticGreedyController`; 0: the base itself)."""
TRUST_EPISODES = GREEDY_EPISODES
"""Validation episodes of each training seed: those of page 03's critic-greedy probe."""
TRUST_CANDIDATES = GREEDY_CANDIDATES


class BehaviourBootstrap:
    """Stands in for Algorithm 2's target DT in eq. (23): the action of a policy with SB3's
    ``predict`` (deterministic) at the window's last state, instead of a^_t of pi_theta'."""

    def __init__(self, policy, device: torch.device):
        self.policy, self.device = policy, device

    def last_action(self, rtg, states: torch.Tensor, actions, timesteps, mask) -> torch.Tensor:
        obs = states[:, -1].detach().cpu().numpy()                                          # (B, obs)
        action = np.asarray(self.policy.predict(obs, deterministic=True)[0], np.float32)    # (B, act)
        return torch.as_tensor(action, device=self.device)


class DataBootstrap:
    """Eq. (23) bootstrapped SARSA-style, from the action the data took at the window's last step: the
    critics learn Q of the behaviour policy that filled the data (its noisy SAC agent), and no action
    they bootstrap from lies off the data."""

    def last_action(self, rtg, states, actions: torch.Tensor, timesteps, mask) -> torch.Tensor:
        return actions[:, -1]


class ExpectileValue:
    """IQL's value (Kostrikov et al., 2022) in place of eq. (23)'s bootstrap: V_psi(s) regresses onto the
    tau-expectile of min_h Q_phi'_h(s, a) over the data's actions a, and each critic onto the one-step
    targets r_i + gamma V_psi(s_{i+1}) at every step of the window. With tau = 0.5 V is the behaviour
    policy's value (SARSA); as tau -> 1 it tends to the best action *the data holds* in s, so Q learns
    the value of improving on the data without ever being asked about an action off it. An MLP as wide
    and deep as a critic, on the critics' random stream shifted by 2 (the CQL draws take 1)."""

    def __init__(self, learner, obs_dim: int, tau: float, seed: int):
        from ..learn.crdt.build import CRITIC_SEED_OFFSET
        from ..learn.networks import mlp
        if not 0.5 <= tau < 1.0:
            raise ValueError(f"{EXPECTILE} must lie in [0.5, 1), got {tau!r}")
        cfg = learner.cfg
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed + CRITIC_SEED_OFFSET + 2)
            self.net = mlp(obs_dim, 1, cfg.critic_hidden, cfg.critic_layers, torch.nn.Mish).to(learner.device)
        self.optim = torch.optim.AdamW(self.net.parameters(), lr=cfg.critic_lr, weight_decay=0.0)
        self.learner, self.tau = learner, tau

    def value(self, states: torch.Tensor) -> torch.Tensor:
        return self.net(states).squeeze(-1)                                             # (...,)

    def fit(self, states: torch.Tensor, actions: torch.Tensor, where: torch.Tensor) -> float:
        """One step of the expectile loss |tau - 1(u < 0)| u^2, u = min_h Q_phi'_h(s, a) - V(s)."""
        from ..learn.crdt import masked_mean
        with torch.no_grad():
            q = self.learner.target_critics(states, actions).min(dim=0).values                # (...,)
        u = q - self.value(states)
        loss = masked_mean((self.tau - (u < 0).float()).abs() * u ** 2, where)
        self.optim.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.net.parameters(), self.learner.cfg.grad_clip)
        self.optim.step()
        return loss.item()

    def targets(self, b) -> tuple[torch.Tensor, torch.Tensor]:
        """The one-step targets (B, K-1) of the window's first K-1 steps, in the critics' units, and
        where they count; a transition that ends its episode bootstraps nothing."""
        learner = self.learner
        with torch.no_grad():
            v_next = self.value(b["states"][:, 1:])                                          # (B, K-1)
        cont = 1.0 - b["terminals"][:, :-1].to(v_next.dtype)
        return learner.scaled(b["rewards"][:, :-1]) + learner.cfg.gamma * cont * v_next, b["mask"][:, :-1].bool()

    def warm_up(self, data, steps: int, rng: np.random.Generator) -> None:
        """Before the first step, as many expectile steps as the critics' warm-up, on B x K rows of the
        data a step, against the warmed-up critics."""
        from ..learn.crdt.segments import view_rows
        cfg, dev = self.learner.cfg, self.learner.device
        rows = view_rows(data)
        obs, act = torch.as_tensor(data.observations, device=dev), torch.as_tensor(data.actions, device=dev)
        for _ in range(steps):
            idx = torch.as_tensor(rows[rng.integers(0, len(rows), cfg.batch_size * cfg.context_len)], device=dev)
            self.fit(obs[idx], act[idx], torch.ones(len(idx), dtype=torch.bool, device=dev))


def _agent_and_data(profile, seed: int):
    from . import experiments as ex
    from ..learn.agents import train_behaviour
    job = ex.Job("llm_crdt", seed)
    agent = train_behaviour(profile, job.dataset, ex.dataset_seed(job), checkpoint="selected")
    return job, agent, ex.job_dataset(profile, job)


def variant_config(profile, seed: int, overrides: dict[str, Any]):
    """The profile's LLM-CRDT config of training seed ``seed``'s main-comparison job with the variant's
    fields, uncompiled (a few thousand critic steps take less time than compiling them)."""
    from . import experiments as ex
    return ex.LEARNERS["llm_crdt"].config(profile, ex.Job("llm_crdt", seed)).replace(**overrides, compile=False)


def train_critics(profile, seed: int, overrides: dict[str, Any], policy=None, data=None):
    """The critics of a variant, trained on training seed ``seed``'s dataset as Algorithm 2 trains
    LLM-CRDT's (the warm-up, then ``steps`` updates of eq. (24) on eq. (23)'s targets, and eq. (26)'s
    soft update of the target critics), eq. (23) bootstrapping from ``policy`` (default: the seed's
    behaviour agent) or, where ``overrides`` say ``{BOOTSTRAP: DATA}``, from the data's own action; with
    ``{BOOTSTRAP: EXPECTILE}`` IQL's value and targets replace eq. (23) (:class:`ExpectileValue`).
    Returns the run's :class:`~uavdc_core.learn.crdt.TrainedDT` (its DT untrained,
    its critics trained) and the TD losses (MB/J squared), one per step."""
    from ..learn.crdt import prepare, returns_to_go, sample_segments
    from ..learn.networks import soft_update

    if policy is None or data is None:
        _, agent, job_data = _agent_and_data(profile, seed)
        policy = agent if policy is None else policy
        data = job_data if data is None else data
    fields = {k: v for k, v in overrides.items() if k not in (BOOTSTRAP, EXPECTILE)}
    cfg = variant_config(profile, seed, fields)
    run = prepare("llm_crdt", data, cfg, seed, profile.system.horizon)
    learner = run.learner
    learner.target_dt = (DataBootstrap() if overrides.get(BOOTSTRAP) == DATA
                         else BehaviourBootstrap(policy, learner.device))
    value = None
    if overrides.get(BOOTSTRAP) == EXPECTILE:
        value = ExpectileValue(learner, data.obs_dim, float(overrides[EXPECTILE]), seed)
        value.warm_up(data, cfg.critic_warmup, np.random.default_rng([seed, 2]))
    rng, rtg = np.random.default_rng(seed), returns_to_go(data)
    losses = []
    for _ in range(cfg.steps):
        b = learner.batch(sample_segments(data, rtg, cfg.batch_size, cfg.context_len, rng))
        if value is None:
            td, where = learner.td_targets(b)
        else:
            value.fit(b["states"], b["actions"], b["mask"].bool())
            td, where = value.targets(b)
        losses.append(learner.critic_update(b, td, where))
        soft_update(learner.target_critics, learner.critics, cfg.rho)
    return run.trained, losses


def trust_probe(profile, seed: int, overrides: dict[str, Any], spreads: Sequence = TRUST_SPREADS,
                episodes: int = TRUST_EPISODES, n_candidates: int = TRUST_CANDIDATES) -> dict[str, Any]:
    """One variant's critics (:func:`train_critics`) flying the critic-greedy policy around the seed's
    behaviour agent at each of ``spreads`` on ``episodes`` validation episodes of the seed: the mean
    return (MB/J) per spread, the critics' mean Q1 over the mean discounted return on the training
    data, the last tenth's TD loss and the process CPU seconds of the critics' training."""
    from ..learn.agents import validation_seeds
    from ..learn.crdt import UNIFORM, CriticGreedyController, discounted_returns
    from ..sim.evaluation import evaluate, fixed_threads, make_env

    _, agent, data = _agent_and_data(profile, seed)
    ev = profile.evaluation
    with fixed_threads(ev.torch_threads):
        cpu = time.process_time()
        trained, losses = train_critics(profile, seed, overrides, agent, data)
        cpu = time.process_time() - cpu
        env = make_env(profile.system, layout_seed=ev.layout_seed)
        seeds = validation_seeds(seed, episodes)
        returns = {}
        for spread in spreads:
            ctrl = CriticGreedyController(trained, agent, spread if spread == UNIFORM else float(spread),
                                          n_candidates, seed=seed)
            returns[str(spread)] = float(np.mean(evaluate(ctrl, env, seeds)))
        with torch.inference_mode():
            obs, act = torch.as_tensor(data.observations), torch.as_tensor(data.actions)
            q = trained.q1(obs, act).cpu().numpy().ravel()
    g = discounted_returns(data, trained.cfg.gamma)
    tail = max(1, len(losses) // 10)
    return {"returns": returns, "q_over_return": float(q.mean() / g.mean()),
            "correlation": float(np.corrcoef(q, g)[0, 1]), "td_loss_last": float(np.mean(losses[-tail:])),
            "critic_cpu_s": cpu, "validation_seeds": seeds, "candidates": n_candidates, "steps": trained.cfg.steps,
            "warmup": trained.cfg.critic_warmup}


def trust_summary(records: Sequence[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per variant (in the order first seen): the seeds, the mean return per spread and, per spread,
    the paired difference to the base (spread 0) over the seeds (mean and 95 % interval)."""
    from ..sim.evaluation import mean_ci
    out: dict[str, dict[str, Any]] = {}
    for name in dict.fromkeys(r["variant"] for r in records):
        rs = sorted((r for r in records if r["variant"] == name), key=lambda r: r["seed"])
        spreads = list(rs[0]["probe"]["returns"])
        base = spreads[0]
        out[name] = {"seeds": [r["seed"] for r in rs], "overrides": rs[0]["overrides"],
                     "returns": {sp: float(np.mean([r["probe"]["returns"][sp] for r in rs])) for sp in spreads},
                     "minus_base": {sp: mean_ci([r["probe"]["returns"][sp] - r["probe"]["returns"][base] for r in rs])
                                    for sp in spreads[1:]},
                     "q_over_return": float(np.mean([r["probe"]["q_over_return"] for r in rs])),
                     "made_by": sorted({(r["commit"], r["cpu_family"]) for r in rs})}
    return out


def trusted_spreads(summary: dict[str, dict[str, Any]], name: str) -> list[str]:
    """The spreads at which variant ``name`` beats its base paired over seeds: the 95 % interval of
    the difference lies above zero (with one seed: never)."""
    return [sp for sp, d in summary[name]["minus_base"].items() if d["n"] > 1 and d["low"] > 0]


def failing_spreads(summary: dict[str, dict[str, Any]]) -> list[str]:
    """The spreads at which the paper's twin critics' greedy choice falls below its base on the mean
    over seeds: where a variant must do better to count as trusted."""
    return [sp for sp, d in summary[PAPER_VARIANT]["minus_base"].items() if d["mean"] < 0]


def choice(summary: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The rule, fixed before the probe ran: a variant is *trusted* if it beats its base, paired over
    seeds (:func:`trusted_spreads`), at every spread where the paper's critics fail
    (:func:`failing_spreads`); among trusted variants the one with the largest mean gain at the
    widest of those spreads is chosen for LLM-CRDT (None: no variant is trusted). Also, per variant,
    the spreads where it is trusted."""
    failing = failing_spreads(summary) if PAPER_VARIANT in summary else []
    per_variant = {name: trusted_spreads(summary, name) for name in summary}
    trusted = [n for n in summary if n != PAPER_VARIANT and failing and set(failing) <= set(per_variant[n])]
    widest = failing[-1] if failing else None
    chosen = max(trusted, key=lambda n: summary[n]["minus_base"][widest]["mean"]) if trusted else None
    return {"failing": failing, "trusted_at": per_variant, "trusted": trusted, "chosen": chosen}


def data_spread(profile, seeds: Sequence[int]) -> dict[int, dict[str, Any]]:
    """How far the data's own actions lie from the agent that collected them, per training seed: the
    per-component standard deviation of a - mu(s) over the dataset's states (mu: the agent,
    deterministic) and the median of |a - mu(s)|. A critic learns the ranking of actions only as far
    as the data's noise reaches; candidates at a spread beyond it ask it to extrapolate."""
    out = {}
    for seed in seeds:
        _, agent, data = _agent_and_data(profile, seed)
        gap = data.actions - np.asarray(agent.predict(data.observations, deterministic=True)[0], np.float32)
        out[seed] = {"std": gap.std(axis=0).tolist(), "median_norm": float(np.median(np.linalg.norm(gap, axis=1)))}
    return out


def candidate_distance(spread: float, act_dim: int = 3) -> float:
    """The median distance of a Gaussian candidate at ``spread`` from its base, before clipping:
    spread times the square root of the chi-square median with ``act_dim`` degrees of freedom."""
    from scipy import stats
    return float(spread * np.sqrt(stats.chi2.median(act_dim)))

"""What page 03 measures on the main comparison's models (the paper's Fig. 4), in one record.

:func:`main_comparison` trains (or reads from the cache) every method of the main comparison and
measures, in this order: the summaries and the reference policies, the SAC datasets each seed trained
on, the budget check with LLM-CRDT's critics folded in, the policies' actions on dataset states,
SAC-N's last logged values, the critics' evidence on held-out episodes, the paired differences, the
committed critic tuning, Q-guided inference and the critic-greedy probe. The page shows the record;
nothing here draws.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import critic
from . import experiments as ex
from .critic_trust import data_spread, trust_summary
from .datasets import collect_dataset
from .q_candidates import spread_summary
from .studies import PAIRS, paired
from ..profiles import Profile
from ..sim.evaluation import mean_ci

__all__ = ["MainComparison", "main_comparison", "ACTION_STATES", "SAC_N_LAST_KEYS", "policy_actions", "sac_n_last",
           "above_own_dataset"]

ACTION_STATES = 5000
"""How many states of the first seed's SAC dataset the policies' actions are read on (at most)."""
SAC_N_LAST_KEYS = ("sac_n/alpha", "sac_n/entropy", "q/mean", "q/policy", "q/std")


@dataclass
class MainComparison:
    """Everything page 03 measures (:func:`main_comparison`)."""
    profile: Profile
    records: dict[str, list[dict[str, Any]]]
    summary: dict[str, dict[str, Any]]
    reference: dict[str, dict[str, Any]]
    sac_data: dict[int, Any]
    """The SAC dataset each training seed's offline models trained on."""
    dataset_returns: dict[int, float]
    behaviour: dict[str, Any]
    """The mean return of the seeds' datasets, over seeds (as the methods' intervals)."""
    plateau: dict[str, dict[str, Any]]
    trends: dict[int, dict[str, float]]
    probes: list[dict[str, Any]]
    target_entropy: float
    n_states: int
    actions: dict[str, np.ndarray]
    sac_n_last: dict[str, float]
    evidence: dict[int, dict[str, Any]]
    paired: dict[str, dict[str, Any]]
    above_data: dict[str, dict[str, Any]]
    tuning_runs: list[dict[str, Any]]
    tuning: dict[str, dict[str, Any]]
    q_guided: dict[str, Any]
    """Q-guided inference against Algorithm 3 (:func:`~uavdc_core.pipeline.critic.q_guided_summary`), with
    its candidates' spread under "candidates" (:func:`~uavdc_core.pipeline.q_candidates.spread_summary`)."""
    greedy: dict[str, Any]
    """The critics' own choice of action around the behaviour agent's and the DT's, per seed
    (:func:`~uavdc_core.pipeline.critic.greedy_summary`)."""
    trust: dict[str, dict[str, Any]]
    """The committed probe of critic variants trained alone (:func:`~uavdc_core.pipeline.critic_trust.trust_summary`;
    empty where scripts/probe_critic_trust.py has not run at this profile)."""
    data_spread: dict[int, dict[str, Any]]
    """Where the probe ran: how far each seed's data lie from the agent that collected them
    (:func:`~uavdc_core.pipeline.critic_trust.data_spread`)."""

    @property
    def upper_bound(self) -> float:
        return self.reference["upper_bound"]["mean"]

    @property
    def backbone(self) -> dict[str, Any]:
        return self.records["llm_crdt"][0]["info"]["backbone"]

    @property
    def critic_check(self) -> dict[str, Any]:
        return self.plateau["llm_crdt"]["critic"]


def policy_actions(profile: Profile, sac_data: dict[int, Any]) -> tuple[int, dict[str, np.ndarray]]:
    """The deterministic actions of SAC-N (half and last checkpoint), TD3+BC and BC on states of the
    first training seed's SAC dataset, pooled over training seeds, beside that dataset's own."""
    seeds = profile.evaluation.train_seeds
    data = sac_data[seeds[0]]
    n_states = min(ACTION_STATES, len(data.observations))
    states = data.observations[np.random.default_rng(0).choice(len(data.observations), n_states, replace=False)]
    actions = {"SAC dataset": data.actions}
    for m, checkpoints in (("sac_n", ("half", "last")), ("td3_bc", ("last",)), ("bc", ("last",))):
        for c in checkpoints:
            per_seed = [ex.load_policy(ex.train(profile, ex.Job(m, s)), c).predict(states)[0] for s in seeds]
            actions[f"{ex.LABELS[m]}, {'half budget' if c == 'half' else 'last checkpoint'}"] = np.concatenate(per_seed)
    return n_states, actions


def sac_n_last(records: list[dict[str, Any]]) -> dict[str, float]:
    """SAC-N's temperature, entropy and Q statistics at its last logged step, over training seeds."""
    logs = [r["log"] for r in records]
    return {k: float(np.mean([log[k][-1] for log in logs])) for k in SAC_N_LAST_KEYS}


def above_own_dataset(records: dict[str, list[dict[str, Any]]], dataset_returns: dict[int, float]) -> dict[str, Any]:
    """Each offline method against the mean return of its own seed's dataset, per training seed."""
    return {m: mean_ci([r["efficiency"] - dataset_returns[ex.dataset_seed(ex.Job(m, r["seed"]))] for r in records[m]])
            for m in ex.BASELINES + ex.DT_FAMILY}


def _target_entropy(profile: Profile) -> float:
    from ..learn.baselines import BaselineConfig
    target = profile.section("baselines", BaselineConfig, variant="sac_n").target_entropy
    return -3.0 if target is None else target


def main_comparison(profile: Profile) -> MainComparison:
    """Every method of the main comparison with its budget check, and what page 03 measures on them."""
    records = ex.run(profile, methods=ex.METHODS, budget_check=True)
    summary, reference = ex.summarise(records), ex.reference(profile)
    sac_data = {s: collect_dataset(profile, "sac", seed=ex.dataset_seed(ex.Job("bc", s)))
                for s in profile.evaluation.train_seeds}
    dataset_returns = {s: float(d.returns.mean()) for s, d in sac_data.items()}
    plateau = ex.budget_check(records)
    # the critics' own check: their mean Q (logged on the DT's actions) at half and at full budget, per seed
    plateau["llm_crdt"], trends = critic.with_critic_check(plateau["llm_crdt"], profile, records["llm_crdt"])
    probes = critic.tuning_records(profile.name, kind="weight_average")
    target_entropy = _target_entropy(profile)
    n_states, actions = policy_actions(profile, sac_data)
    last = sac_n_last(records["sac_n"])
    evidence = critic.evidence_per_seed(profile, records["llm_crdt"], trends)
    tuning_runs = critic.tuning_records(profile.name)
    trust_runs = critic.tuning_records(profile.name, kind="critic_trust")
    return MainComparison(
        profile, records, summary, reference, sac_data, dataset_returns, mean_ci(list(dataset_returns.values())),
        plateau, trends, probes, target_entropy, n_states, actions, last, evidence, paired(records, PAIRS),
        above_own_dataset(records, dataset_returns), tuning_runs, critic.tuning_summary(tuning_runs),
        {**critic.q_guided_summary(profile, records["llm_crdt"]),
         "candidates": spread_summary(profile, profile.evaluation.train_seeds)},
        critic.greedy_summary(profile, records["llm_crdt"]),
        trust_summary(trust_runs) if trust_runs else {},
        data_spread(profile, profile.evaluation.train_seeds) if trust_runs else {})

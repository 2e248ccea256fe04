"""Evidence that LLM-CRDT's critics have learned (issue 21): what Q_phi1 knows of the returns, and
where its pull on the DT (eq. 25) points.

A critic that knows only how the return falls with time-to-go correlates with the Monte-Carlo
return at 0.98 and still carries too little value to pull anywhere, so the correlation alone proves
little: the *scale* (mean Q over mean return) and the *pull* (Q of the policy's action against Q
of the data's action on the same states) say whether eq. (25) can move the DT.

* :func:`held_out_dataset`: episodes of the same behaviour agent on reset seeds it never collected
  (the training dataset's collection seeds are followed by these), so the critic is scored on
  trajectories it never saw, from the distribution it trained on;
* :func:`critic_evidence`: at the last checkpoint, on held-out segments: Q1(s, a) against the
  discounted return G(s, a) (gamma of eq. 23), and Q1(s, a^) with a^ the DT's own action from the
  window's real history;
* :func:`q_guided_returns`: a trained LLM-CRDT flown with Q-guided inference (beyond the paper,
  :mod:`uavdc_core.learn.crdt.control`) on the evaluation episodes;
* :func:`critic_greedy`: how far from the data the critics' ranking of actions holds: the critics'
  own choice among candidates drawn at each spread around the behaviour agent's action and around
  the DT's, flown on validation episodes of each training seed (issue 33);
* :func:`tuning_records`: what ``scripts/tune_critic.py`` measured on validation seeds;
* :func:`critic_trend`: from the training log, the critic's TD loss (eq. 24) and its mean Q at half
  and at full budget, so that the budget check can ask whether the critic, too, stopped changing.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # reads trained models and computes page numbers; retrains nothing

from typing import Any, Sequence

import numpy as np

from ..learn.crdt import discounted_returns  # noqa: F401  (the page reads it from here too)

__all__ = ["HELD_OUT_EPISODES", "held_out_dataset", "discounted_returns", "critic_evidence", "evidence_per_seed",
           "critic_trend", "critic_plateau", "q_guided_returns", "q_guided_summary", "q_guided_keys", "GREEDY_SPREADS",
           "GREEDY_BASES", "GREEDY_EPISODES", "GREEDY_CANDIDATES", "critic_greedy", "greedy_keys", "greedy_summary", "TUNING_KINDS",
           "tuning_records",
           "tuning_summary"]

HELD_OUT_EPISODES = 20


def held_out_dataset(profile, algo: str, seed: int, n: int = HELD_OUT_EPISODES):
    """``n`` episodes of the profile's seed-``seed`` ``algo`` agent, collected as its dataset was
    (same mode and noise), on the reset seeds right after the dataset's: never in the training data,
    never evaluation seeds."""
    from ..data.collection import COLLECTION_SEED_STRIDE, DatasetConfig, collection_seeds, rollout
    from ..data.offline_data import OfflineDataset
    from ..learn.agents import make_behaviour_env, train_behaviour
    from ..sim.evaluation import fixed_threads

    cfg = profile.section("dataset", DatasetConfig)
    first = collection_seeds(profile, cfg, seed)[-1] + 1
    if cfg.n_trajectories + n > COLLECTION_SEED_STRIDE:
        raise ValueError(f"held-out episodes: n_trajectories + {n} exceeds the collection seed stride")
    seeds = list(range(first, first + n))
    agent = train_behaviour(profile, algo, seed, checkpoint="selected")
    mode = "deterministic" if not cfg.stochastic else ("sample" if algo == "sac" else "gaussian")
    with fixed_threads(agent.config.torch_threads):
        episodes = rollout(agent.model, make_behaviour_env(profile), seeds, mode, cfg.td3_sigma,
                           rng_seed=cfg.seed_base + 7919 + int(seed), batch_envs=cfg.batch_envs, progress=False)
    return OfflineDataset.from_episodes(episodes)


def critic_evidence(model, data, n_segments: int = 2000, seed: int = 0) -> dict[str, Any]:
    """The trained critics of one LLM-CRDT model (:class:`~uavdc_core.learn.crdt.TrainedDT`) on
    ``n_segments`` segments of ``data`` (Algorithm 2's sampler), scored at each segment's last step:

    * ``q_over_return``: mean Q1(s, a) over mean G(s, a) (1 when the critic knows how much is at
      stake), and ``correlation`` of the two;
    * ``pull``: mean Q1(s, a^) - Q1(s, a) over mean |Q1(s, a)|, a^ the DT's action from the same
      window (the direction eq. (25) moves the DT, relative to the critic's scale), and
      ``pull_positive_share``: how often the critic prefers the DT's action to the data's.
    """
    import torch

    from ..learn.crdt import returns_to_go, sample_segments
    from ..learn.torch_support import autocast

    if model.critics is None:
        raise ValueError(f"a {model.method} model has no critics: critic evidence is for llm_crdt")
    gamma = model.cfg.gamma
    rtg, g = returns_to_go(data), discounted_returns(data, gamma).astype(np.float32)
    seg = sample_segments(data, rtg, n_segments, model.cfg.context_len, np.random.default_rng(seed))
    ret = sample_segments(data, g, n_segments, model.cfg.context_len, np.random.default_rng(seed))["returns_to_go"][:, -1]
    dev = next(model.model.parameters()).device
    b = {k: torch.as_tensor(v, device=dev) for k, v in seg.items()}
    with torch.inference_mode(), autocast(model.cfg.precision, dev):
        a_hat = model.model.last_action(b["returns_to_go"], b["states"], b["actions"], b["timesteps"], b["mask"]).float()
        s_t, a_t = b["states"][:, -1], b["actions"][:, -1]
        q_data = model.q1(s_t, a_t).cpu().numpy().ravel()
        q_pi = model.q1(s_t, a_hat.clamp(-1, 1)).cpu().numpy().ravel()
    scale = float(np.abs(q_data).mean()) or 1e-12
    return {"q_mean": float(q_data.mean()), "return_mean": float(ret.mean()),
            "q_over_return": float(q_data.mean() / ret.mean()) if ret.mean() else float("nan"),
            "correlation": float(np.corrcoef(q_data, ret)[0, 1]) if q_data.std() > 0 and ret.std() > 0 else float("nan"),
            "q_policy_mean": float(q_pi.mean()), "pull": float((q_pi - q_data).mean() / scale),
            "pull_positive_share": float((q_pi > q_data).mean()), "segments": int(n_segments), "gamma": gamma}


def evidence_per_seed(profile, records: Sequence[dict[str, Any]],
                      trends: dict[int, dict[str, float]]) -> dict[int, dict[str, Any]]:
    """:func:`critic_evidence` of each LLM-CRDT model of ``records`` (the main comparison's jobs) on
    held-out episodes of its own seed's SAC agent, with its :func:`critic_trend` from the log."""
    from . import experiments as ex
    from ..learn.crdt import TrainedDT

    evidence = {}
    for r in records:
        s = r["seed"]
        model = TrainedDT.load(ex.train(profile, ex.Job("llm_crdt", s)).entry / "model")
        evidence[s] = critic_evidence(model, held_out_dataset(profile, "sac", ex.dataset_seed(ex.Job("llm_crdt", s))))
        evidence[s].update(trends[s])
    return evidence


def _window_mean(log: dict[str, list[float]], key: str, at: int, width: int) -> float:
    steps = np.asarray(log["step"])
    vals = np.asarray(log[key], float)
    sel = (steps > at - width) & (steps <= at) & np.isfinite(vals)
    return float(vals[sel].mean()) if sel.any() else float("nan")


def critic_trend(log: dict[str, list[float]], return_mean: float, window: float = 0.1) -> dict[str, float]:
    """The critic's TD loss and mean Q (on the DT's actions, as logged) over the last ``window`` of the
    steps before half and before full budget, and that mean Q over ``return_mean`` (the training
    data's mean discounted return)."""
    last = int(log["step"][-1])
    width = max(1, int(window * last))
    out = {}
    for name, at in (("half", last // 2), ("full", last)):
        q = _window_mean(log, "q/mean", at, width)
        out[f"td_loss_{name}"] = _window_mean(log, "losses/critic", at, width)
        out[f"q_mean_{name}"] = q
        out[f"q_over_return_{name}"] = q / return_mean if return_mean else float("nan")
    return out


def critic_plateau(trends: Sequence[dict[str, float]]) -> dict[str, Any]:
    """The budget check of the critics (:func:`~uavdc_core.pipeline.experiments.plateau_test` on the
    per-seed mean Q at half and full budget): a critic still carrying value back is not at its
    plateau, and neither is its LLM-CRDT."""
    from .experiments import plateau_test
    return plateau_test([t["q_mean_full"] for t in trends], [t["q_mean_half"] for t in trends])


def with_critic_check(check: dict[str, Any], profile, records: Sequence[dict[str, Any]],
                      **job_fields) -> tuple[dict[str, Any], dict[int, dict[str, float]]]:
    """LLM-CRDT's budget check (one entry of :func:`~uavdc_core.pipeline.experiments.budget_check`)
    with its critics' own (:func:`critic_plateau`) folded in: at its plateau only if both are. Each
    seed's mean Q is read from its training log against its training data's mean discounted return
    (the data of the job ``Job("llm_crdt", seed, **job_fields)``). Returns the merged entry and the
    per-seed :func:`critic_trend`."""
    from . import experiments as ex

    trends = {}
    for r in records:
        job = ex.Job("llm_crdt", r["seed"], **job_fields)
        gamma = ex.LEARNERS["llm_crdt"].config(profile, job).gamma
        trends[r["seed"]] = critic_trend(r["log"], float(discounted_returns(ex.job_dataset(profile, job), gamma).mean()))
    crit = critic_plateau(list(trends.values()))
    merged = {**check, "efficiency_status": check["status"], "critic": crit,
              "at_plateau": check["at_plateau"] and crit["at_plateau"],
              "status": check["status"] if check["status"] != "at plateau" else
                        ("at plateau" if crit["at_plateau"] else f"critic {crit['status']}")}
    if not crit["at_plateau"] and crit["decide"]:
        merged["decide"] = "; ".join(filter(None, [check.get("decide"), "critic: " + crit["decide"]]))
    return merged, trends


_Q_GUIDED_CODE = ["uavdc_core.learn.crdt.control", "uavdc_core.sim.evaluation"]


def _q_guided_config(profile, entry_name: str, factors) -> dict[str, Any]:
    ev = profile.evaluation
    return {"entry": entry_name, "inference": "q-guided", "factors": list(factors), "seeds": ev.seeds,
            "system": profile.system.to_dict(), "torch_threads": ev.torch_threads}


def q_guided_returns(profile, trained, factors=None) -> "np.ndarray":
    """Returns (MB/J) of one trained LLM-CRDT job (:func:`~uavdc_core.pipeline.experiments.train`) on
    the profile's evaluation episodes under Q-guided inference (cached like every evaluation)."""
    from .. import cache
    from ..learn.crdt import TrainedDT
    from ..learn.crdt import DEFAULT_FACTORS, QGuidedController
    from ..sim.evaluation import evaluate, fixed_threads, make_env
    factors = tuple(DEFAULT_FACTORS if factors is None else factors)
    ev = profile.evaluation

    def compute():
        model = TrainedDT.load(trained.entry / "model")
        env = make_env(profile.system, layout_seed=ev.layout_seed)
        with fixed_threads(ev.torch_threads):
            return evaluate(QGuidedController(model, factors=factors), env, ev.seeds)

    return cache.cached_value("eval", _q_guided_config(profile, trained.entry.name, factors), compute, _Q_GUIDED_CODE)


def q_guided_summary(profile, records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The main comparison's LLM-CRDT models (``records``) under Q-guided inference: the mean return
    per seed, its interval over seeds, the paired difference to Algorithm 3 and the factors asked."""
    from . import experiments as ex
    from ..learn.crdt import DEFAULT_FACTORS
    from ..sim.evaluation import mean_ci

    per_seed = {r["seed"]: float(np.mean(q_guided_returns(profile, ex.train(profile, ex.Job("llm_crdt", r["seed"])))))
                for r in records}
    plain = {r["seed"]: r["efficiency"] for r in records}
    return {"per_seed": per_seed, "summary": mean_ci(list(per_seed.values())),
            "minus_algorithm_3": mean_ci([per_seed[s] - plain[s] for s in per_seed]), "factors": list(DEFAULT_FACTORS)}


def q_guided_keys(profile) -> set[str]:
    """The cache keys of page 03's Q-guided evaluations (one per LLM-CRDT seed of the main comparison),
    computed without loading anything, so that ``uavdc cache gc`` keeps them."""
    from .. import cache
    from ..learn.crdt import DEFAULT_FACTORS
    from .registry import job_key, tasks
    code = cache.code_version(_Q_GUIDED_CODE)
    return {cache.entry_key("eval", _q_guided_config(p, job_key(p, job), DEFAULT_FACTORS), code)
            for p, job in tasks(profile, ("llm_crdt",))}


GREEDY_SPREADS = (0.0, 0.05, 0.1, 0.3, "uniform")
"""The candidates' spreads of :func:`critic_greedy` around the base action (0: the base itself;
"uniform": anywhere in the action box), in the action's normalised units ([-1, 1] a component)."""
GREEDY_BASES = ("behaviour", "dt")
"""The actions the candidates are drawn around: the training seed's SAC agent's (the behaviour policy
of its dataset, deterministic) and the LLM-CRDT model's own (Algorithm 3)."""
GREEDY_EPISODES = 20
"""Validation episodes of each training seed (the top of its seed range: never evaluation seeds)."""
GREEDY_CANDIDATES = 64
_GREEDY_CODE = ["uavdc_core.learn.crdt.control", "uavdc_core.sim.evaluation", __name__]


def _greedy_config(profile, seed: int, spreads, episodes: int, n_candidates: int) -> dict[str, Any]:
    """What a :func:`critic_greedy` entry's key hashes, computed without loading or training anything."""
    from . import experiments as ex
    from ..learn.agents import behaviour_key, validation_seeds
    from .registry import job_key

    job = ex.Job("llm_crdt", seed)
    ev = profile.evaluation
    return {"probe": "critic-greedy", "entry": job_key(profile, job),
            "behaviour": [behaviour_key(profile, job.dataset, ex.dataset_seed(job)), "selected"],
            "spreads": [str(s) for s in spreads], "seeds": validation_seeds(seed, episodes),
            "candidates": n_candidates, "system": profile.system.to_dict(), "torch_threads": ev.torch_threads}


def critic_greedy(profile, seed: int, spreads=GREEDY_SPREADS, episodes: int = GREEDY_EPISODES,
                  n_candidates: int = GREEDY_CANDIDATES) -> dict[str, dict[str, float]]:
    """The main comparison's LLM-CRDT model of training seed ``seed``, its critics flying
    :class:`~uavdc_core.learn.crdt.CriticGreedyController` around each of :data:`GREEDY_BASES` at each
    of ``spreads``: {base: {spread: mean return (MB/J)}} on ``episodes`` validation episodes of the
    seed, cached with the two models' keys. Where the critics' ranking holds, a spread beats its
    base (spread 0); where they extrapolate, it falls below it. The behaviour base is the agent
    that collected the model's dataset, at the checkpoint that collected it."""
    from .. import cache
    from . import experiments as ex
    from ..learn.agents import train_behaviour
    from ..learn.crdt import UNIFORM, CriticGreedyController, DTController, TrainedDT
    from ..sim.evaluation import evaluate, fixed_threads, make_env

    ev = profile.evaluation
    config = _greedy_config(profile, seed, spreads, episodes, n_candidates)

    def compute():
        crdt = ex.train(profile, ex.Job("llm_crdt", seed))
        agent = train_behaviour(profile, crdt.job.dataset, ex.dataset_seed(crdt.job), checkpoint="selected")
        model = TrainedDT.load(crdt.entry / "model")
        env = make_env(profile.system, layout_seed=ev.layout_seed)
        out: dict[str, dict[str, float]] = {}
        with fixed_threads(ev.torch_threads):
            for base in GREEDY_BASES:
                out[base] = {}
                for spread in spreads:
                    if spread == UNIFORM and base != GREEDY_BASES[0]:  # uniform draws ignore the base: one flight
                        out[base][str(spread)] = out[GREEDY_BASES[0]][str(spread)]
                        continue
                    policy = (DTController(model.model, model.cfg.context_len, model.default_target_return,
                                           model.cfg.precision) if base == "dt" else agent.model)
                    ctrl = CriticGreedyController(model, policy, spread, n_candidates, seed=seed)
                    out[base][str(spread)] = float(np.mean(evaluate(ctrl, env, config["seeds"])))
        return out

    return cache.cached_value("critic_greedy", config, compute, _GREEDY_CODE)


def greedy_keys(profile) -> set[str]:
    """The cache keys of page 03's critic-greedy probes (one per LLM-CRDT seed of the main comparison),
    computed without loading anything, so that ``uavdc cache gc`` keeps them."""
    from .. import cache
    code = cache.code_version(_GREEDY_CODE)
    return {cache.entry_key("critic_greedy", _greedy_config(profile, s, GREEDY_SPREADS, GREEDY_EPISODES,
                                                            GREEDY_CANDIDATES), code)
            for s in profile.evaluation.train_seeds}


def greedy_summary(profile, records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """:func:`critic_greedy` of each LLM-CRDT model of ``records`` (the main comparison's), and per base
    and spread the paired difference to the base (spread 0) over training seeds."""
    from ..sim.evaluation import mean_ci

    per_seed = {r["seed"]: critic_greedy(profile, r["seed"]) for r in records}
    spreads = [str(s) for s in GREEDY_SPREADS]
    minus_base = {base: {sp: mean_ci([g[base][sp] - g[base][spreads[0]] for g in per_seed.values()])
                         for sp in spreads[1:]} for base in GREEDY_BASES}
    return {"per_seed": per_seed, "spreads": spreads, "minus_base": minus_base, "episodes": GREEDY_EPISODES,
            "candidates": GREEDY_CANDIDATES}


TUNING_KINDS = ("critic", "weight_average", "critic_trust")
"""The committed records of book/tuning/, each of one script (:func:`tuning_records`)."""


def tuning_records(profile_name: str, folder=None, kind: str = "critic") -> list[dict[str, Any]]:
    """The committed records of a tuning script for a profile (``book/tuning/<kind>_<profile>.json``; empty
    when it was not run there), each scored on validation seeds, with the commit and CPU family that made
    it. ``kind="critic"``: ``scripts/tune_critic.py``, one per critic setting and training seed;
    ``kind="weight_average"``: ``scripts/probe_weight_average.py``, one per probed training run;
    ``kind="critic_trust"``: ``scripts/probe_critic_trust.py``, one per critic variant and training seed."""
    import json
    from pathlib import Path
    if kind not in TUNING_KINDS:
        raise ValueError(f"kind must be one of {TUNING_KINDS}, got {kind!r}")
    path = Path(folder or Path(__file__).resolve().parents[2] / "book" / "tuning") / f"{kind}_{profile_name}.json"
    return json.loads(path.read_text()) if path.is_file() else []


def tuning_summary(records: Sequence[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per setting (in the order first seen): the seeds, the mean validation return, the mean return of
    the seeds' datasets, the held-out critic evidence and the validation return per R^_1 asked for,
    each averaged over the seeds."""
    out: dict[str, dict[str, Any]] = {}
    for name in dict.fromkeys(r["variant"] for r in records):
        rs = [r for r in records if r["variant"] == name]
        mean = lambda f: float(np.mean([f(r) for r in rs]))  # noqa: E731
        out[name] = {"seeds": [r["seed"] for r in rs], "overrides": rs[0]["overrides"],
                     "validation_return": mean(lambda r: r["validation_return"]),
                     "per_seed": [r["validation_return"] for r in rs],
                     "dataset_return": mean(lambda r: r["dataset_return"]),
                     "q_over_return": mean(lambda r: r["critic"]["q_over_return"]),
                     "correlation": mean(lambda r: r["critic"]["correlation"]),
                     "pull": mean(lambda r: r["critic"]["pull"]),
                     "pull_positive_share": mean(lambda r: r["critic"]["pull_positive_share"]),
                     "by_target_return": {k: mean(lambda r, k=k: r["by_target_return"][k]) for k in rs[0]["by_target_return"]},
                     "train_wall_s": mean(lambda r: r["train_wall_s"]),
                     "made_by": sorted({(r["commit"], r["cpu_family"], r["precision"]) for r in rs})}
    return out

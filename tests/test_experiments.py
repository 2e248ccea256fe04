"""The job layer: prefetching many profiles' jobs in one pool, and profiles without learning curves."""
from __future__ import annotations

import collections

import numpy as np
import pytest

from uavdc_core.pipeline import experiments as ex
from uavdc_core import load_profile

TINY = {"behaviour.total_timesteps": 300, "behaviour.learning_starts": 100, "behaviour.eval_every": 150,
        "dataset.n_trajectories": 3, "baselines.steps": 20, "baselines.eval_every": 10, "evaluation.episodes": 2}


def test_prefetch_fills_the_cache_for_several_profiles(tmp_cache, monkeypatch):
    a = load_profile("smoke", TINY)
    b = load_profile("smoke", {**TINY, "system.n_devices": 10})
    # b's BC jobs need b's SAC dataset, which no task names: prefetch adds its agent and collects it.
    work = ex.tasks(a, ["td3", "bc"], [0]) + ex.tasks(b, ["bc"], [0, 1])
    assert not any(ex.is_cached(p, j, ("optimal",)) for p, j in work)
    ex.prefetch(work, ("optimal", "random"), workers=2, progress=False)
    assert all(ex.is_cached(p, j, ("optimal", "random")) for p, j in work)
    assert ex.is_cached(b, ex.Job("sac", 0), ("optimal",))

    def no_training(*args):
        raise AssertionError("a job was trained again after prefetch")

    monkeypatch.setattr(ex, "_build", no_training)
    out = ex.run(b, ["bc"], [0, 1], workers=2, progress=False)
    assert [r["seed"] for r in out["bc"]] == [0, 1]
    assert out["bc"][0]["curve"]["steps"][-1] == 20


def test_profile_without_learning_curves(tmp_cache):
    p = load_profile("smoke", {**TINY, "evaluation.curve_episodes": 0})
    assert ex.learning_curve_fn(p) is None
    out = ex.run(p, ["bc"], [0], workers=1, progress=False)
    assert out["bc"][0]["curve"] == {"steps": [], "returns": []} or not out["bc"][0]["curve"].get("steps")
    with pytest.raises(ValueError, match="evaluation.curve_episodes"):
        load_profile("smoke", {"evaluation.curve_episodes": -1})


@pytest.mark.parametrize("name", ["smoke", "cpu"])  # cpu: judged studies beside demonstrations
def test_book_work_holds_every_job_the_study_pages_ask_for(monkeypatch, name):
    """``make book`` trains studies.book_work() up front; a job missing from it would be computed
    lazily by its page (correct, but with idle cores), so the two must not drift apart."""
    from uavdc_core.pipeline import studies

    asked: set = set()
    monkeypatch.setattr(ex, "prefetch", lambda work, *a, **k: asked.update((p.to_dict().__repr__(), j) for p, j in work))
    monkeypatch.setattr(ex, "run", lambda *a, **k: collections.defaultdict(list))
    monkeypatch.setattr(ex, "train", lambda p, j: None)
    monkeypatch.setattr(ex, "evaluate_job", lambda *a, **k: [0.0])
    prof = load_profile(name)
    for parameter in studies.SWEEPS:
        studies.sweep(prof, parameter)
    studies.dataset_quality(prof)
    studies.dataset_quantity(prof)
    studies.lora_ranks(prof)
    studies.context_and_backbone(prof)
    studies.schedulers(prof)
    planned = {(p.to_dict().__repr__(), j) for p, j, *_ in studies.book_work(prof)}
    assert asked and asked <= planned, sorted(map(repr, asked - planned))[:3]


def test_a_missing_or_unknown_checkpoint_names_what_is_allowed(tmp_path):
    from uavdc_core.learn import agents, baselines, crdt

    (tmp_path / "model.pt").write_bytes(b"")
    with pytest.raises(ValueError, match=r"checkpoint must be one of \('last', 'half'\), got 'best'"):
        baselines.load_job(tmp_path, "best")
    with pytest.raises(ValueError, match="has no 'half' checkpoint \\(model_half.pt is missing\\)"):
        baselines.load_job(tmp_path, "half")
    with pytest.raises(ValueError, match="has no 'half' checkpoint \\(model_half.zip is missing\\)"):
        agents.load_job(tmp_path, "half")
    with pytest.raises(ValueError, match="has no 'last' checkpoint \\(dt.safetensors is missing\\)"):
        crdt.TrainedDT.load(tmp_path)


def test_the_plateau_test_is_paired_and_a_wide_interval_does_not_pass():
    flat = ex.plateau_test([1.70, 1.75, 1.72], [1.69, 1.74, 1.73])
    assert flat["status"] == "at plateau" and flat["at_plateau"]
    assert flat["margin"] == pytest.approx(0.05 * np.mean([1.70, 1.75, 1.72]))
    assert ex.plateau_test([1.9, 1.95, 1.92], [1.6, 1.64, 1.63])["status"] == "still rising"
    assert ex.plateau_test([1.6, 1.64, 1.63], [1.9, 1.95, 1.92])["status"] == "falling"
    # a noisy method (TD3-like): a small mean change inside a wide interval is undetermined, not a plateau
    noisy = ex.plateau_test([0.3, 1.6, 0.9], [0.4, 1.5, 0.92])
    assert noisy["status"] == "undetermined" and not noisy["at_plateau"] and "about 27 training seeds" in noisy["decide"]
    noisier = ex.plateau_test([0.3, 1.6, 0.9], [0.5, 1.4, 0.92])
    assert noisier["status"] == "undetermined" and "disagree so much that only about" in noisier["decide"]
    close = ex.plateau_test([1.70, 1.75, 1.72], [1.64, 1.79, 1.67])   # a few more seeds would settle it
    assert close["status"] == "undetermined" and "about 6 training seeds" in close["decide"]
    beyond = ex.plateau_test([0.3, 1.6, 0.9], [0.5, 1.2, 0.7])    # mean change beyond the margin, wide interval
    assert beyond["status"] == "undetermined" and "larger budget" in beyond["decide"]
    # the seeds agree, but their mean change sits near the margin: more seeds cannot help, more budget may
    near = ex.plateau_test([1.0 - 0.042, 1.0 - 0.024, 1.0 - 0.038], [1.0, 1.0, 1.0], margin=0.037)
    assert near["status"] == "undetermined" and "but only" in near["decide"] and "the cheaper test" in near["decide"]
    # one seed has no interval: never at plateau
    assert ex.plateau_test([1.7], [1.7])["status"] == "undetermined"
    # the same scores, unpaired in their order, give another answer: the test pairs seed by seed
    assert ex.plateau_test([1.70, 1.75, 1.72], [1.74, 1.73, 1.69])["status"] != "at plateau"


def test_the_seeds_that_would_settle_a_plateau_test_count_t_at_their_own_degrees_of_freedom():
    """Review 4, item 4: with two seeds changing by +0.01107 and -0.00851 and 0.00181 of room inside
    the margin, the interval t(n - 1) sd / sqrt(n) fits at about 226 seeds; keeping two seeds' t
    (12.7) at every n gave 9476."""
    from scipy import stats
    sd = float(np.std([0.01107, -0.00851], ddof=1))
    n = ex.seeds_to_settle(sd, 0.00181)
    assert 220 <= n <= 232
    assert stats.t.ppf(0.975, n - 1) * sd / np.sqrt(n) < 0.00181
    assert stats.t.ppf(0.975, n - 6) * sd / np.sqrt(n - 5) >= 0.00181     # and hardly fewer would do
    assert ex.seeds_to_settle(0.0, 0.1) is None and ex.seeds_to_settle(0.1, 0.0) is None
    wide = ex.plateau_test([1.0 + 0.01107, 1.0 - 0.00851], [1.0, 1.0], margin=0.00309)
    assert "would settle it" in wide["decide"] and "9476" not in wide["decide"]


def test_paired_difference_pairs_by_seed():
    records = {"a": [{"seed": 0, "efficiency": 1.0}, {"seed": 1, "efficiency": 2.0}],
               "b": [{"seed": 1, "efficiency": 1.5}, {"seed": 0, "efficiency": 0.9}]}
    d = ex.paired_difference(records, "a", "b")
    assert d["values"] == pytest.approx([0.1, 0.5]) and d["seeds"] == [0, 1]
    with pytest.raises(ValueError, match="share no training seed"):
        ex.paired_difference({"a": [{"seed": 0, "efficiency": 1.0}], "b": [{"seed": 1, "efficiency": 1.0}]}, "a", "b")


def test_the_budget_check_plays_its_own_validation_episodes(tmp_cache):
    """``evaluation.check_episodes``: both checkpoints of the budget check on that many validation
    episodes of each training seed -- the same episodes for half and full, none of them an
    evaluation, training or collection episode; without it the check reuses the evaluation."""
    from uavdc_core.data.collection import DatasetConfig, collection_seeds
    from uavdc_core.learn.agents import training_seeds, validation_seeds
    from uavdc_core.pipeline import registry

    p = load_profile("smoke", {**TINY, "evaluation.check_episodes": 3})
    assert registry.eval_pairs(["optimal"], ["last", "half"]) == (
        ("optimal", "last", "evaluation"), ("optimal", "half", "check"), ("optimal", "last", "check"))
    for seed in (0, 1):
        check = registry.episode_seeds(p, ex.Job("bc", seed), "check")
        assert check == validation_seeds(seed, 3)
        others = (set(p.evaluation.seeds) | set(training_seeds(seed, 1000))
                  | set(collection_seeds(p, p.section("dataset", DatasetConfig), seed)))
        assert not set(check) & others
    pairs = registry.eval_pairs(["optimal"], ["last", "half"])
    assert len(ex.eval_keys(p, ex.Job("bc", 0), "k", pairs)) == 3
    # without check_episodes, the full budget's check is the evaluation itself: one entry, not two
    no_check = load_profile("smoke", {**TINY, "evaluation.check_episodes": 0})
    assert len(ex.eval_keys(no_check, ex.Job("bc", 0), "k", pairs)) == 2
    with pytest.raises(ValueError, match=r"episodes must be one of \('evaluation', 'check'\), got 'test'"):
        registry.episode_seeds(p, ex.Job("bc", 0), "test")
    with pytest.raises(ValueError, match="evaluation.check_episodes"):
        load_profile("smoke", {"evaluation.check_episodes": -1})

    records = ex.run(p, ["bc"], [0, 1], workers=1, progress=False, budget_check=True)
    for r in records["bc"]:
        trained = ex.train(p, ex.Job("bc", r["seed"]))
        half = ex.evaluate_job(p, trained, "optimal", "half", "check")
        full = ex.evaluate_job(p, trained, "optimal", "last", "check")
        assert len(half) == len(full) == 3 and len(r["returns"]) == p.evaluation.episodes
        assert r["efficiency_half"] == pytest.approx(float(np.mean(half)))
        assert r["efficiency_check"] == pytest.approx(float(np.mean(full)))
    check = ex.budget_check(records)["bc"]
    assert check["episodes"] == 3
    assert check["full"] == pytest.approx(np.mean([r["efficiency_check"] for r in records["bc"]]))
    assert check["per_seed_change"] == pytest.approx([r["efficiency_check"] - r["efficiency_half"] for r in records["bc"]])


def test_a_study_is_at_its_plateau_only_where_every_point_is():
    """studies.budget_checks: page 03's test at each point; a method is at its plateau only if it
    is at every point, and the points where it is not are named."""
    from uavdc_core.pipeline import studies

    def recs(full, half):
        return [{"seed": s, "efficiency": f, "efficiency_check": f, "efficiency_half": h, "returns": [f]}
                for s, (f, h) in enumerate(zip(full, half))]

    prof = load_profile("smoke")
    points = {0.2: (prof, {"fraction": 0.2}), 1.0: (prof, {})}
    results = {0.2: {"dt": recs([1.0, 1.3, 1.2], [0.7, 0.9, 0.8]), "bc": recs([1.70, 1.75, 1.72], [1.69, 1.74, 1.73])},
               1.0: {"dt": recs([1.70, 1.75, 1.72], [1.69, 1.74, 1.73]), "bc": recs([1.70, 1.75, 1.72], [1.69, 1.74, 1.73])}}
    check = studies.budget_checks(points, results, label=lambda f: f"{100 * f:.0f} %")
    assert check["points"]["20 %"]["dt"]["status"] == "still rising" and check["points"]["100 %"]["dt"]["at_plateau"]
    assert check["methods"]["bc"] == {"at_plateau": True, "not_at_plateau": [], "status": "at plateau"}
    assert not check["methods"]["dt"]["at_plateau"] and check["methods"]["dt"]["not_at_plateau"] == ["20 %"]
    other = studies.budget_checks({"td3": (prof, {"dataset": "td3"})}, {"td3": {"dt": results[1.0]["dt"]}})
    merged = studies.merged_checks(check, other)
    assert set(merged["points"]) == {"20 %", "100 %", "td3"} and merged["methods"]["dt"]["not_at_plateau"] == ["20 %"]
    assert "1 of 3 points" in merged["methods"]["dt"]["status"]
    with pytest.raises(ValueError, match="share point labels"):
        studies.merged_checks(check, check)


def test_a_study_is_judged_or_a_demonstration():
    """At cpu the four studies of the design card train at the main comparison's budgets and seeds
    (their point with the main comparison's settings is its job: the same key) with their own budget
    check; the sweeps are demonstrations at smaller budgets with one seed. Without overrides every
    study is judged."""
    from uavdc_core.learn.crdt import DTConfig
    from uavdc_core.pipeline import studies
    from uavdc_core.pipeline.registry import Job, job_key

    assert all(studies.checked(p, s) for p in ("smoke", "full") for s in studies.STUDIES)
    for s in ("dataset", "lora", "context"):
        assert studies.checked("cpu", s) and studies.study_seeds("cpu", s) == [0, 1, 2]
    for s in ("sweeps", "schedulers"):
        assert not studies.checked("cpu", s) and studies.study_seeds("cpu", s) == [0]
        assert studies.study_profile("cpu", s).section("dt", DTConfig, variant="llm_crdt").steps == 120
    cpu = load_profile("cpu")
    main = job_key(cpu, Job("llm_crdt", 1))
    (rank_16,) = [(p, f) for r, (p, f) in studies.lora_points(cpu).items() if r == 16]
    assert job_key(rank_16[0], Job("llm_crdt", 1, **rank_16[1])) == main
    assert job_key(studies.sweep_profile(cpu, "n_devices", 100), Job("llm_crdt", 1)) != main  # smaller budgets
    judged = {t[1].seed for t in studies.book_work(cpu) if t[1].dt_overrides}
    assert judged == {0, 1, 2}
    # a results file from before the field: every study took the overrides
    assert studies.overrides_in({"overrides": {"dt.steps": 3}}, "lora") == {"dt.steps": 3}
    assert studies.overrides_in({"overrides": {"dt.steps": 3}, "demonstrations": ["sweeps"]}, "lora") == {}
    with pytest.raises(ValueError, match=r"studies.demonstrations must be a non-empty list of one of \('sweeps'"):
        load_profile("smoke", {"studies.demonstrations": ["sweep"]})
    with pytest.raises(ValueError, match="study must be one of"):
        studies.checked("cpu", "fig5")


def test_a_study_page_shows_its_budget_check_or_its_smaller_budgets():
    from uavdc_core.report import pages

    check = {"points": {"20 %": {"dt": {"half": 0.8, "full": 1.17, "change": 0.37, "change_ci95": 0.05, "margin": 0.06,
                                        "status": "still rising", "decide": ""}}},
             "methods": {"dt": {"at_plateau": False, "not_at_plateau": ["20 %"], "status": "not shown"}}}
    shown = pages.budget_table(check, {}, "p05-budgets", episodes="4 validation episodes of each training seed").data
    assert "| 20 % · DT |" in shown and "still rising" in shown and "0.370 ± 0.050" in shown
    assert "No model is shown at its plateau at any point" in shown and "tbl-p05-budgets" in shown   # B19-5
    smaller = pages.budget_table(None, {"dt.steps": 120}, "p05-budgets").data
    assert "studies.overrides" in smaller and "120" in smaller

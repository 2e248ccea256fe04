"""The critic's tuning on validation seeds (scripts/tune_critic.py, issue 21): its records, their summary,
and that no record ever scored a model on the book's evaluation seeds."""
from __future__ import annotations

import json

import numpy as np
import pytest

from uavdc_core import load_profile
from uavdc_core.pipeline import critic


def _record(variant, seed, val, q=1.0):
    return {"variant": variant, "seed": seed, "overrides": {"lam": 1.0}, "validation_return": val,
            "dataset_return": 1.5, "critic": {"q_over_return": q, "correlation": 0.9, "pull": 0.01,
                                             "pull_positive_share": 0.5},
            "by_target_return": {"max": val, "mean": val - 0.1}, "train_wall_s": 10.0,
            "commit": "abc", "cpu_family": "F", "precision": "bf16"}


def test_tuning_summary_means_over_seeds_per_setting():
    s = critic.tuning_summary([_record("a", 0, 1.0, 0.5), _record("b", 0, 2.0), _record("a", 1, 3.0, 1.5)])
    assert list(s) == ["a", "b"]
    assert s["a"]["seeds"] == [0, 1] and s["a"]["validation_return"] == pytest.approx(2.0)
    assert s["a"]["q_over_return"] == pytest.approx(1.0) and s["a"]["by_target_return"]["mean"] == pytest.approx(1.9)
    assert s["a"]["made_by"] == [("abc", "F", "bf16")]


def test_committed_tuning_never_used_evaluation_seeds():
    records = critic.tuning_records("cpu")
    assert records, "book/tuning/critic_cpu.json is committed: page 03 of the cpu book shows it"
    ev = load_profile("cpu").evaluation
    assert len({(r["variant"], r["seed"]) for r in records}) == len(records)
    for r in records:
        assert not set(r["validation_seeds"]) & set(ev.seeds), r["variant"]
        assert max(r["validation_seeds"]) < ev.seed_base
        for k, v in r["overrides"].items():   # each record ran the setting its name stands for
            assert r["dt"][k] == v, (r["variant"], k)
        assert np.isfinite(r["validation_return"])


def test_committed_weight_average_probe_used_validation_seeds_and_shows_the_jitter():
    """book/tuning/weight_average_cpu.json (scripts/probe_weight_average.py), the evidence for dt.ema: no
    evaluation seed, and along every run the average moves less from row to row than the last iterate."""
    import json
    from pathlib import Path
    records = json.loads((Path(__file__).resolve().parents[1] / "book/tuning/weight_average_cpu.json").read_text())
    ev = load_profile("cpu").evaluation
    assert records
    for r in records:
        assert not set(r["validation_seeds"]) & set(ev.seeds) and max(r["validation_seeds"]) < ev.seed_base
        assert r["dt"]["ema"] == 0.0 and r["done"]
        last = np.array([row["last iterate"] for row in r["rows"]])
        avg = np.array([row["average 0.99"] for row in r["rows"]])
        assert np.abs(np.diff(avg)).mean() < np.abs(np.diff(last)).mean(), (r["method"], r["seed"])


def _trust_record(variant, seed, base, far, near=None):
    returns = {"0.0": base, "0.1": base if near is None else near, "0.3": far}
    return {"variant": variant, "seed": seed, "overrides": {}, "commit": "abcdef0123", "cpu_family": "F",
            "probe": {"returns": returns, "q_over_return": 0.9, "validation_seeds": [9_990 + seed]}}


def test_a_critic_variant_is_chosen_only_where_it_beats_the_agent_where_the_papers_critics_fail():
    """Issue 33's rule, fixed before the probe ran: the paper's twin critics fail at 0.3 (their mean
    below the base); a variant whose paired interval there lies above zero is trusted and chosen,
    one above zero only at 0.1 is not; page 03 says which and marks the trusted cells."""
    from types import SimpleNamespace

    from uavdc_core.pipeline import critic_trust as ct
    from uavdc_core.report import offline_comparison as p03

    paper, good, near = ct.PAPER_VARIANT, "min of 10", "CQL, near only"
    records = [_trust_record(paper, s, 1.6, 1.2 + 0.1 * s) for s in range(3)]
    records += [_trust_record(good, s, 1.6, 1.8 + 0.01 * s) for s in range(3)]
    records += [_trust_record(near, s, 1.6, 1.0, near=1.7 + 0.01 * s) for s in range(3)]
    summary = ct.trust_summary(records)
    ch = ct.choice(summary)
    assert ch["failing"] == ["0.3"] and ch["trusted"] == [good] and ch["chosen"] == good
    assert ch["trusted_at"][near] == ["0.1"]
    c = SimpleNamespace(trust=summary, profile=SimpleNamespace(name="cpu"), data_spread={
        s: {"std": [0.1, 0.2, 0.3], "median_norm": 0.2 + 0.1 * s} for s in range(3)})
    words = p03.trust_text(c).markdown
    assert "a dataset action lies a median 0.20–0.40 from its agent's" in words
    assert f"{ct.candidate_distance(0.3):.2f} at σ = 0.3" in words and ct.candidate_distance(0.3) == pytest.approx(0.461, abs=1e-3)
    assert "fall below the SAC agent (mean over seeds) at σ = 0.3" in words and "{numref}`tbl-p03-trust`" in words and f"**{good}**" in words
    assert f"{near} at σ = 0.1" in words
    # 0.08 and 0.15 lie within the data's 0.20-0.40, 0.46 beyond it: only σ = 0.3 asks about untried actions
    assert "at σ = 0.3 the candidates lie beyond the data's own noise" in words and "σ = 0.1 the candidates" not in words
    table = p03.trust_table(c)
    assert table.rows[good]["σ = 0.3 − base (MB/J)"].endswith("✓")
    assert not table.rows[near]["σ = 0.3 − base (MB/J)"].endswith("✓") and "abcdef0" in table.caption
    no_gain = ct.choice(ct.trust_summary(records[:3] + records[6:]))
    assert no_gain["chosen"] is None and "none is chosen" in p03.trust_text(SimpleNamespace(trust=ct.trust_summary(
        records[:3] + records[6:]), profile=c.profile, data_spread={})).markdown
    assert p03.trust_text(SimpleNamespace(trust={}, profile=c.profile, data_spread={})) is None


def test_page_03_says_what_every_critic_tried_leaves_for_eq_25():
    """Issue 33's account: the largest mean gain of any variant's greedy choice where the paper's critics
    do not fail, as a share of its base, against the spreads where they do."""
    from uavdc_core.pipeline import critic_trust as ct
    from uavdc_core.report.critic_trust_page import room_words
    paper = ct.PAPER_VARIANT
    records = [_trust_record(paper, s, 1.6, 1.2 + 0.1 * s, near=1.62) for s in range(3)]
    records += [_trust_record("SARSA", s, 1.6, 1.0, near=1.68) for s in range(3)]
    words = room_words(ct.trust_summary(records))
    assert "the largest mean gain of a greedy choice near the data is +0.080 MB/J (+5.0 % of the agent's 1.600), by SARSA at σ = 0.1" in words
    assert "at σ = 0.3, every one falls below the agent on the mean (−0.600 to −0.300 MB/J)" in words
    assert "leaves eq. (25) 5.0 % to pull the DT towards, against the 29.5 % over DT" in words
    assert room_words(ct.trust_summary([_trust_record(paper, s, 1.6, 1.7) for s in range(3)])) == ""


def test_the_committed_critic_trust_probe_flew_validation_episodes_only():
    records = critic.tuning_records("cpu", kind="critic_trust")
    ev = load_profile("cpu").evaluation
    assert len({(r["variant"], r["seed"]) for r in records}) == len(records)
    for r in records:
        seeds = r["probe"]["validation_seeds"]
        assert seeds and not set(seeds) & set(ev.seeds) and max(seeds) < ev.seed_base, r["variant"]
    with pytest.raises(ValueError, match="kind must be one of"):
        critic.tuning_records("cpu", kind="critics")


def test_the_claims_page_has_a_beyond_the_paper_row_for_the_critic_variants():
    """Issue 33, item 4: "Critic regularisation helps" keeps the paper's method; where the probe ran, a
    separate row says whether a critic variant was trusted, which, and that none is judged untrained."""
    from uavdc_core.pipeline import critic_trust as ct
    from uavdc_core.report.audit import BEYOND_CRITIC, beyond_critic_row
    from uavdc_core.report.results import OfflineComparisonResults
    from uavdc_core.report.verdicts import MEASURED

    def r03(trust):
        return OfflineComparisonResults(methods={}, reference={}, upper_bound=1.0, behaviour_dataset={},
                                        critic_trust=trust, origin_keys={"profile": "cpu"})

    paper, good = ct.PAPER_VARIANT, "min of 10"
    records = [_trust_record(paper, s, 1.6, 1.2 + 0.1 * s) for s in range(3)]
    none = ct.trust_summary(records + [_trust_record("CQL", s, 1.6, 1.0) for s in range(3)])
    row = beyond_critic_row(r03({"variants": none, "choice": ct.choice(none)}))
    assert row.claim == BEYOND_CRITIC and row.verdict == MEASURED
    assert "fall below the SAC agent at σ = 0.3; trusted there: none" in row.ours and "no variant tried" in row.note
    some = ct.trust_summary(records + [_trust_record(good, s, 1.6, 1.8 + 0.01 * s) for s in range(3)])
    row = beyond_critic_row(r03({"variants": some, "choice": ct.choice(some)}))
    assert f"chosen: {good}" in row.ours and "no verdict" in row.note
    assert beyond_critic_row(r03(None)) is None  # no probe at the profile: no row


def _stub_run(profile, variant, seed):
    return {"variant": variant, "seed": seed, "profile": profile}


def test_the_tuning_scripts_loop_resumes_and_names_what_is_allowed(tmp_path, capsys):
    """uavdc_core.pipeline.tuning: a record per (variant, seed), written as it lands; a second run
    does only what is missing; an unknown variant is an error naming the allowed ones."""
    from uavdc_core.pipeline.tuning import run_variants, variant_parser

    variants, out = {"a": {}, "b": {"lam": 0.0}}, tmp_path / "records.json"
    ap = variant_parser("test", variants, [0, 1])
    assert run_variants(ap, ap.parse_args(["--variants", "a"]), variants, _stub_run, out, "t", str) == 0
    assert sorted((r["variant"], r["seed"]) for r in json.loads(out.read_text())) == [("a", 0), ("a", 1)]
    run_variants(ap, ap.parse_args(["--profile", "smoke"]), variants, _stub_run, out, "t", str, seeds_first=True)
    records = json.loads(out.read_text())
    assert [(r["variant"], r["seed"]) for r in records][2:] in ([("b", 0), ("b", 1)], [("b", 1), ("b", 0)])
    assert "2 runs to do, 2 done" in capsys.readouterr().out and records[-1]["profile"] == "smoke"
    with pytest.raises(SystemExit):
        run_variants(ap, ap.parse_args(["--variants", "c"]), variants, _stub_run, out, "t", str)
    assert "allowed: ['a', 'b']" in capsys.readouterr().err

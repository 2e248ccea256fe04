"""CPU families and precision: 'auto' follows what the CPU computes natively, the resolved precision
is part of a job's key and of every results file, and results of two families are never mixed."""
import json
import os
import re
import subprocess
import sys

import pytest

from uavdc_core import provenance
from uavdc_core.pipeline import experiments as ex

LIMITED_TO_AVX2 = {"ATEN_CPU_CAPABILITY": "avx2", "ONEDNN_MAX_CPU_ISA": "AVX2", "MKL_ENABLE_INSTRUCTIONS": "AVX2"}


@pytest.mark.parametrize("native, expected", [(False, "fp32"), (True, "bf16")])
def test_auto_resolves_by_native_bf16_and_the_key_follows(monkeypatch, native, expected):
    from uavdc_core.learn.crdt import DTConfig

    keys = {}
    for simulated in (native, not native):
        monkeypatch.setattr(provenance, "native_bf16", lambda simulated=simulated: simulated)
        keys[simulated] = {m: ex.job_key("cpu", ex.Job(m, 0)) for m in ("llm_crdt", "dt", "bc")}
    monkeypatch.setattr(provenance, "native_bf16", lambda: native)
    assert DTConfig(precision="auto").precision == expected
    assert DTConfig(precision="fp32").precision == "fp32" and DTConfig(precision="bf16").precision == "bf16"
    assert DTConfig(precision="auto", device="cpu").to_dict()["precision"] == expected   # the key's field
    for m in ("llm_crdt", "dt"):
        assert keys[True][m] != keys[False][m], m       # another precision is another model
    assert keys[True]["bc"] == keys[False]["bc"]        # the MLP baselines have no precision


def test_a_bad_precision_names_the_field_and_the_choices():
    from uavdc_core.learn.crdt import DTConfig

    with pytest.raises(ValueError, match=r"dt.precision must be one of .*'auto'.*got 'fp16'"):
        DTConfig(precision="fp16")
    with pytest.raises(ValueError, match="precision must be one of"):
        provenance.resolve_precision("half")


def test_kernels_limited_to_avx2_are_another_family_without_native_bf16():
    """On any x86 machine: the variables that limit torch's kernels to AVX2 make it report an AVX2
    family without native bf16, and 'auto' then resolves to fp32 (on an AMX machine this is the
    emulation the closing notes measure: bf16 matmuls 40-65x slower than fp32)."""
    import platform
    if platform.machine() not in ("x86_64", "AMD64"):  # deliberate: an ARM laptop has no AVX2 to limit to
        pytest.skip("AVX2 limits apply to x86 CPUs only")
    code = ("import json; from uavdc_core import provenance as p; "
            "print(json.dumps(p.describe('auto')))")
    out = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **LIMITED_TO_AVX2),
                         capture_output=True, text=True, check=True)
    d = json.loads(out.stdout)
    assert d["cpu_capability"] == "AVX2" and d["native_bf16"] is False and d["dt_precision"] == "fp32"
    assert d["cpu_family"].startswith("AVX2 (limited: ATEN_CPU_CAPABILITY=avx2")
    assert d["cpu_family"] != provenance.cpu_family()   # never the unlimited machine's family


def test_onednn_limited_below_bf16_has_no_native_bf16(monkeypatch):
    monkeypatch.setenv("ONEDNN_MAX_CPU_ISA", "AVX2")
    assert provenance.native_bf16() is False
    assert provenance.resolve_precision("auto", "cpu") == "fp32"
    assert "(limited: ONEDNN_MAX_CPU_ISA=AVX2)" in provenance.cpu_family()


def test_explicit_bf16_warns_once_with_the_measured_slowdown(monkeypatch):
    monkeypatch.setattr(provenance, "native_bf16", lambda: False)
    monkeypatch.setattr(provenance, "bf16_slowdown", lambda: 42.0)
    monkeypatch.setattr(provenance, "_WARNED", set())
    with pytest.warns(RuntimeWarning, match="42x slower than fp32"):
        provenance.warn_if_emulated("bf16", "cpu")
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        provenance.warn_if_emulated("bf16", "cpu")     # once per process
        provenance.warn_if_emulated("fp32", "cpu")


def test_results_files_record_family_and_precision_and_are_not_mixed(tmp_path, monkeypatch):
    from dataclasses import dataclass

    from uavdc_core import load_profile
    from uavdc_core.report.results import PageResults, Results, StaleResults

    @dataclass(kw_only=True)
    class Page(PageResults):
        x: float

    monkeypatch.setenv("UAVDC_RESULTS", str(tmp_path))
    prof = load_profile("cpu")
    path = Page(x=1.0).save(prof, "03_offline_comparison")
    r = json.loads(path.read_text())
    assert r["cpu_family"] == provenance.cpu_family()
    assert r["dt_precision"] == provenance.resolve_precision("auto") and r["commit"] == provenance.commit()
    other = Page(x=2.0).save(prof, "07_lora_rank")
    results = Results(prof.results_name)
    assert results[Page, "03_offline_comparison"].x == 1.0 and results[Page, "07_lora_rank"].x == 2.0
    elsewhere = "AVX2" if provenance.cpu_family() != "AVX2" else "AVX512+AMX"  # a family other than this machine's
    other.write_text(json.dumps(json.loads(other.read_text()) | {"cpu_family": elsewhere}))
    mixed = Results(prof.results_name)
    mixed.get(Page, "03_offline_comparison")
    with pytest.raises(StaleResults, match=f"07_lora_rank was written with CPU family {re.escape(elsewhere)}"):
        mixed.get(Page, "07_lora_rank")


def test_rates_are_kept_per_cpu_family(tmp_path):
    from uavdc_core.pipeline import jobs

    rows = [{"method": "dt", "seconds_per_unit": 1.0, "cpu_family": "AVX2", "unit_formula": 2},
            {"method": "dt", "seconds_per_unit": 3.0, "cpu_family": "AVX512+AMX", "unit_formula": 2},
            {"method": "bc", "seconds_per_unit": 5.0}]            # a line from before families were kept
    (tmp_path / jobs.RATES_FILE).write_text("".join(json.dumps(r) + "\n" for r in rows) + '{"method": "dt", "sec')
    assert jobs.rates(tmp_path, "AVX2") == {"dt": 1.0}
    assert jobs.rates(tmp_path, "AVX512+AMX") == {"dt": 3.0}


def test_a_rate_counts_the_jobs_cpu_seconds_not_the_wall_clock(tmp_cache, monkeypatch):
    """On a busy machine a job waits for a core: its wall time grows, its own CPU time does not. A
    job whose training sleeps 1 s records far less than 1 s; a wall-clock row written before CPU
    time was kept still loads, and counts only until its method has a CPU-timed one."""
    import time

    from uavdc_core.learn import agents
    from uavdc_core.pipeline import jobs

    def sleeping(method, cfg, inputs, folder):
        time.sleep(1.0)
        return {"wall_s": 1.0, "n_trainable": 1, "n_total": 1, "curve": {}, "log": {}, "info": {}}

    monkeypatch.setattr(agents, "train_job", sleeping)
    prof, job = ex.load_profile("smoke"), ex.Job("td3", 0)
    units = ex.budget_units(prof, job)
    tmp_cache.mkdir(parents=True)
    old = {"method": "td3", "rate_key": "td3/lean", "seconds_per_unit": 1.0 / units,
           "cpu_family": provenance.cpu_family()}
    (tmp_cache / jobs.RATES_FILE).write_text(json.dumps(old) + "\n")
    assert jobs.rates() == {"td3/lean": pytest.approx(1.0 / units)}
    ex.train(prof, job)
    jobs.record_rate(jobs.Node(ex.job_key(prof, job), prof, job))
    row = json.loads((tmp_cache / jobs.RATES_FILE).read_text().splitlines()[-1])
    assert row["wall_s"] == 1.0 and row["cpu_s"] < 0.5  # it slept
    assert row["seconds_per_unit"] == pytest.approx(row["cpu_s"] / units) and row["rate_key"] == "td3/lean"
    assert jobs.rates() == {"td3/lean": pytest.approx(row["seconds_per_unit"])}


def test_a_behaviour_agent_is_priced_by_its_backends_rate(tmp_cache):
    """SB3's agents and the lean ones cost different seconds a step: a plan prices each by the runs
    of its own backend (built-in, then measured), and a row that names no backend prices neither."""
    from uavdc_core.pipeline import jobgraph, registry
    job = ex.Job("sac", 0)
    lean, sb3 = ex.load_profile("cpu", {"behaviour.backend": "lean"}), ex.load_profile("cpu")
    units = ex.budget_units(sb3, job)
    node = lambda p: jobgraph.Node(ex.job_key(p, job), p, job)  # noqa: E731
    assert jobgraph._seconds(node(lean), {}) == pytest.approx(registry.LEAN_SECONDS_PER_UNIT["sac"] * units)
    assert jobgraph._seconds(node(sb3), {}) == pytest.approx(registry.SECONDS_PER_UNIT["sac"] * units)
    rows = [{"method": "sac", "seconds_per_unit": 1.0, "cpu_family": provenance.cpu_family()},  # no backend
            {"method": "sac", "rate_key": "sac/lean", "units": units, "cpu_s": 2.0 * units,
             "seconds_per_unit": 2.0, "cpu_family": provenance.cpu_family()}]
    tmp_cache.mkdir(parents=True)
    (tmp_cache / jobgraph.RATES_FILE).write_text("".join(json.dumps(r) + "\n" for r in rows))
    measured = jobgraph.rate_rows(None, None)
    assert jobgraph._seconds(node(lean), measured) == pytest.approx(2.0 * units)
    assert jobgraph._seconds(node(sb3), measured) == pytest.approx(registry.SECONDS_PER_UNIT["sac"] * units)


def test_a_rate_measured_on_a_far_smaller_run_does_not_price_a_large_one(tmp_cache):
    """A smoke job's seconds per unit are mostly its fixed costs: they price jobs up to RATE_SCALE
    times its budget, not a cpu job's; rows from before the units were kept apply to every job."""
    from uavdc_core.pipeline import jobgraph

    tmp_cache.mkdir(parents=True)
    fam = provenance.cpu_family()
    rows = [{"method": "dt", "seconds_per_unit": 1e-2, "cpu_s": 1.0, "units": 100, "cpu_family": fam, "unit_formula": 2},
            {"method": "dt", "seconds_per_unit": 1e-4, "cpu_s": 1.0, "units": 10_000, "cpu_family": fam, "unit_formula": 2},
            {"method": "bc", "seconds_per_unit": 5e-3, "cpu_s": 1.0, "cpu_family": fam}]
    (tmp_cache / jobgraph.RATES_FILE).write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert jobgraph.rates(units=1000)["dt"] == pytest.approx((1e-2 + 1e-4) / 2)  # both within 10x
    assert jobgraph.rates(units=20_000) == {"dt": pytest.approx(1e-4), "bc": pytest.approx(5e-3)}
    assert "dt" not in jobgraph.rates(units=10 ** 6)  # only the built-in rate prices it
    assert jobgraph.rates()["dt"] == pytest.approx((1e-2 + 1e-4) / 2)


def test_the_plan_says_its_cost_before_a_run(tmp_cache, monkeypatch):
    from uavdc_core.pipeline import jobs

    nodes = jobs.book_graph("smoke")
    todo = [n for n in nodes.values() if not n.cached]
    line = jobs.estimate_line(todo, 2)
    assert "core-hours" in line and "on 2 workers" in line and provenance.cpu_family() in line
    one, two = jobs.wall_estimate(todo, 1), jobs.wall_estimate(todo, 2)
    assert one == pytest.approx(sum(n.seconds for n in todo))
    assert max(n.seconds for n in todo) <= two < one
    # an fp32 DT is planned slower than a bf16 one
    monkeypatch.setattr(provenance, "native_bf16", lambda: True)
    bf16 = ex.builtin_rate(ex.load_profile("cpu"), ex.Job("dt", 0))
    monkeypatch.setattr(provenance, "native_bf16", lambda: False)
    fp32 = ex.builtin_rate(ex.load_profile("cpu"), ex.Job("dt", 0))
    assert fp32 == ex.FP32_SECONDS_PER_UNIT["dt"] and fp32 > bf16


def test_a_dt_jobs_units_count_a_one_block_step_as_measured():
    """A one-block DT runs its block at the K state tokens of 3K (backbones.hidden_at), and its encoder,
    critics and optimiser do not grow with the blocks: the plan's units count a one-block step as
    ONE_BLOCK_UNITS blocks and each block more as a whole one, so an eight-block step costs what
    bench_cost.py measured (11.2 one-block steps at K = 10), not the 15 of the last block alone."""
    from uavdc_core.pipeline import registry

    prof, job = ex.load_profile("cpu"), ex.Job("llm_crdt", 0)
    one, eight = ex.budget_units(prof, job), ex.budget_units(prof.override({"dt.n_layers": 8}), job)
    cfg = ex.LEARNERS["llm_crdt"].config(prof, job)
    per_block = cfg.steps * cfg.batch_size * cfg.context_len
    assert cfg.n_layers == 1 and 0.5 < registry.ONE_BLOCK_UNITS < 1
    assert one == int(per_block * registry.ONE_BLOCK_UNITS) and eight == int(per_block * (7 + registry.ONE_BLOCK_UNITS))
    assert eight / one == pytest.approx(11.2, rel=0.02)


def test_a_rates_row_of_the_old_units_prices_a_one_block_job_as_it_did(tmp_cache):
    """A DT row recorded before UNIT_FORMULA 2 counted a one-block step as 0.5 blocks: read in today's
    units it prices the same one-block job at the same seconds; an MLP learner's row is as it was, and
    a row in today's units is read as written."""
    from uavdc_core.pipeline import jobgraph, registry

    tmp_cache.mkdir(parents=True)
    fam = provenance.cpu_family()
    prof, job = ex.load_profile("cpu"), ex.Job("llm_crdt", 0)
    units = ex.budget_units(prof, job)
    old_units = units * 0.5 / registry.ONE_BLOCK_UNITS
    rows = [{"method": "llm_crdt", "seconds_per_unit": 500.0 / old_units, "cpu_s": 500.0, "units": old_units,
             "cpu_family": fam},
            {"method": "bc", "seconds_per_unit": 5e-3, "cpu_s": 10.0, "units": 2000, "cpu_family": fam}]
    (tmp_cache / jobgraph.RATES_FILE).write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert jobgraph.rates(units=units)["llm_crdt"] * units == pytest.approx(500.0)
    assert jobgraph.rates(units=2000)["bc"] == pytest.approx(5e-3)
    new = {"method": "llm_crdt", "seconds_per_unit": 1e-4, "cpu_s": 1.0, "units": units, "cpu_family": fam,
           "unit_formula": registry.UNIT_FORMULA}
    (tmp_cache / jobgraph.RATES_FILE).write_text(json.dumps(new) + "\n")
    assert jobgraph.rates(units=units)["llm_crdt"] == pytest.approx(1e-4)


def test_the_plan_prices_the_evaluations_still_missing(tmp_cache, monkeypatch):
    """A trained model whose evaluations are not in the cache still costs their seconds: the budget
    check's episodes cost a cpu model as much as training BC. Each evaluation run records its own
    CPU seconds per unit, and the plan prices the missing ones with them; a cached one costs nothing."""
    from uavdc_core import RandomPolicy
    from uavdc_core.learn import agents
    from uavdc_core.pipeline import jobgraph
    from uavdc_core.pipeline import registry as reg

    monkeypatch.setattr(agents, "train_job", lambda method, cfg, inputs, folder: {
        "wall_s": 0.0, "n_trainable": 1, "n_total": 1, "curve": {}, "log": {}, "info": {}})
    prof, job = ex.load_profile("smoke"), ex.Job("td3", 0)
    trained = ex.train(prof, job)
    n_unit = prof.system.horizon  # one episode's units: the row prices evaluations up to RATE_SCALE episodes
    tmp_cache.joinpath(jobgraph.EVAL_RATES_FILE).write_text(json.dumps(
        {"method": "td3", "cpu_family": provenance.cpu_family(), "units": n_unit, "cpu_s": n_unit, "seconds_per_unit": 1.0}) + "\n")
    node = jobgraph.graph([(prof, job)], checkpoints=("last", "half"))[ex.job_key(prof, job)]
    n_eval, n_check = len(reg.episode_seeds(prof, job)), len(reg.episode_seeds(prof, job, "check"))
    assert node.trained and not node.cached
    assert node.seconds == pytest.approx((n_eval + 2 * n_check) * prof.system.horizon)  # 1 s a unit, no training

    monkeypatch.setattr(ex, "load_policy", lambda t, checkpoint="last": RandomPolicy(ex.make_env(prof.system).action_space))
    ex.evaluate_job(prof, trained)
    row = json.loads(tmp_cache.joinpath(jobgraph.EVAL_RATES_FILE).read_text().splitlines()[-1])
    assert row["method"] == "td3" and row["units"] == n_eval * prof.system.horizon and row["cpu_s"] > 0
    node = jobgraph.graph([(prof, job)], checkpoints=("last", "half"))[ex.job_key(prof, job)]
    rows = jobgraph.rate_rows(None, None, jobgraph.EVAL_RATES_FILE)["td3"]
    units = n_check * prof.system.horizon
    assert node.seconds == pytest.approx(2 * units * jobgraph.median_rate(rows, units))


def test_an_evaluation_is_priced_by_evaluations_of_about_its_size(tmp_cache):
    """Episodes run in lockstep: 5 of them cost about 4 times as much an episode as 200, so the rate
    of LLM-CRDT's many 5-episode scheduler evaluations must not price its budget check's 2 x 200."""
    from uavdc_core.pipeline import jobgraph

    prof, job = ex.load_profile("cpu"), ex.Job("llm_crdt", 0)
    node = jobgraph.graph([(prof, job)], checkpoints=("last", "half"))[ex.job_key(prof, job)]
    small, large = 5 * prof.system.horizon, 200 * prof.system.horizon
    rows = {"llm_crdt": [(small, 2.2e-3, True)] * 12 + [(large, 5.3e-4, True)] * 6}   # as a cpu build records them
    assert jobgraph._eval_seconds(node, rows) == pytest.approx(
        small * jobgraph.median_rate(rows["llm_crdt"], small) + 2 * large * 5.3e-4)

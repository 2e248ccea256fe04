"""Issue 12: the book's job graph, its command line and its two executors (local pool, Ray)."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from uavdc_core import cache, load_profile
from uavdc_core.pipeline import jobs
from uavdc_core.pipeline import experiments as ex

ROOT = Path(__file__).resolve().parents[1]
SMALL = [("bc", 0), ("bc", 1), ("td3_bc", 0)]
"""A small graph: the SAC agents of seeds 0 and 1, which collect their seeds' smoke datasets, and
three offline jobs on them."""


def small_graph():
    prof = load_profile("smoke")
    return jobs.graph([(prof, ex.Job(m, s)) for m, s in SMALL])


def cli(*args, cache_dir, timeout=600):
    env = dict(os.environ, UAVDC_CACHE=str(cache_dir))
    return subprocess.run([sys.executable, "-m", "uavdc_core.pipeline.cli", *args], env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_graph_has_one_node_per_job_key_and_its_datasets_as_dependencies(tmp_cache):
    from uavdc_core.pipeline.datasets import dataset_key
    from uavdc_core.pipeline.studies import book_work

    work = book_work("smoke")
    nodes = jobs.book_graph("smoke")
    assert set(nodes) == {ex.job_key(p, j) for p, j, *_ in work} | {k for n in nodes.values() for k in n.deps}
    assert not any(n.cached for n in nodes.values())
    for n in nodes.values():
        if n.method in ex.ONLINE:
            assert not n.deps
            continue
        (agent,) = n.deps  # on an empty cache every offline job waits for the agent of its dataset,
        assert dataset_key(n.profile, n.job.dataset, n.job.seed) in nodes[agent].collects
        assert nodes[agent].job == ex.Job(n.job.dataset, n.job.seed)  # its own seed's agent
    rows = jobs.plan(nodes)
    assert rows[-1]["jobs"] == rows[-1]["to_run"] == len(nodes) and rows[-1]["core_hours"] > 0
    # The main comparison's evaluations at half the budget are in the graph (page 03's budget check).
    main = [n for n in nodes.values() if n.profile.name == "smoke" and "half" in n.checkpoints]
    assert {n.method for n in main} == set(ex.METHODS)


def test_plan_of_the_built_smoke_book_has_nothing_to_run(smoke_book):
    root, _ = smoke_book
    proc = cli("jobs", "plan", "--profile", "smoke", "--json", cache_dir=root / "cache")
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)
    assert rows[-1]["method"] == "total" and rows[-1]["jobs"] > 100
    assert rows[-1]["to_run"] == 0 and rows[-1]["cached"] == rows[-1]["jobs"]


def test_max_jobs_takes_an_offline_job_only_with_its_agent(tmp_cache):
    nodes = small_graph()
    (first,) = jobs.run_order(nodes, 1)
    assert first.method == "sac" and first.collects  # the agent that collects the dataset comes first
    assert [n.method for n in jobs.run_order(nodes, 2)][0] == "sac"
    with pytest.raises(ValueError, match="max_jobs"):
        jobs.run(nodes, max_jobs=-1)
    with pytest.raises(ValueError, match="executor must be one of"):
        jobs.run(nodes, executor="spark")


def test_a_killed_driver_resumes_and_computes_only_what_is_missing(tmp_path):
    """Kill the driver once the dataset and one offline job are in the cache, then rerun: the
    rerun computes exactly the jobs the plan says are missing, and retrains nothing."""
    cache_dir = tmp_path / "cache"
    script = ("import sys; from uavdc_core import load_profile; from uavdc_core.pipeline import jobs, experiments as ex; "
              f"p = load_profile('smoke'); n = jobs.graph([(p, ex.Job(m, s)) for m, s in {SMALL!r}]); "
              "print('RAN', jobs.run(n, 'local', workers=int(sys.argv[1]), progress=False))")
    env = dict(os.environ, UAVDC_CACHE=str(cache_dir))
    proc = subprocess.Popen([sys.executable, "-c", script, "2"], env=env, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300
    while time.time() < deadline:
        done = [p for p in cache_dir.glob("job-*") if not p.name.startswith(".")] if cache_dir.exists() else []
        if len(done) >= 2 and list(cache_dir.glob("dataset-*")):
            break
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the driver and its pool, as a user's Ctrl-\ or an OOM kill would
    proc.wait()
    os.environ["UAVDC_CACHE"] = str(cache_dir)
    try:
        before = {p.name: p.stat().st_mtime_ns for p in cache_dir.glob("job-*")}
        graph = small_graph()
        missing = jobs.plan(graph)[-1]["to_run"]
        assert 0 < missing < len(graph) == len(SMALL) + 2   # the offline jobs and their two agents
        again = subprocess.run([sys.executable, "-c", script, "1"], env=env, capture_output=True, text=True)
        assert again.returncode == 0, again.stderr[-3000:]
        assert f"RAN {missing}" in again.stdout
        assert jobs.plan(small_graph())[-1]["to_run"] == 0
        for name, mtime in before.items():  # what was finished before the kill was not rebuilt
            if cache.lookup_key(name) is not None and mtime == (cache_dir / name).stat().st_mtime_ns:
                continue
            raise AssertionError(f"{name} was rebuilt")
    finally:
        del os.environ["UAVDC_CACHE"]
    assert not list(cache_dir.glob(".tmp-*"))


@pytest.fixture
def local_ray(tmp_path, monkeypatch):
    """A local Ray instance of 2 CPUs whose workers keep their private folders under tmp_path."""
    ray = pytest.importorskip("ray")
    monkeypatch.setenv("UAVDC_WORKER_STORE", str(tmp_path / "worker" / "store"))
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _ray_job_pids() -> list[int]:
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if (proc / "cmdline").read_bytes().startswith(b"ray::_remote_job"):
                    pids.append(int(proc.name))
            except OSError:
                continue
    return pids


def test_a_killed_ray_worker_is_retried_and_the_results_do_not_change(smoke_book, local_ray, tmp_path,
                                                                     monkeypatch):
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "driver"))
    nodes = small_graph()
    errors = []
    runner = threading.Thread(target=lambda: errors.append(None) if jobs.run(nodes, "ray", progress=False)
                              else errors.append("nothing ran"))
    runner.start()
    killed = None
    deadline = time.time() + 120
    while killed is None and time.time() < deadline and runner.is_alive():
        pids = _ray_job_pids()
        if pids:
            time.sleep(0.5)  # mid-job, not at its start
            killed = pids[0]
            os.kill(killed, signal.SIGKILL)
        time.sleep(0.05)
    runner.join(600)
    assert killed is not None, "no Ray worker was seen running a job"
    assert errors == [None]
    driver = tmp_path / "driver"
    assert jobs.plan(small_graph())[-1]["to_run"] == 0
    assert not list(driver.glob(".tmp-*"))  # no partial entry in the driver's cache
    reference = jobs.numbers(smoke_book[0] / "cache")
    got = jobs.numbers(driver)
    assert got and all(reference[k] == v for k, v in got.items())


def test_ray_and_local_give_the_same_results_files(smoke_book, local_ray, tmp_path):
    """The smoke book (its jobs computed by the local pool) and the same pages rendered from a cache
    that the Ray executor filled from empty: the same results files, timings aside."""
    from conftest import BOOK_SOURCES
    from test_notebooks import _without_timings

    first, results = smoke_book
    driver = tmp_path / "cache"
    os.environ["UAVDC_CACHE"] = str(driver)
    try:
        assert jobs.run(jobs.book_graph("smoke"), "ray", progress=False) > 100
    finally:
        del os.environ["UAVDC_CACHE"]
    root = tmp_path / "book"
    root.mkdir()
    for name in BOOK_SOURCES:
        (shutil.copytree if (first / name).is_dir() else shutil.copy)(first / name, root / name)
    env = dict(os.environ, UAVDC_CACHE=str(driver), UAVDC_RESULTS=str(tmp_path / "results"), UAVDC_WORKERS="1")
    models = {p.name for p in driver.glob("job-*")}
    proc = subprocess.run([sys.executable, str(root / "scripts" / "build_book.py"), "--profile", "smoke",
                           "--no-html"], cwd=root, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert {p.name for p in driver.glob("job-*")} == models  # the pages only read what Ray computed
    pages = sorted(p.name for p in results.glob("*.json"))
    assert len(pages) >= 12
    for page in pages:
        a = json.loads((results / page).read_text())
        b = json.loads((tmp_path / "results" / "smoke" / page).read_text())
        assert _without_timings(a) == _without_timings(b), page


def test_cache_archives_refuse_a_tampered_entry(tmp_cache):
    import io
    import tarfile

    assert cache.cached_value("demo", {"x": 1}, lambda: np.arange(3)).tolist() == [0, 1, 2]
    blob = cache.export_entries([cache.entry_key("demo", {"x": 1}, cache.code_version())])
    other = tmp_cache.parent / "other"
    assert cache.import_entries(blob, other) == sorted(cache.entry_names(other)) != []
    out = io.BytesIO()  # the same archive with one changed byte in the value, manifest as it was
    with tarfile.open(fileobj=io.BytesIO(blob)) as src, tarfile.open(fileobj=out, mode="w") as dst:
        for m in src.getmembers():
            data = src.extractfile(m).read()
            if m.name.endswith("value.pkl"):
                data = data[:-2] + bytes([data[-2] ^ 1]) + data[-1:]
            dst.addfile(m, io.BytesIO(data))
    third = tmp_cache.parent / "third"
    with pytest.raises(cache.CacheEntryError, match="does not match its manifest"):
        cache.import_entries(out.getvalue(), third)
    assert not cache.entry_names(third) and not list(third.glob(".tmp-*"))


def test_cache_verify_and_gc(smoke_book, tmp_path):
    src = smoke_book[0] / "cache"
    copy = tmp_path / "cache"
    shutil.copytree(src, copy, ignore=shutil.ignore_patterns(".locks", ".tmp-*"))
    assert cli("cache", "verify", cache_dir=copy).returncode == 0
    # An entry of another book (here: a value no smoke page asks for) goes; the smoke book's stay.
    os.environ["UAVDC_CACHE"] = str(copy)
    try:
        stray = cache.cached_dir("job-bc", {"not": "a smoke job"}, lambda f: (f / "record.json").write_text("{}"))
    finally:
        del os.environ["UAVDC_CACHE"]
    kept = cache.entry_names(copy) - {stray.name}
    dry = cli("cache", "gc", "--keep-profile", "smoke", "--dry-run", cache_dir=copy)
    assert dry.returncode == 0 and f"would delete {stray.name}" in dry.stdout and stray.exists()
    gc = cli("cache", "gc", "--keep-profile", "smoke", cache_dir=copy)
    assert gc.returncode == 0, gc.stderr
    assert not stray.exists() and cache.entry_names(copy) == kept
    # A changed byte: verify names the entry and fails.
    victim = next(p for p in copy.glob("eval-*"))
    (victim / "value.pkl").write_bytes(b"x" + (victim / "value.pkl").read_bytes()[1:])
    bad = cli("cache", "verify", cache_dir=copy)
    assert bad.returncode == 1 and victim.name in bad.stdout


def test_the_command_line_names_a_bad_argument(tmp_path):
    proc = cli("jobs", "run", "--executor", "spark", cache_dir=tmp_path / "cache")
    assert proc.returncode == 2 and "invalid choice: 'spark'" in proc.stderr
    proc = cli("jobs", "plan", "--profile", "no-such-profile", cache_dir=tmp_path / "cache")
    assert proc.returncode == 2 and "profile must be one of" in proc.stderr


def test_the_full_profile_plans_the_paper_grid_without_training(tmp_cache):
    from uavdc_core.pipeline.studies import study_config

    sc = study_config("full")
    assert not sc.overrides and len(sc.seeds) == 5 and len(sc.n_devices) == 4
    rows = jobs.plan(jobs.book_graph("full"))
    assert rows[-1]["to_run"] == rows[-1]["jobs"] > 500
    assert not tmp_cache.exists() or not cache.entry_names(tmp_cache)  # nothing was trained


def test_a_plan_over_two_hours_is_said_in_hours():
    from uavdc_core.pipeline.jobgraph import duration_words
    assert duration_words(79 * 60) == "79 min"
    assert duration_words(2 * 3600) == "120 min"
    assert duration_words(5843 * 60) == "97.4 h"


def test_the_full_profile_reuses_every_cpu_job_outside_the_demonstrations(tmp_cache):
    """A cpu job and a full job with the same inputs are one cache entry: no key names a profile
    (a dataset's Minari id names its content), so a full build after a cpu one trains only what cpu
    did not. Only the demonstrations run at their own budgets."""
    from uavdc_core.pipeline import studies

    cpu, full = jobs.book_graph("cpu"), jobs.book_graph("full")
    small = studies.study_config("cpu").overrides["dataset.n_trajectories"]  # a demonstration's 30 trajectories
    demo = {k for k, n in cpu.items() if n.profile.sections["dataset"]["n_trajectories"] == small}
    kept = set(cpu) - demo
    assert kept and kept <= set(full), sorted(cpu[k].job for k in kept - set(full))[:5]
    assert {n.method for k, n in cpu.items() if k in kept} >= {"dt", "llm_dt", "llm_crdt", "bc", "td3_bc", "sac_n", "sac", "td3"}
    assert studies.study_config("cpu").demonstrations and demo


def test_the_plan_by_part_adds_up_to_the_plan_and_counts_each_job_once(tmp_cache):
    """`uavdc jobs plan --by part`: each job (with its dataset's agent) counts in the first part of the
    book that asks for it, the main comparison first, so the parts' jobs and core-hours are the plan's."""
    from uavdc_core.pipeline.studies import main_work

    nodes = jobs.book_graph("smoke")
    by_method, by_part = jobs.plan(nodes), jobs.plan_by_part("smoke", nodes)
    assert [r["part"] for r in by_part] == [*jobs.PART_NAMES.values(), "total"]
    assert by_part[-1]["jobs"] == len(nodes) == by_method[-1]["jobs"]
    assert by_part[-1]["core_hours"] == pytest.approx(by_method[-1]["core_hours"])
    main = dict(zip(jobs.PART_NAMES, by_part))["main"]
    assert main["jobs"] == len(jobs.graph(main_work("smoke")))
    context = dict(zip(jobs.PART_NAMES, by_part))["context"]
    assert 0 < context["jobs"] < by_part[-1]["jobs"]
    text = jobs.format_plan(by_part)
    assert text.splitlines()[0].startswith("part ") and "context and backbone (Fig. 8)" in text

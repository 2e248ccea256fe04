"""Issue 13: concurrent builds share entries, killed or interrupted builds leave no workers behind."""
from __future__ import annotations

import multiprocessing as mp
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import psutil
import pytest

from uavdc_core import cache


def _slow_build(root: str, log: str) -> str:
    os.environ["UAVDC_CACHE"] = root

    def build(folder: Path) -> None:
        with open(log, "a") as f:
            f.write(f"{os.getpid()}\n")
        time.sleep(1.0)
        (folder / "v.txt").write_text("done")

    return cache.cached_dir("demo", {"shared": 1}, build).name


def test_two_processes_build_an_entry_once(tmp_path):
    log = tmp_path / "builds.log"
    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        names = pool.starmap(_slow_build, [(str(tmp_path / "c"), str(log))] * 2)
    assert names[0] == names[1]
    assert len(log.read_text().split()) == 1  # the second waited for the first and reused its entry


def test_a_dead_builders_temporary_folder_is_swept(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path))
    name = cache.entry_key("demo", {"k": 9}, cache.code_version(None))
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f".tmp-{name}-{int(dead.stdout)}-abc"
    stale.mkdir(parents=True)
    cache.cached_dir("demo", {"k": 9}, lambda d: (d / "x").write_text("1"))
    assert not stale.exists()


DRIVER = textwrap.dedent("""
    import signal
    import sys
    # Ctrl-C as in a terminal: a suite started in the background (make test &) hands its children
    # SIGINT ignored, and Python then keeps it ignored.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    from uavdc_core.pipeline import experiments as ex
    from uavdc_core import load_profile
    prof = load_profile("smoke", {"behaviour.total_timesteps": 200000, "behaviour.eval_every": 100000})
    ex.prefetch(ex.tasks(prof, ["sac", "td3"], [0]), workers=2, progress=False)
""")


def _start_driver(tmp_path):
    env = dict(os.environ, UAVDC_CACHE=str(tmp_path / "cache"))
    proc = subprocess.Popen([sys.executable, "-c", DRIVER], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:
        workers = psutil.Process(proc.pid).children(recursive=True)
        if len([w for w in workers if "spawn" in " ".join(w.cmdline())]) >= 2:
            time.sleep(3)  # let them start training
            return proc, psutil.Process(proc.pid).children(recursive=True)
        time.sleep(0.5)
    proc.kill()
    pytest.fail("the driver never started its workers")


def _gone(procs, within: float) -> bool:
    _, alive = psutil.wait_procs(procs, timeout=within)
    return not alive


def test_killing_the_driver_kills_its_workers(tmp_path):
    proc, workers = _start_driver(tmp_path)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert _gone(workers, within=10), [w.pid for w in workers if w.is_running()]


def test_an_interrupt_stops_promptly_and_leaves_no_worker(tmp_path):
    proc, workers = _start_driver(tmp_path)
    try:
        t = time.time()
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
        assert time.time() - t < 30
        assert _gone(workers, within=10), [w.pid for w in workers if w.is_running()]
    finally:  # a failure must not leave a training driver behind
        for p in [proc, *workers]:
            if p.poll() is None if p is proc else p.is_running():
                p.kill()

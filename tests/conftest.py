"""Shared fixtures. The smoke book is built once per test session in a temporary copy of the
book's sources, with its own cache and results folders, so tests never touch a built book."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK_SOURCES = ["_config.yml", "_toc.yml", "book", "notebooks", "scripts"]


@pytest.fixture(scope="session")
def smoke_book(tmp_path_factory):
    """Build the whole book at the smoke profile; returns (root, results folder). The build renders
    the main comparison's pages first whatever the studies still cost (``UAVDC_EARLY_PAGES_AFTER_S``),
    so that this path of ``make book`` runs too; its output is kept in ``build.out``."""
    root = tmp_path_factory.mktemp("book")
    for name in BOOK_SOURCES:
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, root / name)
    env = dict(os.environ, UAVDC_CACHE=str(root / "cache"), UAVDC_RESULTS=str(root / "results"),
               UAVDC_EARLY_PAGES_AFTER_S="-1")
    proc = subprocess.run([sys.executable, str(root / "scripts" / "build_book.py"), "--profile", "smoke"],
                          cwd=root, env=env, capture_output=True, text=True)
    (root / "build.out").write_text(proc.stdout)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    return root, root / "results" / "smoke"


@pytest.fixture
def profile():
    from uavdc_core import load_profile
    return load_profile("smoke")


@pytest.fixture(scope="module")
def module_cache(tmp_path_factory, request):
    """One cache per test module: its tests share trained agents and datasets."""
    return tmp_path_factory.mktemp(f"{request.module.__name__}-cache")


@pytest.fixture
def cache(module_cache, monkeypatch):
    monkeypatch.setenv("UAVDC_CACHE", str(module_cache))
    return module_cache


@pytest.fixture
def tmp_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("UAVDC_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"

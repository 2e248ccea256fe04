"""Where a number comes from: the commit, the CPU family and the precision that computed it.

The same commit with the same seeds gives the same numbers only on the same *CPU family*: ATen,
oneDNN and MKL pick their kernels by what the CPU can do, and kernels of different instruction sets
round differently, even in fp32. So every results file records :func:`describe` and the claims
reader refuses to mix families, as it refuses mixed commits.

The family is read from what torch will actually use, so that the variables that restrict it on a
bigger CPU -- ``ATEN_CPU_CAPABILITY`` (ATen's kernels), ``ONEDNN_MAX_CPU_ISA`` (oneDNN's) and
``MKL_ENABLE_INSTRUCTIONS`` (MKL's) -- make a different family. Setting all three to AVX2 on an
AMX machine reproduces an AVX2 machine's speeds (bf16 matmuls 40-65x slower than fp32, measured),
but not necessarily its last bits, so such a family is named with the limits it ran under.

``precision: auto`` (:func:`resolve_precision`) is bf16 autocast where the hardware computes bf16
natively (a CUDA device that supports it; an x86 CPU with AMX or AVX512_BF16 whose oneDNN may use
them) and fp32 everywhere else. The decision reads what torch and the CPU report, not a timing, so
that it is the same on every run of one machine; the measured slowdown (:func:`bf16_slowdown`)
only goes into the warning an explicit ``bf16`` gets where bf16 is emulated.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # records where results come from; editing it retrains nothing

import functools
import os
import platform
import subprocess
import warnings
from pathlib import Path
from typing import Any

__all__ = ["PRECISIONS", "LIMIT_VARIABLES", "commit", "cpu_capability", "cpu_flags", "native_bf16", "cpu_family",
           "resolve_precision", "warn_if_emulated", "bf16_slowdown", "describe"]

PRECISIONS = ("auto", "fp32", "bf16")
LIMIT_VARIABLES = ("ATEN_CPU_CAPABILITY", "ONEDNN_MAX_CPU_ISA", "MKL_ENABLE_INSTRUCTIONS")
"""The environment variables that make torch use a smaller instruction set than the CPU has."""
_BF16_FLAGS = ("amx_bf16", "avx512_bf16")


def commit(short: bool = False) -> str | None:
    """The commit of the checked-out package (None outside a git work tree): the one place that
    the results files, the landing page and the reproducibility page take it from."""
    sha = _head()
    return sha[:7] if sha and short else sha


@functools.lru_cache(maxsize=1)
def _head() -> str | None:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5,
                             cwd=Path(__file__).resolve().parent)
    except (OSError, subprocess.SubprocessError):
        return None
    return (out.stdout.strip() if out.returncode == 0 else "") or None


def cpu_capability() -> str:
    """ATen's kernel level as torch reports it (``AVX512``, ``AVX2``, ``DEFAULT``, ...); it honours
    ``ATEN_CPU_CAPABILITY``."""
    import torch
    return str(torch.backends.cpu.get_cpu_capability())


@functools.lru_cache(maxsize=1)
def cpu_flags() -> frozenset[str]:
    """The CPU's bf16 flags (``amx_bf16``, ``avx512_bf16``) as /proc/cpuinfo lists them (empty where
    there is no such file)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return frozenset()
    for line in text.splitlines():
        if line.startswith("flags"):
            return frozenset(f for f in line.split(":", 1)[1].split() if f in _BF16_FLAGS)
    return frozenset()


def _limits() -> dict[str, str]:
    return {k: os.environ[k] for k in LIMIT_VARIABLES if os.environ.get(k)}


def native_bf16() -> bool:
    """Whether this CPU computes bf16 matmuls natively, as torch will run them: an x86 CPU with
    AMX or AVX512_BF16, ATen at AVX512, and oneDNN allowed to use them (``ONEDNN_MAX_CPU_ISA``
    naming a bf16 or AMX level, or unset)."""
    import torch
    if not cpu_flags() or not cpu_capability().startswith("AVX512"):
        return False
    isa = os.environ.get("ONEDNN_MAX_CPU_ISA", "ALL").upper()
    if isa != "ALL" and "BF16" not in isa and "AMX" not in isa:
        return False
    try:
        return bool(torch.ops.mkldnn._is_mkldnn_bf16_supported())
    except (AttributeError, RuntimeError):
        return False


def cpu_family() -> str:
    """The CPU family that decides the last bits of a result: ATen's capability, the native bf16
    unit, and any limit set by :data:`LIMIT_VARIABLES`, e.g. ``AVX512+AMX``, ``AVX2`` or
    ``AVX2 (limited: ATEN_CPU_CAPABILITY=avx2, ONEDNN_MAX_CPU_ISA=AVX2)``."""
    name = cpu_capability()
    if native_bf16():
        name += "+AMX" if "amx_bf16" in cpu_flags() else "+AVX512_BF16"
    limits = _limits()
    if limits:
        name += " (limited: " + ", ".join(f"{k}={v}" for k, v in limits.items()) + ")"
    return name


def resolve_precision(precision: str, device: str = "cpu") -> str:
    """``fp32`` or ``bf16``: ``auto`` becomes bf16 where the hardware computes it natively (see the
    module docstring), fp32 otherwise; the other two stay as they are."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    if precision != "auto":
        return precision
    import torch
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    if str(device).startswith("cuda"):
        return "bf16" if torch.cuda.is_available() and torch.cuda.is_bf16_supported() else "fp32"
    return "bf16" if native_bf16() else "fp32"


_WARNED: set[str] = set()
"""What this process has warned of already (``"bf16"``)."""


def warn_if_emulated(precision: str, device: str) -> None:
    """Warn once per process when bf16 is asked for on a CPU that only emulates it, naming the
    measured slowdown (a DT trained so can take hours instead of minutes)."""
    if precision != "bf16" or not str(device).startswith("cpu") or native_bf16() or "bf16" in _WARNED:
        return
    _WARNED.add("bf16")
    warnings.warn(f"precision 'bf16' on a CPU without native bf16 ({cpu_family()}): torch emulates it, "
                  f"{bf16_slowdown():.0f}x slower than fp32 at a DT's matmul shapes (measured now); "
                  "use precision 'auto' or 'fp32'", RuntimeWarning, stacklevel=3)


@functools.lru_cache(maxsize=1)
def bf16_slowdown(rows: int = 128) -> float:
    """Seconds of a bf16 matmul over those of fp32 at one SmolLM2 MLP's shapes (rows x 576 @ 576 x
    1536), one thread, best of three: about 0.2 on AMX, about 60 where bf16 is emulated."""
    import time

    import torch
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        gen = torch.Generator().manual_seed(0)
        a, w = torch.randn(rows, 576, generator=gen), torch.randn(576, 1536, generator=gen)
        best = {}
        for dtype in (torch.float32, torch.bfloat16):
            x, y = a.to(dtype), w.to(dtype)
            x @ y
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                x @ y
                times.append(time.perf_counter() - t0)
            best[dtype] = min(times)
        return best[torch.bfloat16] / max(best[torch.float32], 1e-9)
    finally:
        torch.set_num_threads(threads)


def describe(precision: str | None = None) -> dict[str, Any]:
    """What a results file records of the machine: the CPU family, its parts, and the precision
    that ``precision`` (a profile's ``dt.precision``) resolves to here."""
    out: dict[str, Any] = {"cpu_family": cpu_family(), "cpu_capability": cpu_capability(),
                           "native_bf16": native_bf16(), "machine": platform.machine()}
    if precision is not None:
        out["dt_precision"] = resolve_precision(precision)
    return out

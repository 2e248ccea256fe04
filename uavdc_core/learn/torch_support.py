"""The torch helpers that the decision transformers and the MLP baselines share: where a learner
runs, its mixed precision, compiling its networks, and freezing networks for one term of a loss."""
from __future__ import annotations

import os
from contextlib import contextmanager
from typing import Any, Callable, Iterator

import torch
from torch import nn

__all__ = ["resolve_device", "autocast", "compiled", "compiled_function", "frozen"]


def resolve_device(name: str, field: str = "device") -> torch.device:
    """The torch device a config's ``field`` names: ``"auto"`` is CUDA where there is one, else the
    CPU. A CUDA device that is not there is an error naming the field (torch would fail later, at the
    first tensor, with a message that names no config)."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name.split(":")[0] == "cuda" and not torch.cuda.is_available():
        raise ValueError(f"{field} is {name!r} but no CUDA device is available; use 'cpu' or 'auto'")
    return torch.device(name)


def autocast(precision: str, device: torch.device):
    """bf16 autocast (AMX on a CPU that has it, tensor cores on a GPU) for ``precision == "bf16"``;
    otherwise a context that changes nothing."""
    return torch.autocast(device.type, dtype=torch.bfloat16, enabled=precision == "bf16")


def compiled(module: nn.Module, enabled: bool = True) -> nn.Module:
    """``module`` itself, its calls compiled by ``torch.compile`` (Inductor) where ``enabled``; its
    parameters, state dict and other methods stay as they are. A training step's shapes never change,
    so the graphs are static. Inductor fuses the elementwise operations and casts between the matmuls,
    where an eager bf16 step spent most of its time (benchmarks/bench_cost.py); its kernels round
    differently, so a config that compiles is a config of its own. The compiled kernels are kept in
    the project's cache (``$TORCHINDUCTOR_CACHE_DIR``, default ``<cache>/inductor``): the jobs of a
    build, and the next build, compile each graph once."""
    if enabled:
        _use_project_inductor_cache()
        module.compile(dynamic=False)
    return module


def compiled_function(fn: Callable[..., Any], enabled: bool = True) -> Callable[..., Any]:
    """``fn`` (a method other than ``forward``, say) compiled as :func:`compiled` compiles a module,
    with static shapes and the same kernel cache, where ``enabled``; ``fn`` itself otherwise. The
    parameters it reads stay inputs of the compiled graph: updating them in place (a soft update)
    is seen by the next call."""
    if not enabled:
        return fn
    _use_project_inductor_cache()
    return torch.compile(fn, dynamic=False)


def _use_project_inductor_cache() -> None:
    from ..cache import cache_root
    os.environ.setdefault("TORCHINDUCTOR_CACHE_DIR", str(cache_root() / "inductor"))


@contextmanager
def frozen(*modules: nn.Module) -> Iterator[None]:
    """The modules' parameters take no gradient inside the block (a loss term that trains another
    network through them, as eq. (25) trains the DT through the critic); each parameter's own
    ``requires_grad`` comes back afterwards, also when the block raises."""
    params = [p for m in modules for p in m.parameters()]
    held = [p.requires_grad for p in params]
    for p in params:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p, r in zip(params, held):
            p.requires_grad_(r)

"""The decision transformers as jobs of the experiments (:data:`uavdc_core.pipeline.registry.LEARNERS`):
``train_job`` trains and saves one model into its cache entry, ``load_job`` flies it."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from .checkpoint import TrainedDT
from .config import DTConfig
from .control import DTController
from .training import train_dt

__all__ = ["train_job", "load_job"]


def train_job(method: str, cfg: DTConfig, inputs, folder: Path) -> dict[str, Any]:
    """Train one decision transformer on ``inputs.dataset`` (Algorithm 2); the trainable tensors
    of the last and the half-budget checkpoints go to ``folder``."""
    model = train_dt(method, inputs.dataset, cfg, seed=inputs.seed, horizon=inputs.horizon,
                     eval_fn=inputs.eval_fn, progress=True, step_estimate_s=getattr(inputs, "step_estimate_s", None))
    model.save(folder / "model")
    return {"wall_s": model.wall_s, "n_trainable": model.n_trainable, "n_total": model.n_total,
            "curve": {"steps": [c[0] for c in model.curve], "returns": [c[1] for c in model.curve]},
            "log": model.log, "info": {"backbone": model.backbone_info.to_dict(),
                                       "parameters": model.parameter_counts,
                                       "target_return": model.default_target_return}}


def load_job(folder: Path, checkpoint: str = "last") -> DTController:
    """The Algorithm-3 controller of a :func:`train_job` entry (``checkpoint`` "last" or "half")."""
    return TrainedDT.load(folder / "model", checkpoint=checkpoint).controller()

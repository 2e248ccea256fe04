"""Named profiles: the scale at which the book runs, as data (YAML files in ``profiles/``).

* ``smoke`` -- tiny budgets: every notebook runs in well under a minute (tests, CI).
* ``cpu`` -- Table I's system, budgets calibrated for a 2-core machine (``make book``).
* ``paper`` -- the paper's settings: 1000 trajectories per dataset, its training budgets (GPU).

A profile file holds sections (``system``, ``evaluation``, ``behaviour``, ``dataset``,
``baselines``, ``dt``, ...). Each module that runs an expensive step defines a dataclass of its
knobs with the paper's values as defaults, and reads its section with :meth:`Profile.section`.
Notebooks take ``profile`` as a papermill parameter and may override single fields with
dotted keys, e.g. ``{"dt.steps": 200}``.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

import copy
import dataclasses
import functools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, TypeVar

import yaml

from .checks import Checked, integer, seq, spec
from .sim.config import SystemConfig

__all__ = ["Profile", "load_profile", "PROFILE_NAMES", "EvaluationConfig"]

_DIR = Path(__file__).resolve().parent / "profiles"
PROFILE_NAMES = tuple(sorted(p.stem for p in _DIR.glob("*.yaml")))
SECTIONS = ("system", "evaluation", "behaviour", "dataset", "baselines", "dt", "studies")
"""The sections a profile may hold (each read by one config class)."""
_SECTION_CLASSES = {"behaviour": ("uavdc_core.learn.agents", "BehaviourConfig"),
                    "dataset": ("uavdc_core.pipeline.datasets", "DatasetConfig"),
                    "baselines": ("uavdc_core.learn.baselines", "BaselineConfig"),
                    "dt": ("uavdc_core.learn.crdt", "DTConfig"),
                    "studies": ("uavdc_core.pipeline.studies", "StudyConfig")}
T = TypeVar("T")


@dataclass(frozen=True)
class EvaluationConfig(Checked):
    """How every policy is evaluated (the protocol of the whole book)."""

    SECTION = "evaluation"

    episodes: int = spec(10, integer(1))
    """Evaluation episodes per trained model."""
    seed_base: int = spec(1_000_000, integer(1))
    """Evaluation episode seeds are seed_base, seed_base + 1, ...: disjoint from training seeds."""
    train_seeds: tuple[int, ...] = spec((0, 1, 2), seq(integer(0)))
    """Training seeds of every learned method; the book reports mean and 95 % CI over them."""
    layout_seed: int = spec(0, integer(0))
    """The device layout of the environment (fixed for a profile)."""
    torch_threads: int = spec(1, integer(1))
    """torch threads of every evaluation (part of its key: results depend on the thread count)."""
    curve_episodes: int = spec(2, integer(0))
    """Evaluation episodes per point of a learning curve (the first of the evaluation seeds);
    0: no learning curves (the studies draw none, and a curve point costs a DT several seconds)."""
    check_episodes: int = spec(0, integer(0, 1000))
    """Episodes per training seed on which the budget check scores a model at half and at its full
    budget: that seed's validation episodes (the top of its training range,
    :func:`uavdc_core.learn.agents.validation_seeds`), never the evaluation episodes; more of them
    than the evaluation has make the check's paired change decidable. 0: the evaluation episodes."""

    def check_together(self) -> None:
        if self.curve_episodes > self.episodes:
            raise ValueError(f"{self.field_name('curve_episodes')} must lie in [0, episodes={self.episodes}], "
                             f"got {self.curve_episodes}")
        if any(s >= self.seed_base for s in self.train_seeds):
            raise ValueError(f"{self.field_name('train_seeds')} must stay below seed_base={self.seed_base} "
                             "so evaluation seeds are disjoint from training")

    @property
    def seeds(self) -> list[int]:
        """The fixed evaluation episode seeds."""
        return [self.seed_base + i for i in range(self.episodes)]


@dataclass(frozen=True)
class Profile:
    name: str
    sections: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    def section(self, name: str, cls: type[T], variant: str | None = None) -> T:
        """Build ``cls`` (a dataclass) from the section ``name``; unknown keys raise ValueError.

        A section may hold one sub-mapping per method (``baselines: {steps: 5000, td3_bc:
        {steps: 20000}}``): ``variant`` picks the one whose values replace the shared ones;
        every other method's sub-mapping is ignored. A dotted override key
        ``baselines.td3_bc.steps`` lands in the same place.
        """
        shared, variants = self._split(name, cls)
        values = {**shared, **variants.get(variant, {})}
        for f in dataclasses.fields(cls):
            ann = str(f.type)
            if isinstance(values.get(f.name), str) and ("float" in ann or "int" in ann) and "str" not in ann:
                raise ValueError(f"{name}.{f.name} must be a number ({ann}), got the string {values[f.name]!r}"
                                 + (" (YAML reads 1e-3 as a string: write 1.0e-3)" if "e" in values[f.name] else ""))
            if f.name in values and isinstance(values[f.name], list):
                values[f.name] = tuple(values[f.name])
        return cls(**values)

    def _split(self, name: str, cls: type) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        """A section's shared values and its per-method sub-mappings, every key checked."""
        allowed = {f.name for f in dataclasses.fields(cls)}
        shared: dict[str, Any] = {}
        variants: dict[str, dict[str, Any]] = {}
        for key, value in dict(self.sections.get(name, {}) or {}).items():
            head, _, rest = str(key).partition(".")
            if rest:
                variants.setdefault(head, {})[rest] = value
            elif key not in allowed and isinstance(value, Mapping):
                variants.setdefault(key, {}).update(value)
            else:
                shared[key] = value
        for label, values in [(None, shared), *variants.items()]:
            unknown = set(values) - allowed
            if unknown:
                where = name if label is None else f"{name}.{label}"
                raise ValueError(f"profile {self.name!r}, section {where!r}: unknown field(s) "
                                 f"{sorted(unknown)}; allowed: {sorted(allowed)}")
        return shared, variants

    def validate(self, studies: bool = True) -> "Profile":
        """Build every section's config, and each method's variant of it, so that a bad value fails
        when the profile loads (naming its field), not when the first job reads it; with
        ``studies``, also the profile that the studies' overrides make."""
        import importlib
        for name, (module, cls_name) in _SECTION_CLASSES.items():
            cls = getattr(importlib.import_module(module), cls_name)
            for variant in [None, *sorted(self._split(name, cls)[1])]:
                cfg = self.section(name, cls, variant=variant)
                if studies and name == "studies" and cfg.overrides:
                    self.override(dict(cfg.overrides)).validate(studies=False)
        return self

    @property
    def system(self) -> SystemConfig:
        """The profile's SystemConfig: Table I with the ``system`` section's overrides."""
        return SystemConfig().replace(**dict(self.sections.get("system", {}) or {}))

    @property
    def evaluation(self) -> EvaluationConfig:
        return self.section("evaluation", EvaluationConfig)

    def override(self, overrides: Mapping[str, Any] | None = None) -> "Profile":
        """A copy with dotted-key overrides, e.g. ``{"system.n_devices": 50, "dt.steps": 10}``."""
        if not overrides:
            return self
        sections = copy.deepcopy({k: dict(v or {}) for k, v in self.sections.items()})
        for key, value in overrides.items():
            if "." not in key:
                raise ValueError(f"override key {key!r} must be 'section.field', e.g. 'dt.steps'")
            sec, fld = key.split(".", 1)
            if sec not in SECTIONS:
                raise ValueError(f"override key {key!r}: unknown section {sec!r}; allowed: {list(SECTIONS)}")
            sections.setdefault(sec, {})[fld] = value
        return Profile(self.name, sections)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "sections": {k: dict(v or {}) for k, v in self.sections.items()}}

    @property
    def results_name(self) -> str:
        """``name`` when the content is the built-in profile of that name, else ``name-<hash>``
        (overrides, or another file of the same name): the folder of its results files."""
        import hashlib
        import json
        content = json.dumps(self.to_dict()["sections"], sort_keys=True, default=str)
        if self.name in PROFILE_NAMES and _builtin_content(self.name) == content:
            return self.name
        return f"{self.name}-{hashlib.sha256(content.encode()).hexdigest()[:8]}"


@functools.lru_cache(maxsize=None)
def _builtin_content(name: str) -> str:
    """The built-in profile's sections as canonical JSON (read once per process)."""
    import json
    sections = yaml.safe_load((_DIR / f"{name}.yaml").read_text()) or {}
    return json.dumps({k: dict(v or {}) for k, v in sections.items()}, sort_keys=True, default=str)


def load_profile(profile: str | Profile, overrides: Mapping[str, Any] | None = None) -> Profile:
    """Load a named profile (``smoke``, ``cpu``, ``paper``) or a path to a YAML file."""
    if isinstance(profile, Profile):
        prof = profile.override(overrides)
        if overrides:
            prof.system
            prof.evaluation
            prof.validate()
        return prof
    if not isinstance(profile, str):
        raise ValueError(f"profile must be one of {PROFILE_NAMES} or a path to a YAML file, "
                         f"got {profile!r}")
    path = _DIR / f"{profile}.yaml"
    if not path.is_file():
        path = Path(profile)
        if not (path.suffix in (".yaml", ".yml") and path.is_file()):
            raise ValueError(f"profile must be one of {PROFILE_NAMES} or a path to a YAML file, "
                             f"got {profile!r}")
    data = yaml.safe_load(path.read_text()) or {}
    if not isinstance(data, dict):
        raise ValueError(f"profile file {path} must hold a mapping of sections")
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise ValueError(f"profile file {path}: unknown section(s) {unknown}; allowed: {list(SECTIONS)}")
    prof = Profile(path.stem, data).override(overrides)
    prof.system  # validate early: a bad value names its field
    prof.evaluation
    return prof.validate()

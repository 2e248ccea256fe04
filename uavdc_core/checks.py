"""Validation in one place: of every config field (declared once, beside the field, as a
:class:`Rule` in its ``metadata``; :class:`Checked` applies them) and of notebook parameters. A bad
value fails where it enters, naming the field as a user writes it in YAML (``dt.lora_rank``) or the
page parameter, what is allowed, and what it got."""
from __future__ import annotations

RESULT_NEUTRAL = True  # accepts or refuses values (its one change to a value, list -> tuple, no key or learner sees)

import dataclasses
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Iterable, Mapping

__all__ = ["Rule", "Checked", "spec", "integer", "number", "flag", "choice", "text", "seq",
           "checkpoint_file", "check_int", "check_choice", "check_fraction_list", "check_seeds",
           "reject_unknown_parameters"]


# -- config fields -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Rule:
    """What one config field accepts. ``also``: literal values allowed besides the rule (e.g.
    ``"full"`` for a LoRA rank); ``optional``: None (YAML ``null``) is allowed."""

    kind: str  # "int", "number", "flag", "choice", "text" or "seq"
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = ()
    optional: bool = False
    also: tuple = ()
    item: "Rule | None" = None

    def describe(self) -> str:
        what = {"int": "an integer", "number": "a number", "flag": "true or false", "text": "a non-empty string",
                "choice": f"one of {self.choices}", "seq": "a non-empty list"}[self.kind]
        if self.low is not None and self.high is not None:
            what += f" in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"
        elif self.low is not None:
            what += f" {'>' if self.low_open else '>='} {self.low:g}"
        elif self.high is not None:
            what += f" {'<' if self.high_open else '<='} {self.high:g}"
        if self.item is not None:
            what += f" of {self.item.describe().replace('an integer', 'integers').replace('a number', 'numbers')}"
        alternatives = [repr(a) for a in self.also] + (["null"] if self.optional else [])
        return what + "".join(f" or {a}" for a in alternatives)

    def check(self, where: str, value: Any) -> Any:
        """``value`` if the rule accepts it, else a ``ValueError`` naming ``where``, what is allowed
        and what it got (the one error format of config fields and page parameters)."""
        if not self.accepts(value):
            raise ValueError(f"{where} must be {self.describe()}, got {value!r}")
        return value

    def accepts(self, value: Any) -> bool:
        if (value is None and self.optional) or (value in self.also and not isinstance(value, bool)):
            return True
        if self.kind == "flag":
            return isinstance(value, bool)
        if self.kind == "choice":
            return value in self.choices
        if self.kind == "text":
            return isinstance(value, str) and bool(value)
        if self.kind == "seq":
            return isinstance(value, (list, tuple)) and bool(value) and (
                self.item is None or all(self.item.accepts(v) for v in value))
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            return False
        if self.kind == "int" and not isinstance(value, numbers.Integral):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)


def integer(low: float | None = None, high: float | None = None, *, optional: bool = False, also: tuple = ()) -> Rule:
    return Rule("int", low, high, optional=optional, also=also)


def number(low: float | None = None, high: float | None = None, *, low_open: bool = False,
           high_open: bool = False, optional: bool = False) -> Rule:
    return Rule("number", low, high, low_open, high_open, optional=optional)


def flag() -> Rule:
    return Rule("flag")


def choice(*options: Any, optional: bool = False) -> Rule:
    return Rule("choice", choices=tuple(options), optional=optional)


def text(*, optional: bool = False) -> Rule:
    return Rule("text", optional=optional)


def seq(item: Rule | None = None, *, optional: bool = False) -> Rule:
    return Rule("seq", item=item, optional=optional)


def spec(default: Any = dataclasses.MISSING, rule: Rule | None = None) -> Any:
    """A dataclass field with its :class:`Rule` (``dataclasses.field`` with ``metadata={"rule": rule}``)."""
    return dataclasses.field(default=default, metadata={"rule": rule})


class Checked:
    """Base of every config dataclass: each field's :class:`Rule` is checked on construction (and
    so by :meth:`replace`), lists become tuples (configs are frozen and hashable), and
    :meth:`check_together` holds the few checks that span fields. ``SECTION`` is the profile section
    the fields are written under, and prefixes every error."""

    SECTION: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, list):
                value = tuple(value)
                object.__setattr__(self, f.name, value)
            rule = f.metadata.get("rule")
            if rule is not None:
                rule.check(self.field_name(f.name), value)
        self.check_together()

    def check_together(self) -> None:
        """Checks that span fields (override; raise ``ValueError`` via :meth:`field_name`)."""

    @classmethod
    def field_name(cls, name: str) -> str:
        return f"{cls.SECTION}.{name}" if cls.SECTION else name

    def replace(self, **changes: Any):
        """A copy with some fields changed, checked again; an unknown field is an error."""
        allowed = [f.name for f in dataclasses.fields(self)]
        unknown = sorted(set(changes) - set(allowed))
        if unknown:
            raise ValueError(f"{self.SECTION or type(self).__name__} has no field(s) {unknown}; allowed: {allowed}")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The fields as YAML would hold them (tuples as lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}


# -- notebook parameters -----------------------------------------------------------------------------

_KERNEL_NAMES = {"In", "Out", "exit", "quit", "get_ipython", "open"}


def checkpoint_file(folder: Path, checkpoint: str, files: Mapping[str, str]) -> Path:
    """The file of a trained model's ``checkpoint`` in its cache entry (``files``: checkpoint name ->
    file name, as the learner saves them), or an error naming what is allowed or missing."""
    if checkpoint not in files:
        raise ValueError(f"checkpoint must be one of {tuple(files)}, got {checkpoint!r}")
    path = Path(folder) / files[checkpoint]
    if not path.is_file():
        raise ValueError(f"{Path(folder).name} has no {checkpoint!r} checkpoint ({files[checkpoint]} is missing)")
    return path


def reject_unknown_parameters(namespace: dict[str, Any], declared: Iterable[str]) -> None:
    """Fail when papermill injected a parameter the page does not have (``-p seeds ...`` on a
    page without ``seeds``): papermill itself only warns, and the page would run to the end with
    the parameter ignored. ``declared`` is ``set(globals())`` taken at the end of the parameters
    cell, before papermill's injected cell runs."""
    declared = set(declared)
    unknown = sorted(k for k in namespace if k not in declared and not k.startswith("_") and k not in _KERNEL_NAMES)
    if unknown:
        allowed = sorted(k for k in declared if not k.startswith("_") and k not in _KERNEL_NAMES)
        raise ValueError(f"unknown parameter(s) {unknown}; this page takes {allowed}")


def check_int(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    return integer(low, high).check(f"parameter {name!r}", value)


def check_choice(name: str, value: Any, allowed: Iterable[Any]) -> Any:
    return choice(*allowed).check(f"parameter {name!r}", value)


def check_fraction_list(name: str, values: Any) -> list[float]:
    return [float(v) for v in seq(number(0, 1, low_open=True)).check(f"parameter {name!r}", values)]


def check_seeds(name: str, values: Any) -> list[int]:
    return [int(v) for v in seq(integer(0)).check(f"parameter {name!r}", values)]

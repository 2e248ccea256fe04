"""How fast this machine trains and evaluates: the seconds per unit of budget that each job measured,
by method and CPU family (``$UAVDC_CACHE/.rates.jsonl``), and the seconds per unit of each evaluation
(``.eval_rates.jsonl``), which the plan (:mod:`.jobgraph`) prices jobs with before the built-in rates
(:data:`~.registry.SECONDS_PER_UNIT`, :data:`~.registry.SECONDS_PER_EVAL_UNIT`)."""
from __future__ import annotations

RESULT_NEUTRAL = True  # prices jobs; decides no result (see cache.code_version)

import json
import statistics
from pathlib import Path

from .. import cache
from . import registry as reg

__all__ = ["RATES_FILE", "EVAL_RATES_FILE", "RATE_SCALE", "rate_rows", "median_rate", "rates", "record_rate",
           "eval_rates", "record_eval_rate"]

RATES_FILE = ".rates.jsonl"
EVAL_RATES_FILE = ".eval_rates.jsonl"
"""Per-evaluation measured seconds per unit (:func:`~.registry.eval_units`), appended by the process
that ran it: the budget check's 2 x 200 episodes cost a model at cpu about 100 CPU s, as much as
training BC or SAC-N, and a sixth of training DT (AVX2). A Ray worker's evaluations are not recorded:
they run in a private cache folder that is discarded (:func:`~.jobgraph._remote_job`)."""
RATE_SCALE = 10
"""A measured rate applies to a job of at most this many times the budget units it was measured on:
a much smaller run is dominated by its fixed costs (building the model, compiling it, the first
evaluations), and its seconds per unit would overstate a large job's (a smoke build's rates put the
cpu book at 2-3 times the hours its own runs take)."""


def rate_rows(root: Path | None, family: str | None,
              file: str = RATES_FILE) -> dict[str, list[tuple[float | None, float, bool]]]:
    """The cache's measured runs (``file``: trainings, or :data:`EVAL_RATES_FILE`'s evaluations) on CPUs
    of ``family`` (default: this machine's), by rate key (:func:`~.registry.rate_key`; an evaluation's, and
    a training row from before the keys were kept, by method): (units or None where the row predates
    them, seconds per unit, whether timed in CPU seconds). A behaviour agent's training row without a
    key says no backend: it is left out."""
    from .. import provenance
    family = provenance.cpu_family() if family is None else family
    path = (cache.cache_root() if root is None else root) / file
    rows: dict[str, list[tuple[float | None, float, bool]]] = {}
    if path.is_file():
        for line in path.read_text().splitlines():
            try:
                r = json.loads(line)
                if r.get("cpu_family") != family:
                    continue  # another family's speed (or a line written before families were kept)
                if file == RATES_FILE and r["method"] in reg.ONLINE and "rate_key" not in r:
                    continue  # an agent's run from before the backend was kept: SB3's or the lean one's
                units, rate = _current_units(r, training=file == RATES_FILE)
                rows.setdefault(r.get("rate_key", r["method"]), []).append((units, rate, "cpu_s" in r))
            except (ValueError, KeyError, TypeError, AttributeError):
                continue  # a line cut by a killed writer
    return rows


def _current_units(row: dict, training: bool = True) -> tuple[float | None, float]:
    """A row's units and seconds per unit in :func:`~.registry.budget_units`' current formula. A decision
    transformer's row from before :data:`~.registry.UNIT_FORMULA` 2 counted a one-block step as 0.5 of a block
    where it now counts :data:`~.registry.ONE_BLOCK_UNITS`: its units grow and its rate falls by that ratio,
    exact for a one-block job. The cpu profile trains no deeper backbone; the smoke profile's two-block
    context points are priced 18 % low by it (their units grow by 1.12, not 1.37), and their rows, a few
    seconds of training, price jobs of smoke's size only (:data:`RATE_SCALE`)."""
    units = float(row["units"]) if "units" in row else None
    rate = float(row["seconds_per_unit"])
    if training and row.get("unit_formula", 1) < 2 and row["method"] in reg.DT_FAMILY:  # evaluations' units never changed
        ratio = reg.ONE_BLOCK_UNITS / 0.5
        units, rate = (None if units is None else units * ratio), rate / ratio
    return units, rate


def median_rate(rows: list[tuple[float | None, float, bool]], units: float | None) -> float | None:
    """The median rate of ``rows`` that apply to a job of ``units`` (:data:`RATE_SCALE`; all rows
    where ``units`` is None); CPU-timed rows count once there are any. None where none apply."""
    fit = [(rate, cpu) for u, rate, cpu in rows if units is None or u is None or u * RATE_SCALE >= units]
    timed = [rate for rate, cpu in fit if cpu] or [rate for rate, _ in fit]
    return statistics.median(timed) if timed else None


def rates(root: Path | None = None, family: str | None = None, units: float | None = None) -> dict[str, float]:
    """Median measured training seconds per unit of budget, by rate key (:func:`~.registry.rate_key`),
    from the runs recorded in the cache (:func:`record_rate`) on CPUs of ``family`` (default: this
    machine's); methods never measured on that family are missing. With ``units``, only runs that
    apply to a job of that budget count (:data:`RATE_SCALE`). A method's rows timed in CPU seconds (``cpu_s``) count once
    it has any; older rows, timed by the wall clock, only until then."""
    out = {m: median_rate(rows, units) for m, rows in rate_rows(root, family).items()}
    return {m: r for m, r in out.items() if r is not None}


def record_rate(node) -> None:
    """Append the measured seconds per unit of a job (a :class:`~.jobgraph.Node`) the driver just saw
    trained: the CPU seconds its training took in its own process (``cpu_s`` of its record), which
    other processes on the machine do not inflate as they do its wall time. A record without them (a model trained
    before they were kept, or on a behaviour agent found in the cache) gives its wall time."""
    entry = cache.lookup_key(node.key)
    if entry is None:
        return
    record = json.loads((entry / "record.json").read_text())
    from .. import provenance
    units = max(1, reg.budget_units(node.profile, node.job))
    row = {"method": node.method, "rate_key": reg.rate_key(node.profile, node.job), "key": node.key,
           "cpu_family": provenance.cpu_family(),
           "wall_s": float(record["wall_s"]), "units": units, "unit_formula": reg.UNIT_FORMULA}
    if "cpu_s" in record:
        row |= {"cpu_s": float(record["cpu_s"]), "seconds_per_unit": float(record["cpu_s"]) / units}
    else:
        row["seconds_per_unit"] = row["wall_s"] / units
    with open(cache.cache_root() / RATES_FILE, "a") as f:  # one short line: an atomic append
        f.write(json.dumps(row) + "\n")


def eval_rates(root: Path | None = None, family: str | None = None) -> dict[str, float]:
    """Median measured evaluation seconds per unit (:func:`~.registry.eval_units`), by method, on CPUs
    of ``family`` (default: this machine's); methods never evaluated there are missing."""
    out = {m: median_rate(rows, None) for m, rows in rate_rows(root, family, EVAL_RATES_FILE).items()}
    return {m: r for m, r in out.items() if r is not None}


def record_eval_rate(method: str, units: int, cpu_s: float) -> None:
    """Append one evaluation's measured seconds per unit: the CPU seconds of the process that ran it."""
    from .. import provenance
    row = {"method": method, "cpu_family": provenance.cpu_family(), "units": int(units), "cpu_s": float(cpu_s),
           "seconds_per_unit": float(cpu_s) / max(1, int(units))}
    cache.cache_root().mkdir(parents=True, exist_ok=True)  # the evaluation's own entry is installed after this
    with open(cache.cache_root() / EVAL_RATES_FILE, "a") as f:  # one short line: an atomic append
        f.write(json.dumps(row) + "\n")

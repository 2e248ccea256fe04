"""The smoke book's results, as committed copies, one per CPU family: a change that should leave
every number as it is (a refactor, a move, a faster kernel) is checked against them by
``tests/test_notebooks.py``.

Kernels of different instruction sets round differently, even in fp32, so the same commit gives
the same numbers only on the same CPU family (:func:`uavdc_core.provenance.cpu_family`). A build is
compared bit for bit with the copy of its own family, and within :data:`REL_TOL` with every other
family's copy.

Refresh this machine's family's copy only when a change is meant to alter results, and say so in
the commit: ``python -m tests.golden <results folder of a smoke build>`` (e.g. ``results/smoke``).
The copy goes to ``smoke/<family>/``, the family read from the results files themselves.
"""
import json
import math
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent / "smoke"
FAMILY_FILE = "cpu_family.txt"

REL_TOL = 1e-3
"""How far two CPU families' smoke numbers may lie apart: relative to the larger magnitude, or
:data:`ABS_FLOOR` absolute, whichever is larger (numbers inside texts too, as the texts print them).
Measured on the smoke book: this AMX machine against itself with its kernels limited to AVX2
(``ATEN_CPU_CAPABILITY``, ``ONEDNN_MAX_CPU_ISA``, ``MKL_ENABLE_INSTRUCTIONS``) differed in about a
thousand numbers: by at most 4.2e-4 absolute (an interval's lower end near zero, -0.02828 against
-0.02786: the behaviour agents' online training amplifies a last-bit difference with every update) and, beyond 1e-3
absolute, by at most 2.6e-5 relative (a count of seeds printed in a text); the issue's AMD EPYC
(AVX2) build differed from the AMX copy by 3.3e-8 relative in the numbers it quoted. Since the study
pages carry budget checks (about 2,100 numbers differ), the largest gap is 1.4e-3 absolute: SAC-N's
half-to-full interval at one point of the D_max sweep (SAC-N's diverging critics amplify a last bit
as the agents' training does). With the lean behaviour agents (a1d8e48) the largest gap is 2.4e-3
absolute: TD3's interval at the 150 m height point, and a claims text printed 19.2 against 19.3 %,
one unit of its last digit (a text's numbers may differ by that much). An AMD EPYC with AVX512_BF16
(family ``AVX512+AVX512_BF16``, fp32 at smoke) against the AVX2 copy: 1,502 of 4,241 numbers differ,
none by more than 5.0e-3 absolute, one of 200 Q-guided picks (a pick share 0.22 against 0.225: two
candidates' Q values nearly tied). A changed formula moves numbers by far more than either bound."""
ABS_FLOOR = 5e-3
"""In the results' units (MB/J for efficiencies): well below any difference the book reports."""
_MACHINE_TEXT = re.compile(r"\d[\d.,]* core-hours")
"""Figures that a results text takes from the machine's measured speed (a plan's core-hours): they
differ between families as timings do, and between two runs of one family."""
_NUMBER = re.compile(r"[-+]?\d[\d,]*\.?\d*(?:[eE][-+]?\d+)?")
FAMILY_KEYS = ("cpu_family", "cpu_capability", "native_bf16")
"""Keys that name the machine, not a measurement: compared only within a family."""


def volatile(key: str) -> bool:
    """What differs between two builds of the same numbers: timings and the commit."""
    return key in ("commit", "train time (s)") or key.endswith("wall_s") or key.endswith("_ms")


def strip(value, drop: tuple[str, ...] = ()):
    """The results without what two builds of the same numbers may differ in (see :func:`volatile`,
    :data:`_MACHINE_TEXT`), and without the keys ``drop``."""
    if isinstance(value, dict):
        return {k: strip(v, drop) for k, v in value.items() if not volatile(str(k)) and k not in drop}
    if isinstance(value, list):
        return [strip(v, drop) for v in value]
    if isinstance(value, str):
        return _MACHINE_TEXT.sub("# core-hours", value)
    return value


def _close(e, a, rel: float) -> bool:
    if rel == 0.0 or isinstance(e, bool) or isinstance(a, bool):
        return e == a
    if isinstance(e, (int, float)) and isinstance(a, (int, float)):
        if math.isnan(e) or math.isnan(a):
            return math.isnan(e) and math.isnan(a)
        # the bound itself included: a difference of exactly ABS_FLOOR (one of 200 candidate picks, 0.22 against
        # 0.225 between AVX2 and AVX512+AVX512_BF16) computes to a hair above it in floats
        return abs(e - a) <= max(rel * max(abs(e), abs(a)), ABS_FLOOR) * (1 + 1e-9)
    if isinstance(e, str) and isinstance(a, str) and e != a:  # the same words, numbers within tolerance
        ne, na = _NUMBER.findall(e), _NUMBER.findall(a)
        return (_NUMBER.sub("#", e) == _NUMBER.sub("#", a) and len(ne) == len(na)
                and all(_close(float(x.replace(",", "")), float(y.replace(",", "")), rel)
                        or abs(float(x.replace(",", "")) - float(y.replace(",", ""))) <= 1.000001 * _last_place(x)
                        for x, y in zip(ne, na)))
    return e == a


def _last_place(printed: str) -> float:
    """One unit in the last printed decimal of a number in a text: two families' values either side
    of a rounding boundary print one unit apart (19.2 against 19.3 %). A whole number (a count)
    gets none."""
    mantissa = printed.lower().split("e")[0]
    return 10.0 ** -len(mantissa.split(".")[1]) if "." in mantissa and mantissa.split(".")[1] else 0.0


def differences(expected, actual, path: str = "", rel: float = 0.0) -> list[str]:
    """Where ``actual`` differs from ``expected``: exactly (``rel`` 0), or numbers by more than
    ``rel`` of their magnitude (strings, booleans and structure always exactly)."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        out = [f"{path}.{k}: missing" for k in expected if k not in actual]
        out += [f"{path}.{k}: new" for k in actual if k not in expected]
        for k in expected.keys() & actual.keys():
            out += differences(expected[k], actual[k], f"{path}.{k}", rel)
        return out
    if isinstance(expected, list) and isinstance(actual, list) and len(expected) == len(actual):
        return [d for i, (e, a) in enumerate(zip(expected, actual)) for d in differences(e, a, f"{path}[{i}]", rel)]
    return [] if _close(expected, actual, rel) else [f"{path}: {str(expected)[:80]} -> {str(actual)[:80]}"]


def largest_relative_difference(expected, actual) -> float:
    """The largest relative difference between two results trees' numbers (0 where equal)."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        return max([largest_relative_difference(expected[k], actual[k]) for k in expected.keys() & actual.keys()],
                   default=0.0)
    if isinstance(expected, list) and isinstance(actual, list):
        return max([largest_relative_difference(e, a) for e, a in zip(expected, actual)], default=0.0)
    if (isinstance(expected, (int, float)) and isinstance(actual, (int, float)) and not isinstance(expected, bool)
            and not isinstance(actual, bool) and not (math.isnan(expected) or math.isnan(actual))):
        scale = max(abs(expected), abs(actual))
        return 0.0 if abs(expected - actual) <= ABS_FLOOR else abs(expected - actual) / scale
    return 0.0


def slug(family: str) -> str:
    """A folder name for a CPU family: ``AVX512+AMX`` -> ``avx512-amx``."""
    return re.sub(r"[^a-z0-9]+", "-", family.lower()).strip("-")


def copies() -> dict[str, Path]:
    """The committed copies: CPU family -> folder."""
    return {(d / FAMILY_FILE).read_text().strip(): d for d in sorted(HERE.iterdir())
            if (d / FAMILY_FILE).is_file()} if HERE.is_dir() else {}


def family_of(results: Path) -> str:
    """The one CPU family that wrote a results folder (an error if its files disagree)."""
    families = {json.loads(f.read_text()).get("cpu_family") for f in Path(results).glob("*.json")}
    families.discard(None)
    if len(families) != 1:
        raise ValueError(f"{results}: the results files name {len(families)} CPU families ({sorted(families)}); "
                         "a copy is of one family's build")
    return families.pop()


def write(results: Path) -> Path:
    """Write the copy of the family that made ``results``; returns its folder."""
    family = family_of(results)
    out = HERE / slug(family)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.json"):
        old.unlink()
    for f in sorted(Path(results).glob("*.json")):
        (out / f.name).write_text(json.dumps(strip(json.loads(f.read_text())), indent=1, sort_keys=True) + "\n")
    (out / FAMILY_FILE).write_text(family + "\n")
    return out

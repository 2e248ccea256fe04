"""How often the budget check can show a plateau: the power of
:func:`~uavdc_core.pipeline.experiments.plateau_test` at a given number of training seeds, for the spread of the
per-seed changes this build measured.

The check reads "at plateau" when the 95 % interval of the mean change lies inside ±margin, i.e. when
``|mean| + t(n-1) s / sqrt(n) < margin``. With few seeds the Student t (4.30 at n = 3) makes that interval wide even
for a model whose score no longer moves: a check that reads "undetermined" may be one that could not have read
anything else. This module says how likely that was, so that a reader (and whoever sets the seeds) can tell a model
still rising from a check too weak to see its plateau."""
from __future__ import annotations

RESULT_NEUTRAL = True  # reads results, trains nothing (see cache.code_version)

import numpy as np
from scipy import integrate, stats

from .views import Table

__all__ = ["plateau_power", "pooled_spread", "power_table", "SEEDS_SHOWN", "DRIFTS"]

SEEDS_SHOWN = (3, 5, 8, 12)
"""The training-seed counts the power table lists (the build's own is added)."""
DRIFTS = (0.0, 0.25, 0.5)
"""The true mean changes the table assumes, as fractions of the margin (0: a model at its plateau)."""
DT_FAMILY = ("dt", "llm_dt", "llm_crdt")


def plateau_power(n: int, spread: float, drift: float = 0.0, margin: float = 1.0) -> float:
    """P(the check on ``n`` seeds reads "at plateau") when each seed's change is normal with mean ``drift`` and
    standard deviation ``spread`` (all in the margin's units unless ``margin`` says otherwise).

    The sample mean ~ N(drift, spread^2 / n) and the sample s (with (n-1) s^2 / spread^2 ~ chi^2(n-1)) are
    independent, so the probability is one integral over s of the chance that the mean lands within
    ``margin - t s / sqrt(n)`` of zero."""
    if n < 2:
        return 0.0
    if spread <= 0:
        return float(abs(drift) < margin)
    t = float(stats.t.ppf(0.975, n - 1))
    se = spread / np.sqrt(n)

    def given_s(s: float) -> float:
        room = margin - t * s / np.sqrt(n)
        inside = stats.norm.cdf((room - drift) / se) - stats.norm.cdf((-room - drift) / se)
        density = stats.chi2.pdf((n - 1) * s * s / spread ** 2, n - 1) * 2 * (n - 1) * s / spread ** 2
        return float(inside * density)

    widest = margin * np.sqrt(n) / t   # beyond this s no mean passes
    return float(integrate.quad(given_s, 0.0, widest, limit=200)[0])


def pooled_spread(checks: dict[str, dict], methods=DT_FAMILY) -> tuple[float, int]:
    """The spread of the per-seed changes of ``methods``' checks, each about its own mean and in units of its own
    margin, pooled: (standard deviation / margin, degrees of freedom). (nan, 0) without two seeds anywhere."""
    ss, df = 0.0, 0
    for m in methods:
        b = checks.get(m) or {}
        per = np.asarray(b.get("per_seed_change") or [], float)
        if per.size > 1 and b.get("margin"):
            z = per / float(b["margin"])
            ss, df = ss + float(((z - z.mean()) ** 2).sum()), df + per.size - 1
    return (float(np.sqrt(ss / df)), df) if df else (float("nan"), 0)


def power_table(checks: dict[str, dict], seeds_now: int, labels: dict[str, str], name: str) -> Table:
    """The chance that the budget check shows a plateau, by training seeds (rows) and true mean change (columns),
    at the spread this build's DT family measured (:func:`pooled_spread`)."""
    spread, df = pooled_spread(checks)
    rows = {}
    for n in sorted({*SEEDS_SHOWN, seeds_now}):
        key = f"{n} seed{'' if n == 1 else 's'}" + (" (this build)" if n == seeds_now else "")
        rows[key] = {_drift_words(d): (_percent(plateau_power(n, spread, d)) if df else "–") for d in DRIFTS}
    from .rules import and_list
    family = and_list([labels[m] for m in DT_FAMILY if m in checks])
    spread_words = (f"{spread:.2f} of the margin ({df} degrees of freedom)" if df else
                    "not measured (no method has two seeds)")
    return Table(rows, index="training seeds", fmt="{}", name=name,
                 caption=f"How often the budget check can read “at plateau”: the probability that the 95 % interval of "
                         f"the mean change lies inside ±margin on n training seeds, if each seed's change is normal "
                         f"with the given mean and the spread this build's checks of {family} show, pooled about each "
                         f"method's own mean: {spread_words}. A model whose score no longer moves has a mean change "
                         f"of 0; an “undetermined” check where this is small says the seeds, not the budget, fall "
                         f"short (uavdc_core.report.check_power).")


def _percent(p: float) -> str:
    return "> 99 %" if p >= 0.995 else "< 1 %" if p < 0.005 else f"{100 * p:.0f} %"


def _drift_words(d: float) -> str:
    return "mean change 0" if d == 0 else f"mean change {d:g} × margin"

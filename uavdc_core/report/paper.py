"""Every number of the paper that this book sets beside its own, each with the table, figure or
passage it comes from. Nothing here is measured: pages and the claims page label these values as
the paper's, and read them from here rather than typing them again.
"""
from __future__ import annotations

RESULT_NEUTRAL = True  # moves results around; editing it retrains nothing (see cache.code_version)

from typing import NamedTuple

__all__ = ["TableIIRow", "TABLE_II", "LLM_CRDT_DEFAULT", "PAPER_SWEEP_GAIN_PCT", "PAPER_SWEEP_GAIN_OVER",
           "GAIN_OVER_DT_PCT", "MAX_GAIN_OVER_DT_PCT", "sweep_readings", "SCHEDULER_MAX_GAIN_PCT"]


class TableIIRow(NamedTuple):
    efficiency: float
    """LLM-CRDT's energy efficiency (MB/J) with the GPT-2 backbone."""
    total_parameters: int
    trainable_pct: float


TABLE_II: dict[int | str, TableIIRow] = {
    0: TableIIRow(1.1704, 126_148_816, 1.35),
    8: TableIIRow(1.9157, 126_591_184, 1.69),
    16: TableIIRow(2.2975, 127_033_552, 2.04),
    24: TableIIRow(2.3945, 127_475_920, 2.38),
    32: TableIIRow(2.4632, 127_918_288, 2.72),
    "full": TableIIRow(1.77825, 338_215_812, 100.0),
}
"""Table II: LLM-CRDT at each LoRA rank (0 = frozen backbone, "full" = full fine-tuning)."""

LLM_CRDT_DEFAULT = TABLE_II[16].efficiency
"""LLM-CRDT at the default setting (Table II, r = 16): the paper's only number for it."""

PAPER_SWEEP_GAIN_PCT = {"n_devices": 29.5, "d_max": 25.0, "omega_max": 36.7, "height": 25.0}
"""LLM-CRDT's gain (%) that Section V-A states for each system sweep of Fig. 5 (a)-(d); what each is a
gain over is :data:`PAPER_SWEEP_GAIN_OVER` (not always DT)."""

PAPER_SWEEP_GAIN_OVER = {"n_devices": "dt", "d_max": "benchmarks", "omega_max": "benchmarks", "height": "dt"}
"""What each number of :data:`PAPER_SWEEP_GAIN_PCT` is a gain over: "dt" (“a 29.5% improvement” over DT,
“surpasses DT by 25%”), or "benchmarks" (“than the benchmarks”: the claims page reads it against the
strongest other method at each point)."""

GAIN_OVER_DT_PCT = PAPER_SWEEP_GAIN_PCT
"""The old name of :data:`PAPER_SWEEP_GAIN_PCT`, kept for its callers: two of its numbers are over the
benchmarks, not over DT (review 9, B9-2)."""

MAX_GAIN_OVER_DT_PCT = 36.7
"""The abstract's "up to 36.7 % higher energy efficiency than" DT (the largest of Fig. 5), which Section V-A
puts on the azimuth sweep as a gain "than the benchmarks"."""


def sweep_readings(sweep: str) -> dict[str, float]:
    """The paper's numbers for one system sweep, by what each is a gain over ("dt", "benchmarks"): Section
    V-A's (:data:`PAPER_SWEEP_GAIN_PCT`), and on the azimuth sweep the abstract's over DT beside it."""
    out = {PAPER_SWEEP_GAIN_OVER[sweep]: PAPER_SWEEP_GAIN_PCT[sweep]}
    return {"dt": MAX_GAIN_OVER_DT_PCT, **out} if sweep == "omega_max" else out

SCHEDULER_MAX_GAIN_PCT = 55.0
"""Fig. 7, Section V-C: Algorithm 1's largest gain over the baseline schedulers."""

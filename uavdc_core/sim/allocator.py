"""Algorithm 1 of the paper: optimal device selection and RB allocation for one slot.

The slot's problem (15) is a maximum-weight bipartite matching between covered devices and RBs
with edge weights Omega_{n,m} = min{r_{n,m} delta_hover, D_{n,t}} (eq. 17). Two exact solvers:

* ``"lp"`` -- the paper's route: the balanced graph with virtual vertices and the relaxed
  linear program (19), solved with HiGHS. Its constraint matrix is totally unimodular
  (Remark 1), so a vertex optimum is integral.
* ``"hungarian"`` -- :func:`scipy.optimize.linear_sum_assignment` on the rectangle, the default.

Baseline schedulers of the paper's Section V-C ("random", "data_aware", "gain_aware") pick a
feasible matching by another rule; its true value is then measured with Omega.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment, linprog
from scipy.sparse import coo_matrix

__all__ = ["edge_weights", "allocate", "matching_value", "schedule", "random_weights", "compare_methods",
           "METHODS", "SCHEDULERS"]

METHODS = ("hungarian", "lp")
SCHEDULERS = ("optimal", "random", "data_aware", "gain_aware")


def edge_weights(rates_bps: np.ndarray, remaining_mb: np.ndarray, hover_s: float,
                 data_unit_bits: float = 1e6) -> np.ndarray:
    """Omega_{n,m} = min{r_{n,m} delta_hover, D_{n,t}}, eq. (17), in MB, for covered devices.

    :param rates_bps: (N_c, M) achievable rates of the covered devices on each RB, bit/s.
    :param remaining_mb: (N_c,) remaining data D_{n,t} of those devices, MB.
    :param hover_s: hovering time delta_hover of the slot, seconds.
    """
    rates = np.asarray(rates_bps, dtype=float)
    remaining = np.asarray(remaining_mb, dtype=float)
    return np.minimum(rates * (hover_s / data_unit_bits), remaining[:, None])


def _check_weights(weights: np.ndarray) -> np.ndarray:
    w = np.asarray(weights, dtype=float)
    if w.ndim != 2:
        raise ValueError(f"weights must be a 2-D (devices x RBs) array, got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError("weights must be finite and >= 0 (eq. 17 gives Omega >= 0)")
    return w


def _allocate_lp(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Problem (19): the balanced S x S graph (S = max(N, M), virtual vertices weigh 0), relaxed LP."""
    n, m = w.shape
    s = max(n, m)
    omega = np.zeros((s, s))
    omega[:n, :m] = w
    # c is flattened row-major: c[i * s + j]. Row constraints (19b), then column constraints (19a).
    idx = np.arange(s * s)
    rows = np.concatenate([idx // s, s + idx % s])
    a_eq = coo_matrix((np.ones(2 * s * s), (rows, np.concatenate([idx, idx]))), shape=(2 * s, s * s))
    # Dual simplex returns a basic (vertex) solution, which total unimodularity makes integral.
    res = linprog(-omega.ravel(), A_eq=a_eq.tocsr(), b_eq=np.ones(2 * s), bounds=(0.0, 1.0),
                  method="highs-ds")
    if res.status != 0:
        raise RuntimeError(f"HiGHS failed on the matching LP: {res.message}")
    c = res.x.reshape(s, s)[:n, :m]
    r, k = np.nonzero(c > 0.5)
    return r, k


def allocate(weights: np.ndarray, method: str = "hungarian") -> tuple[np.ndarray, np.ndarray]:
    """Maximum-weight matching of devices to RBs (Algorithm 1).

    :param weights: (N, M) edge weights Omega, >= 0.
    :param method: ``"hungarian"`` (default) or ``"lp"`` (the paper's LP route).
    :return: ``(rows, cols)`` -- matched device and RB indices; pairs of zero weight are dropped.
    """
    w = _check_weights(weights)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if w.size == 0:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    if method == "hungarian":
        r, k = linear_sum_assignment(w, maximize=True)
    else:
        r, k = _allocate_lp(w)
    keep = w[r, k] > 0
    return r[keep].astype(int), k[keep].astype(int)


def matching_value(weights: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> float:
    """Sum of Omega over the matched pairs: the data collected in the slot, MB."""
    return float(np.asarray(weights, dtype=float)[rows, cols].sum())


def schedule(scheduler: str, weights: np.ndarray, remaining_mb: np.ndarray, gains: np.ndarray,
             rng: np.random.Generator, method: str = "hungarian") -> tuple[np.ndarray, np.ndarray]:
    """Device selection and RB allocation by one of the paper's schedulers (Section V-C).

    :param scheduler: ``"optimal"`` (Algorithm 1 on Omega), ``"random"`` (a random matching of
        covered devices to RBs), ``"data_aware"`` (max-weight matching on D_{n,t}) or
        ``"gain_aware"`` (max-weight matching on g_{n,t}).
    :param weights: (N_c, M) Omega of the covered devices.
    :param remaining_mb: (N_c,) remaining data; ``gains``: (N_c,) channel gains.
    :return: ``(rows, cols)`` into ``weights``; the caller measures the true value with Omega.
    """
    w = _check_weights(weights)
    n, m = w.shape
    if scheduler == "optimal":
        return allocate(w, method)
    if scheduler == "random":
        k = min(n, m)
        rows, cols = rng.permutation(n)[:k], rng.permutation(m)[:k]
    elif scheduler == "data_aware":
        proxy = np.broadcast_to(np.asarray(remaining_mb, dtype=float)[:, None], (n, m))
        rows, cols = linear_sum_assignment(proxy, maximize=True)
    elif scheduler == "gain_aware":
        proxy = np.broadcast_to(np.asarray(gains, dtype=float)[:, None], (n, m))
        rows, cols = linear_sum_assignment(proxy, maximize=True)
    else:
        raise ValueError(f"scheduler must be one of {SCHEDULERS}, got {scheduler!r}")
    keep = w[rows, cols] > 0
    return rows[keep].astype(int), cols[keep].astype(int)


def random_weights(rng: np.random.Generator, n: int, m: int, zero_fraction: float = 0.3,
                   tie_levels: int | None = None) -> np.ndarray:
    """A random (n, m) weight matrix for checking the solvers: some zeros (devices with nothing to
    send), optionally only ``tie_levels`` distinct values so that optima are tied."""
    w = rng.random((n, m))
    if tie_levels:
        w = np.ceil(w * tie_levels) / tie_levels
    w[rng.random((n, m)) < zero_fraction] = 0.0
    return w


def compare_methods(rng: np.random.Generator, instances: int = 100,
                    sizes: tuple[tuple[int, int], ...] = ((100, 10), (5, 10), (10, 10), (30, 3))) -> dict:
    """Solve random instances with both exact methods; returns the largest gap between their
    optimal values and the mean solve time of each, per size."""
    import time

    out = {}
    for n, m in sizes:
        gap, times = 0.0, {k: 0.0 for k in METHODS}
        for i in range(instances):
            w = random_weights(rng, n, m, tie_levels=4 if i % 2 else None)
            values = {}
            for meth in METHODS:
                t0 = time.perf_counter()
                rows, cols = allocate(w, meth)
                times[meth] += time.perf_counter() - t0
                values[meth] = matching_value(w, rows, cols)
            gap = max(gap, abs(values["lp"] - values["hungarian"]))
        out[f"{n}x{m}"] = {"max_gap": gap, **{f"{k}_ms": 1e3 * v / instances for k, v in times.items()}}
    return out

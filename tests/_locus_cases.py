"""Analytic root-locus cases shared by the engines' tests (numpy, eigvals, numba)."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment


def companion(num: list[float], den: list[float]) -> tuple[np.ndarray, ...]:
    """Controllable canonical form of num/den (den monic), written apart from flexdyn."""
    n = len(den) - 1
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1] = -np.asarray(den[::-1][:-1], float)
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[: len(num)] = np.asarray(num[::-1], float)
    return a, b, c


def breakaway_error(rl) -> float:
    """``1 / (s (s + 2))``: ``s^2 + 2 s + x = 0``, a double root at ``x = 1`` (``s = -1``),
    then ``-1 +- j sqrt(x - 1)``. The largest error of the locus's roots against that, as a
    fraction of its tolerance (a double root is sqrt(eps)-conditioned: 1e-6 near ``x = 1``,
    1e-12 elsewhere, relative): at most 1 when the locus is right."""
    exact = -1.0 + np.sqrt((1.0 - rl.gains).astype(complex))
    lo = np.sort_complex(np.stack([exact, -2.0 - exact], axis=1))
    got = np.sort_complex(rl.roots)
    tol = np.where(np.abs(rl.gains - 1.0) < 1e-3, 1e-6, 1e-12)
    scale = tol * np.maximum(1.0, np.abs(lo).max(axis=1))
    return float((np.abs(got - lo).max(axis=1) / scale).max())


def worst_against_eigenvalues(a, b, c, gains, roots) -> float:
    """Largest distance (relative to max(1, |z|)) between each gain's roots and
    ``np.linalg.eigvals(A - x b c^T)``, one to one (optimal assignment)."""
    worst = 0.0
    for x, z in zip(gains, roots, strict=True):
        ev = np.linalg.eigvals(a - x * np.outer(b, c))
        cost = np.abs(z[:, None] - ev[None, :])
        r, k = linear_sum_assignment(cost)
        worst = max(worst, float(np.max(cost[r, k] / np.maximum(1.0, np.abs(z[r])))))
    return worst

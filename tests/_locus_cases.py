"""Analytic root-locus cases shared by the engines' tests (numpy, eigvals, numba)."""

from __future__ import annotations

import numpy as np


def check_breakaway(rl) -> None:
    """``1 / (s (s + 2))``: ``s^2 + 2 s + x = 0``, a double root at ``x = 1`` (``s = -1``),
    then ``-1 +- j sqrt(x - 1)`` (the pair leaves along ``Re s = -1`` to infinity)."""
    exact = -1.0 + np.sqrt((1.0 - rl.gains).astype(complex))
    lo = np.sort_complex(np.stack([exact, -2.0 - exact], axis=1))
    got = np.sort_complex(rl.roots)
    # a double root is sqrt(eps)-conditioned: compare near x = 1 to 1e-6
    tol = np.where(np.abs(rl.gains - 1.0) < 1e-3, 1e-6, 1e-12)
    assert np.all(np.abs(got - lo).max(axis=1) <= tol * np.maximum(1.0, np.abs(lo).max(axis=1)))
    assert np.abs(rl.roots[-1]).max() > 19.0  # gone towards infinity (|s| = sqrt(x))
    assert rl.crossings == ()

"""Closed-loop roots of a large SISO loop by continuation in the gain, not one eigen-solve per gain.

The roots of ``A - x b c^T`` are the zeros of ``1 + x L(s)``. Given ``L`` and ``dL/ds`` in
closed form (``O(n)`` per point), Newton's method from a linear predictor moves every
root from one gain to the next in ``O(n^2)``, against ``O(n^3)`` for an eigen-solve: at 84
states, one gain costs a few Newton steps on an ``(84, 40)`` array instead of an 84 x 84
``geev``.

Every gain's root set is checked before it is kept: each root converged to round-off,
the roots are distinct, and their sum equals the trace of ``A - x b c^T`` (a root lost to
its neighbour fails that). A gain that fails any check, and the first two gains (no predictor
yet), are solved by ``eigvals`` instead, its roots put in the previous row's order.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["continued_eigenvalues"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: ``loop(s) -> (L(s), dL/ds)`` for complex ``s`` of any shape.
Loop = Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]]


def continued_eigenvalues(
    a: FloatArray, b: FloatArray, c: FloatArray, gains: FloatArray, loop: Loop
) -> tuple[ComplexArray, FloatArray, int]:
    """Eigenvalues of ``A - x b c^T`` at ascending ``gains``, their separations, and how many
    gains used ``eigvals``.

    Parameters
    ----------
    a, b, c : ndarray
        The open loop, shapes ``(n, n)``, ``(n,)``, ``(n,)``.
    gains : ndarray, shape (n_gains,)
        Ascending, the first 0.
    loop : callable
        ``L(s) = c^T (sI - A)^{-1} b`` and its derivative, in closed form.

    Returns
    -------
    roots : ndarray of complex, shape (n_gains, n)
        Row ``k`` continues row ``k - 1`` root by root (where continued).
    separation : ndarray, shape (n_gains, n)
        Each root's distance to the nearest other root of its row.
    n_eig : int
        Gains solved by ``numpy.linalg.eigvals`` (checks failed or no predictor yet).
    """
    n = a.shape[0]
    bc = np.outer(b, c)
    trace_a, cb = float(np.trace(a)), float(c @ b)
    scale = max(1.0, float(np.max(np.abs(np.linalg.eigvals(a)))))
    out = np.empty((gains.size, n), dtype=complex)
    sep = np.empty((gains.size, n))
    partner = np.arange(n)  # z[partner[i]] is conj(z[i]) in the current order
    n_eig = 0
    for k, x in enumerate(gains):
        z = None
        if k >= 2 and x > 0:  # two rows in one order give a linear predictor
            x1, x2 = gains[k - 1], gains[k - 2]
            guess = out[k - 1] + (out[k - 1] - out[k - 2]) * ((x - x1) / (x1 - x2))
            found = _newton(guess, float(x), loop, trace_a - x * cb, scale, partner)
            if found is not None:
                z, sep[k] = found
        if z is None:
            z = np.linalg.eigvals(a - x * bc).astype(complex)
            n_eig += 1
            if k > 0:  # keep the rows in the previous row's order (nearest, greedy)
                z = _follow(out[k - 1], z)
            sep[k] = _nearest_other(z)
            partner = np.argmin(np.abs(z[:, None] - np.conj(z)[None, :]), axis=1)
        out[k] = z
    return out, sep, n_eig


def _nearest_other(z: ComplexArray) -> FloatArray:
    """Each root's distance to the nearest other root of the set."""
    d = np.abs(z[:, None] - z[None, :])
    d[np.diag_indices_from(d)] = np.inf
    return np.asarray(d.min(axis=1))


def _newton(
    z0: ComplexArray,
    x: float,
    loop: Loop,
    trace: float,
    scale: float,
    partner: NDArray[np.intp],
) -> tuple[ComplexArray, FloatArray] | None:
    """Newton on ``1 + x L(s)`` from ``z0``: the roots and their separations, or None unless
    the result passes every check."""
    z = z0.copy()
    eps = np.finfo(float).eps
    last = None
    with np.errstate(all="ignore"):
        for _ in range(12):
            lv, dl = loop(z)
            step = (1.0 + x * lv) / (x * dl)
            if not np.all(np.isfinite(step)):
                return None
            z = z - step
            size = np.abs(step)
            unit = eps * np.maximum(np.abs(z), 1e-3 * scale)
            # at round-off, or quadratic convergence under way and the error left after this
            # step (about step^3 / previous step^2) at round-off
            if np.all(size <= 8 * unit) or (
                last is not None and np.all(size**3 <= 4 * unit * last**2)
            ):
                break
            last = size
        else:
            return None
    # distinct (no two Newton runs on one root) and complete (the sum of the roots is the trace)
    sep = _nearest_other(z)
    if np.min(sep) < 1e-7 * scale:
        return None
    if abs(np.sum(z) - trace) > 1e-9 * (float(np.sum(np.abs(z))) + scale):
        return None
    # conjugate symmetry of a real loop: each root's conjugate is its partner's (the
    # pairing of the last eigen-solved row; a pair meeting on the real axis fails here)
    if np.max(np.abs(z - np.conj(z[partner]))) > 1e-8 * scale:
        return None
    return z, sep


def _follow(prev: ComplexArray, z: ComplexArray) -> ComplexArray:
    """``z`` reordered so that each entry is the nearest still-free one to ``prev``'s."""
    free = np.ones(z.size, dtype=bool)
    out = np.empty_like(z)
    for i in np.argsort(np.min(np.abs(prev[:, None] - z[None, :]), axis=1)):
        j = int(np.argmin(np.where(free, np.abs(z - prev[i]), np.inf)))
        out[i] = z[j]
        free[j] = False
    return out

"""A compiled root locus for small loops (numba, optional): the whole pipeline in one pass.

:func:`flexdyn.control.rootlocus.root_locus` without a closed-form loop solves one batched
eigenvalue problem per round and then refines, matches and brackets in numpy; at 8 states
and 500 gains that is mostly numpy's per-call overhead on tiny arrays. When numba is
installed (``pip install 'flexdyn[fast]'``) this module does the same job in one compiled
pass, gain by gain:

* the closed-loop roots at gain ``x`` are the zeros of ``p(s) = prod(s - p_i) + x K
  prod(s - z_j)`` (the open loop's poles ``p_i`` = ``eigvals(A)``, its transmission zeros
  ``z_j`` by the QZ algorithm on the Rosenbrock pencil, ``K`` from ``c (sI - A)^-1 b`` at a
  test point, the whole form checked against the state space at two more points before it
  is used); each gain's set is found by the Aberth-Ehrlich iteration (all roots at once,
  no two converging to one) from the previous gains' linear predictor, each root until its
  step is at round-off or ``|p|`` is below its evaluation error bound;
* every set is checked as :mod:`flexdyn.control.locus.continuation` checks its rows
  (converged, distinct, summing to ``trace(A - x b c)``, closed under conjugation);
* an interval whose roots move more than ``move_fraction`` of their separation is split
  (into ``ceil(1.5 ratio)`` pieces, 2..32) before its far gain is accepted, with the same
  exemptions as the numpy path (near a branch point; a real-axis meeting resolved to 1e-4
  of its gain; a width of 1e-9 of the range); the columns are the continuation itself;
* each imaginary-axis crossing is bracketed by Illinois on ``Re z(x)`` as in numpy.

Anything the pass cannot vouch for (a set that fails its checks, a product form that does
not reproduce the state space, too many gains) returns None, and the caller runs the numpy
path, which stays the reference the tests compare against.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.locus.batched import product_form

__all__ = ["available", "fast_root_locus"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: More states than this: the numpy path (whose eigen-solves are then the cost anyway).
MAX_STATES = 40


@functools.cache
def available() -> bool:
    """Whether numba can be imported (the compiled pass is then used by default)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def fast_root_locus(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    g: FloatArray,
    row0: ComplexArray,
    move_fraction: float,
    scale: float,
    max_gains: int,
) -> tuple[FloatArray, ComplexArray, list[tuple[float, float, int, int]]] | None:
    """The refined gains, the tracked roots (columns continuous, row 0 ``row0``) and the
    crossings ``(gain, omega, interval, column)``; None where the numpy path must decide.

    Parameters
    ----------
    a, b, c : ndarray
        The open loop, shapes ``(n, n)``, ``(n,)``, ``(n,)``.
    g : ndarray
        The initial gains (dimensionless), ascending from 0.
    row0 : ndarray of complex
        The roots at gain 0 (``eigvals(A)``, rad/s) in the order the columns take.
    move_fraction : float
        The largest step of a root between accepted gains, a fraction of its separation.
    scale : float
        The size of the open loop's largest pole, rad/s (at least 1).
    max_gains : int
        The refined grid's bound.
    """
    n = a.shape[0]
    if n > MAX_STATES or n < 1 or not available():
        return None
    form = product_form(a, b, c, scale)
    if form is None:
        return None
    lam, zer, kk = form.poles, form.zeros, form.gain
    from flexdyn.control.locus.kernels import crossings, locus

    trace_a, cb = float(np.trace(a)) / scale, float(c @ b) / scale
    with np.errstate(all="ignore"):
        gains, rows, m, status = locus(
            lam,
            zer.astype(np.complex128),
            float(kk),
            np.ascontiguousarray(g, dtype=float),
            np.ascontiguousarray(row0 / scale, dtype=np.complex128),
            trace_a,
            cb,
            float(move_fraction),
            int(max_gains),
            float(g[-1]),
            1.0,
        )
    if status != 0:
        return None
    gains, rows = gains[:m].copy(), rows[:m].copy()
    with np.errstate(all="ignore"):
        cg, cw, ci, ck, good = crossings(
            gains, rows, m, lam, zer.astype(np.complex128), float(kk), 1.0, trace_a, cb
        )
    if not good:
        return None
    roots = rows * scale
    out = [(float(cg[t]), float(cw[t]) * scale, int(ci[t]), int(ck[t])) for t in range(cg.size)]
    return gains, np.asarray(roots, dtype=complex), out

"""The destabilising perturbation: the smallest scaling of the box found unstable.

The upper bound of :mod:`.margin` is a point ``d* = t u`` of parameter space (``|u|_inf = 1``)
at which the LFT's closed loop ``A(Delta)`` has an eigenvalue on the imaginary axis, found

* along directions: the frequency-domain lower bound's ``Delta`` (a hint), every vertex of
  the box (up to six parameters), the axes, and random directions, each scanned for its first
  crossing (41 points on ``(0, t_max]``, then 40 bisections);
* by Nelder-Mead on the direction from the best of them (the first crossing as a function
  of ``u``).

It is a search: the point it returns is destabilising (and :mod:`.margin` verifies it on the
directly built loop at 0.99 and 1.01 of it), but it need not be the smallest. The brute-force
check of the search (every vertex and edge of the box, a fine scan of the scaling) is in the
theory note's across-the-flight section.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.robust.lft import LoopLFT
from flexdyn.exceptions import InputError
from flexdyn.numerics.scan import first_true

__all__ = ["brute_force", "destabilise", "directions", "first_crossing"]

FloatArray = NDArray[np.float64]


def first_crossing(lft: LoopLFT, u: FloatArray, t_max: float, scan: int = 41) -> float:
    """The smallest ``t`` in (0, t_max] with the loop at ``t u`` unstable (inf if none).

    Parameters
    ----------
    lft : LoopLFT
        The loop (its closed-loop eigenvalues at ``t u``).
    u : ndarray, shape (k,)
        The direction in the normalised parameters (dimensionless).
    t_max : float
        The largest scaling scanned (dimensionless).
    scan : int
        Points of the scan of ``(0, t_max]`` before the bisection (40 halvings).

    Returns
    -------
    float
        The first crossing found (a window narrower than ``t_max / scan`` can be missed).
    """

    def unstable(t: float) -> bool:
        try:
            return not lft.is_stable(t * u)
        except InputError:
            return True

    return first_true(unstable, np.linspace(0, t_max, scan)[1:], 40)


def directions(lft: LoopLFT, hint: FloatArray | None, seed: int) -> list[FloatArray]:
    """The hint and its negative, the vertices (up to six parameters), the axes, 20 random.

    Parameters
    ----------
    lft : LoopLFT
        The loop (its number of parameters).
    hint : ndarray or None
        A direction from the frequency-domain lower bound.
    seed : int
        Of the random directions.

    Returns
    -------
    list of ndarray
        Directions with ``|u|_inf = 1``.
    """
    k = len(lft.params)
    out = [] if hint is None else [hint, -hint]
    if k <= 6:
        out += [np.array(v, dtype=float) for v in itertools.product((-1.0, 1.0), repeat=k)]
    out += [s * np.eye(k)[i] for i in range(k) for s in (-1.0, 1.0)]
    rng = np.random.default_rng(seed)
    out += list(rng.uniform(-1, 1, (20, k)))
    return [u / np.max(np.abs(u)) for u in out if np.max(np.abs(u)) > 0]


def destabilise(
    lft: LoopLFT,
    hint: FloatArray | None,
    t_max: float,
    seed: int,
    start: tuple[float, FloatArray | None] = (float("inf"), None),
) -> tuple[float, FloatArray | None]:
    """The smallest first crossing found along directions, then Nelder-Mead on the direction.

    Parameters
    ----------
    lft : LoopLFT
        The loop.
    hint : ndarray or None
        A direction to try first.
    t_max : float
        The largest scaling searched (dimensionless).
    seed : int
        Of the random directions.
    start : tuple
        A crossing known already ``(t, u)``.

    Returns
    -------
    tuple
        ``(t, u)``: the smallest crossing found and its direction (``(inf, None)`` if none).
    """
    best_t, best_u = start
    for u in directions(lft, hint, seed):
        t = first_crossing(lft, u, min(t_max, best_t))
        if t < best_t:
            best_t, best_u = t, u
    if best_u is not None and np.isfinite(best_t) and len(lft.params) > 1:
        from scipy.optimize import minimize

        top = best_t

        def first(u: FloatArray) -> float:  # the first crossing along u, |u|_inf = 1
            un = u / max(np.max(np.abs(u)), 1e-12)
            return first_crossing(lft, un, 1.2 * top)

        res = minimize(first, best_u, method="Nelder-Mead", options={"maxfev": 80})
        if res.fun < best_t:
            best_t, best_u = float(res.fun), res.x / np.max(np.abs(res.x))
    return best_t, best_u


def brute_force(
    lft: LoopLFT, t_max: float, *, edge_points: int = 19, scan: int = 400
) -> tuple[float, FloatArray | None]:
    """The independent check of :func:`destabilise`: every vertex of the box and
    ``edge_points`` points along every edge, each scanned finely (``scan`` points).

    Parameters
    ----------
    lft : LoopLFT
        The loop.
    t_max : float
        The largest scaling scanned (dimensionless).
    edge_points : int
        Interior points per edge.
    scan : int
        Points of each direction's scan.

    Returns
    -------
    tuple
        ``(t, u)``: the smallest crossing found and its direction (``(inf, None)`` if none).
    """
    k = len(lft.params)
    dirs = [np.array(v, dtype=float) for v in itertools.product((-1.0, 1.0), repeat=k)]
    inner = np.linspace(-1, 1, edge_points + 2)[1:-1]
    for i in range(k):
        for v in itertools.product((-1.0, 1.0), repeat=k - 1):
            dirs += [np.insert(np.array(v), i, x) for x in inner]
    best_t, best_u = float("inf"), None
    for u in dirs:
        t = first_crossing(lft, u, min(t_max, best_t), scan)
        if t < best_t:
            best_t, best_u = t, u
    return best_t, best_u

"""A rational cover of a delay's change: ``|exp(-j w dtau) - 1| <= |W(j w)|``, proved.

A delay ``tau = tau0 + dtau`` is not rational; the loop keeps its nominal delay's own
(Pade) representation and the change ``exp(-s dtau) - 1`` enters as a complex dynamic
uncertainty ``W(s) delta(s)``, ``|delta(j w)| <= 1``, whenever ``W`` covers it at every
frequency. With ``x = w rho`` and ``f(x) = 2 sin(min(x, pi) / 2)`` (the largest
``|exp(-j w dtau) - 1|`` over ``|dtau| <= rho``), the cover used here is::

    W_rho(s) = k s' (1 + a s') / (1 + b s' + c s'^2),   s' = rho s,
    k = 1.003, a = 0.3722, b = 0.7142, c = 0.1861,

fitted to ``f`` (its ratio to ``f`` lies in [1.003, 1.04]: at most 4 % too large; the
first-order ``2.1 rho s / (rho s + 1)`` of the textbooks is 2.1 times too large at low
frequency and, at 0.999 of ``f`` near ``x = 3``, not quite a cover). :func:`cover_check`
proves ``|W_rho(j w)| >= f(w rho)`` at every frequency by two polynomial inequalities in
``y = x^2`` (no grid): on ``x <= pi``, ``f^2 = 2 - 2 cos x <= x^2 - x^4/12 + x^6/360 - x^8/20160 +
x^10/1814400`` (the cosine's Taylor polynomial ending in a negative term is below it), and on ``x >= pi``,
``f = 2``; each polynomial is checked by its real roots in the interval.

**Scaling.** ``f`` is concave and 0 at 0, so ``f(k x) <= (k / kappa) f(kappa x)`` for
``k >= kappa``: the weight ``W_(kappa r) / kappa`` with ``|delta| <= k`` covers every
delay change ``|dtau| <= k r`` for every box scaling ``k >= kappa`` (``r`` the larger side
of the range). A margin computed with it is valid when it is at least ``kappa``; the
margin is that of the covering set, which holds more than delays (conservative).
The cover is tightest at ``k = kappa``, so the margin is refitted (:func:`next_cover`): a
margin ``k* >= kappa`` is valid and the cover is rebuilt at ``kappa = 0.98 k*`` (kept if its
margin is larger); a margin below ``kappa`` is not, and the cover is rebuilt at ``0.9 k*``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["COVER", "cover_check", "cover_weight", "delay_gap", "next_cover"]

#: ``(k, a, b, c)`` of the cover (module docstring).
COVER = (1.003, 0.3722, 0.7142, 0.1861)


def cover_weight(rho_s: float, kappa: float = 1.0) -> tuple[list[float], list[float]]:
    """Numerator and denominator (descending powers of ``s``) of ``W_(kappa rho) / kappa``.

    Parameters
    ----------
    rho_s : float
        The largest delay change covered at ``|delta| <= 1``, s.
    kappa : float
        The smallest box scaling the cover must hold at (dimensionless).

    Returns
    -------
    tuple of list of float
        ``(num, den)`` of the weight (dimensionless).

    Examples
    --------
    >>> num, den = cover_weight(0.01)
    >>> [round(v, 12) for v in num], [round(v, 12) for v in den]
    ([3.733166e-05, 0.01003, 0.0], [1.861e-05, 0.007142, 1.0])
    """
    k, a, b, c = COVER
    t = rho_s * kappa
    return [k * a * t * t / kappa, k * t / kappa, 0.0], [c * t * t, b * t, 1.0]


def delay_gap(x: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """``f(x) = 2 sin(min(|x|, pi) / 2)``: the largest ``|exp(-j y) - 1|`` over ``|y| <= |x|``."""
    return np.asarray(2 * np.sin(np.minimum(np.abs(x), np.pi) / 2), dtype=float)


def _w2(y: NDArray[np.float64]) -> NDArray[np.float64]:
    k, a, b, c = COVER
    return np.asarray(k * k * y * (1 + a * a * y) / ((1 - c * y) ** 2 + b * b * y))


def cover_check() -> float:
    """The smallest margin of ``|W_1(j x)|^2 (Q) >= f(x)^2 (Q)`` found by the proof, positive
    when the cover holds at every ``x >= 0`` (module docstring); ``-inf`` when it fails.

    Examples
    --------
    >>> cover_check() > 0
    True
    """
    k, a, b, c = COVER
    P = np.polynomial.Polynomial
    q = P([1.0, b * b - 2 * c, c * c])  # (1 - c y)^2 + b^2 y
    # x <= pi: k^2 (1 + a^2 y) - (1 - y/12 + y^2/360 - y^3/20160 + y^4/1814400) q(y) >= 0
    low = P([k * k, k * k * a * a]) - P([1.0, -1 / 12, 1 / 360, -1 / 20160, 1 / 1814400]) * q
    # x >= pi: k^2 y (1 + a^2 y) - 4 q(y) >= 0 on [pi^2, inf)
    high = P([0.0, k * k, k * k * a * a]) - 4 * q
    worst = np.inf
    for poly, lo, hi in ((low, 0.0, np.pi**2), (high, np.pi**2, np.inf)):
        rts = poly.roots()
        real = rts[np.abs(rts.imag) <= 1e-9 * np.maximum(1, np.abs(rts.real))].real
        if np.any((real >= lo) & (real <= hi)):
            return -np.inf
        if hi == np.inf and poly.coef[-1] <= 0:
            return -np.inf
        # no root inside: the sign at one point is the sign everywhere; the smallest value
        # at the interval's ends and its critical points is the margin
        crit = poly.deriv().roots()
        crit = crit[np.abs(crit.imag) <= 1e-12].real
        pts = [lo, *(t for t in crit if lo <= t <= hi)] + ([hi] if np.isfinite(hi) else [])
        worst = min(worst, float(np.min(poly(np.array(pts)))))
    return worst if worst > 0 else -np.inf


def next_cover(lower: float, kappa: float, refits: int, *, most: int = 3) -> float | None:
    """The ``kappa`` to rebuild the cover at after a margin ``lower`` (None: keep it).

    Parameters
    ----------
    lower : float
        The lower bound of the margin found with the cover at ``kappa`` (dimensionless).
    kappa : float
        The smallest box scaling that cover holds at (dimensionless).
    refits : int
        Rebuilds so far; at most ``most``.
    most : int
        The largest number of rebuilds.

    Examples
    --------
    >>> next_cover(2.0, 1.0, 0), next_cover(0.5, 1.0, 0), next_cover(1.01, 1.0, 0)
    (1.96, 0.45, None)
    """
    if refits >= most or not np.isfinite(lower) or lower <= 0:
        return None
    if lower < kappa:
        return 0.9 * lower if lower > 1e-3 else None
    return 0.98 * lower if lower > 1.02 * kappa else None

"""Roots of analytic functions: bracketed real roots, complex Newton, argument-principle counts.

These are the tools behind every pole, zero and closed-loop root of the exact
(transcendental) transfer functions: roots on a line are bracketed and
refined; complex roots are polished by Newton's method with step damping; and
the number of zeros inside a rectangle is counted by the argument principle, so
that a root set can be *certified* complete.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from flexdyn.exceptions import ConvergenceError, InputError

__all__ = [
    "ContinuationResult",
    "Rectangle",
    "argument_count",
    "bracket_roots",
    "continue_roots",
    "newton",
    "numerical_derivative",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
ComplexFunction = Callable[[ComplexArray], ComplexArray]


def bracket_roots(
    g: Callable[[FloatArray], FloatArray], grid: ArrayLike, *, xtol: float = 1e-14
) -> FloatArray:
    """Every sign change of a real function on a grid, refined by Brent's method.

    Parameters
    ----------
    g : callable
        Vectorised real function ``g(x)``, free of poles on the grid's span.
    grid : array_like, shape (n,)
        Increasing abscissae; each interval must contain at most one root
        (certify the count with :func:`argument_count` when that is not known).
    xtol : float
        Absolute tolerance relative to the interval width.

    Returns
    -------
    ndarray, shape (n_roots,)
        The roots, ascending; exact zeros on the grid are returned as they are.

    Examples
    --------
    >>> bracket_roots(np.sin, np.linspace(0.5, 10, 40)).round(12).tolist()
    [3.14159265359, 6.283185307180, 9.424777960769]
    """
    x = np.asarray(grid, dtype=float)
    v = np.asarray(g(x), dtype=float)
    roots = list(x[v == 0])
    s = np.sign(v)
    for i in np.flatnonzero(s[:-1] * s[1:] < 0):  # one Brent solve per bracket
        roots.append(
            brentq(
                lambda t: float(g(np.array([t]))[0]),
                x[i],
                x[i + 1],
                xtol=xtol * max(1.0, abs(x[i])),
                rtol=4 * np.finfo(float).eps,
                maxiter=200,
            )
        )
    return np.sort(np.asarray(roots, dtype=float))


def numerical_derivative(
    f: ComplexFunction, z: ComplexArray, h: ComplexArray | float
) -> ComplexArray:
    """Complex derivative by the 4-point central stencil on a cross (exact to O(h^4))."""
    z = np.asarray(z, dtype=complex)
    h = np.asarray(h)
    d1 = (f(z + h) - f(z - h)) / (2 * h)
    d2 = (f(z + 1j * h) - f(z - 1j * h)) / (2j * h)
    return np.asarray(0.5 * (d1 + d2))


def newton(
    f: ComplexFunction,
    z0: ArrayLike,
    *,
    df: ComplexFunction | None = None,
    tol: float = 1e-13,
    max_iter: int = 60,
    max_step: float | ArrayLike = np.inf,
    h: float | ArrayLike = 1e-4,
) -> ComplexArray:
    """Complex Newton iteration with step damping, vectorised over starting points.

    Parameters
    ----------
    f : callable
        Analytic function, vectorised over complex arrays.
    z0 : array_like of complex
        Starting points (one root sought from each).
    df : callable, optional
        Its derivative; default a 4-point complex-step stencil of width ``h``.
    tol : float
        Converged when the step is below ``tol * max(1, |z|)``.
    max_iter : int
    max_step : float or array_like
        Largest step allowed from each start (keeps a root on its branch);
        a longer Newton step is shortened, and halved while ``|f|`` grows.
    h : float or array_like
        Stencil width of the default derivative.

    Returns
    -------
    ndarray of complex, same shape as ``z0``

    Raises
    ------
    ConvergenceError
        If some start did not converge; the message gives how many and where.
    """
    z = np.array(z0, dtype=complex, ndmin=1)
    cap = np.broadcast_to(np.asarray(max_step, dtype=float), z.shape)
    hh = np.broadcast_to(np.asarray(h, dtype=float), z.shape)
    deriv = df if df is not None else (lambda w: numerical_derivative(f, w, hh[: w.size]))
    fz = f(z)
    done = np.zeros(z.shape, dtype=bool)
    for _ in range(max_iter):
        act = ~done
        if not np.any(act):
            break
        za, fa = z[act], fz[act]
        d = deriv(za) if df is not None else numerical_derivative(f, za, hh[act])
        step = -fa / d
        mag = np.abs(step)
        big = mag > cap[act]
        shrink = np.ones(mag.shape)
        np.divide(cap[act], mag, out=shrink, where=big)
        step = step * shrink
        znew = za + step
        fnew = f(znew)
        for _ in range(20):  # damping: halve the step while |f| grows by much
            worse = np.abs(fnew) > 2 * np.abs(fa) + 1e-300
            if not np.any(worse):
                break
            step = np.where(worse, 0.5 * step, step)
            znew = za + step
            fnew = np.where(worse, f(znew), fnew)
        z[act], fz[act] = znew, fnew
        conv = np.abs(step) <= tol * np.maximum(1.0, np.abs(znew))
        done[np.flatnonzero(act)[conv]] = True
    if not np.all(done):
        bad = z[~done]
        raise ConvergenceError(
            f"complex Newton did not converge from {bad.size} of {z.size} starts "
            f"(last iterates near {bad[:3].round(6).tolist()}); give better starts or a smaller step"
        )
    return z


@dataclass(frozen=True)
class Rectangle:
    """An axis-aligned rectangle in the complex plane.

    Attributes
    ----------
    re_min, re_max, im_min, im_max : float
    """

    re_min: float
    re_max: float
    im_min: float
    im_max: float

    def __post_init__(self) -> None:
        if not (self.re_min < self.re_max and self.im_min < self.im_max):
            raise InputError(f"empty rectangle {self}")

    def contains(self, z: ArrayLike) -> NDArray[np.bool_]:
        """Which points lie strictly inside."""
        w = np.asarray(z, dtype=complex)
        return np.asarray(
            (w.real > self.re_min)
            & (w.real < self.re_max)
            & (w.imag > self.im_min)
            & (w.imag < self.im_max)
        )


def argument_count(
    f: ComplexFunction, rect: Rectangle, *, max_points: int = 200_000, n_start: int = 64
) -> int:
    """Number of zeros of an analytic ``f`` inside a rectangle (argument principle).

    The boundary is walked counter-clockwise and sampled adaptively until the
    phase of ``f`` changes by less than ``pi/4`` between neighbouring samples
    (and ``|f|`` by less than a factor 4), so the winding number is exact.

    Parameters
    ----------
    f : callable
        Vectorised analytic function, with no zero on the boundary.
    rect : Rectangle
    max_points : int
        Sampling budget; exceeding it (a zero on or very near the boundary) raises.
    n_start : int
        Initial samples per side.

    Returns
    -------
    int

    Raises
    ------
    ConvergenceError
        If the boundary passes through (or too near) a zero.

    Examples
    --------
    ``sinh`` has zeros at ``j n pi``: seven of them between ``-10.5j`` and ``10.5j``.

    >>> argument_count(np.sinh, Rectangle(-1, 1, -10.5, 10.5))
    7
    """
    corners = [
        complex(rect.re_min, rect.im_min),
        complex(rect.re_max, rect.im_min),
        complex(rect.re_max, rect.im_max),
        complex(rect.re_min, rect.im_max),
    ]
    total = 0.0
    used = 0
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        t = np.linspace(0.0, 1.0, n_start + 1)
        while True:
            z = np.asarray(a + (b - a) * t, dtype=np.complex128)
            v = f(z)
            if np.any(~np.isfinite(v)) or np.any(v == 0):
                raise ConvergenceError(
                    f"the function is zero or not finite on the boundary of {rect}"
                )
            ratio = v[1:] / v[:-1]
            dphi = np.angle(ratio)
            bad = (np.abs(dphi) > np.pi / 4) | (np.abs(np.log(np.abs(ratio))) > np.log(4.0))
            if not np.any(bad):
                break
            mids = 0.5 * (t[:-1] + t[1:])[bad]
            t = np.sort(np.concatenate([t, mids]))
            used += mids.size
            if used > max_points:
                raise ConvergenceError(
                    f"argument-principle count on {rect} did not resolve the phase within "
                    f"{max_points} samples (a zero on or very near the boundary?)"
                )
        total += float(np.sum(dphi))
    n = total / (2 * np.pi)
    if abs(n - round(n)) > 0.05:  # pragma: no cover - guarded by the sampling rule
        raise ConvergenceError(f"winding number {n:.3f} on {rect} is not an integer")
    return round(n)


def _at(
    f: Callable[[ComplexArray, float], ComplexArray], p: float, z: ComplexArray
) -> ComplexArray:
    return f(z, p)


@dataclass(frozen=True, eq=False)
class ContinuationResult:
    """Roots followed along a parameter.

    Attributes
    ----------
    params : ndarray, shape (n_params,)
    roots : ndarray of complex, shape (n_params, n_roots)
        Column ``k`` continues root ``k``.
    substeps : int
        Parameter steps actually taken (halvings included).
    branch_points : tuple of float
        Parameters at which two roots met (continued through, by symmetry).
    """

    params: FloatArray
    roots: ComplexArray
    substeps: int
    branch_points: tuple[float, ...]


def continue_roots(
    f: Callable[[ComplexArray, float], ComplexArray],
    z0: ArrayLike,
    params: ArrayLike,
    *,
    scale: float,
    tol: float = 1e-12,
    max_halvings: int = 40,
    check_back: bool = True,
) -> ContinuationResult:
    """Follow roots of ``f(z, p)`` as ``p`` runs through ``params`` (starting at the roots ``z0``).

    Each step predicts by the secant of the last two steps, corrects by damped
    Newton (a step never longer than a third of the distance to the nearest
    other root), and is accepted only if (i) every root converged, (ii) the
    correction stayed within a third of that distance, and (iii) Newton run
    back from the new roots at the old parameter returns the old roots (no
    jump between branches). Otherwise the step is halved. Two roots that meet
    (a branch point) are continued through with symmetric starts.

    Parameters
    ----------
    f : callable
        ``f(z, p)``, vectorised over ``z``.
    z0 : array_like of complex, shape (n_roots,)
        Roots at ``params[0]``.
    params : array_like, shape (n_params,)
        Monotonic parameter values.
    scale : float
        Typical root spacing (sets Newton's stencil and the branch-point test).
    tol, max_halvings, check_back
        Newton tolerance, step halvings allowed per output step, backward check.

    Returns
    -------
    ContinuationResult

    Raises
    ------
    ConvergenceError
        If a step cannot be completed within ``max_halvings`` halvings.
    """
    p_out = np.asarray(params, dtype=float)
    z = np.array(z0, dtype=complex, ndmin=1)
    out = np.empty((p_out.size, z.size), dtype=complex)
    out[0] = z
    h = 1e-6 * scale
    prev_z, prev_p = None, None
    p = float(p_out[0])
    substeps = 0
    branches: list[float] = []

    def sep_of(w: ComplexArray) -> FloatArray:
        if w.size == 1:
            return np.full(1, scale)
        d = np.abs(w[:, None] - w[None, :]) + np.diag(np.full(w.size, np.inf))
        return np.minimum(d.min(axis=1), scale)

    for k in range(1, p_out.size):
        target = float(p_out[k])
        while p != target:
            step = target - p
            for _ in range(max_halvings):
                p_new = p + step
                if prev_z is not None and prev_p is not None and prev_p != p:
                    pred = z + (z - prev_z) * (step / (p - prev_p))
                else:
                    pred = z.copy()
                sep = sep_of(z)
                try:
                    z_new = newton(
                        functools.partial(_at, f, p_new), pred, tol=tol, max_step=sep / 3, h=h
                    )
                    ok = bool(np.all(np.abs(z_new - pred) <= sep / 3 + 1e-12 * scale))
                    if ok and check_back:
                        back = newton(
                            functools.partial(_at, f, p), z_new, tol=tol, max_step=sep / 3, h=h
                        )
                        ok = bool(np.all(np.abs(back - z) <= 1e-6 * sep + 1e-9 * scale))
                except ConvergenceError:
                    ok = False
                if ok:
                    break
                if float(np.min(sep)) < 1e-5 * scale:  # a branch point: continue through it
                    i = int(np.argmin(sep))
                    kick = 2e-3 * scale
                    starts = pred.copy()
                    j = int(
                        np.argmin(np.abs(z - z[i]) + np.where(np.arange(z.size) == i, np.inf, 0))
                    )
                    mid = 0.5 * (z[i] + z[j])
                    starts[i], starts[j] = mid + kick, mid - kick
                    try:
                        z_new = newton(functools.partial(_at, f, p_new), starts, tol=tol, h=h)
                        branches.append(p_new)
                        ok = True
                        break
                    except ConvergenceError:
                        pass
                step *= 0.5
            else:
                raise ConvergenceError(
                    f"root continuation stalled at parameter {p:.6g} (target {target:.6g}): "
                    f"roots near {z.round(6).tolist()[:4]}"
                )
            prev_z, prev_p = z, p
            z, p = z_new, p_new
            substeps += 1
        out[k] = z
    return ContinuationResult(
        params=p_out, roots=out, substeps=substeps, branch_points=tuple(branches)
    )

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

from flexdyn.exceptions import ContourError, ConvergenceError, InputError

__all__ = [
    "ContinuationResult",
    "HalfPlaneCount",
    "Rectangle",
    "Winding",
    "argument_count",
    "bracket_roots",
    "continue_roots",
    "half_plane_count",
    "newton",
    "numerical_derivative",
    "roots_in_disc",
    "winding",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.intp]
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


@dataclass(frozen=True)
class Winding:
    """A certified argument-principle count on a rectangle.

    Attributes
    ----------
    count : int
        Zeros of ``f`` strictly inside (with multiplicity).
    quadrature : float
        The same number from an independent estimate, Simpson's rule on ``f'/f``
        over every accepted boundary interval; the count is reported only when it
        rounds to ``count`` with ``|quadrature - count| <= margin``.
    margin : float
        The tolerance that ``quadrature`` met (0.1 turn).
    points : int
        Boundary samples used.
    """

    count: int
    quadrature: float
    margin: float
    points: int


def _edge_winding(
    f: ComplexFunction,
    df: ComplexFunction,
    a: complex,
    b: complex,
    n_start: int,
    budget: int,
) -> tuple[float, complex, int]:
    """Phase change and Simpson estimate of ``int f'/f dz`` along ``[a, b]``, adaptively.

    An interval is accepted when (i) it is shorter than the local distance to the
    nearest zero as ``f'/f`` sees it (``|dz| max |f'/f| <= 1`` at both ends and the
    midpoint, so the phase moves by less than one radian, well below pi) and (ii)
    Simpson's rule on ``f'/f`` agrees with ``log(f(b)/f(a))`` to 0.05 (a hidden
    turn of 2 pi would show as a disagreement of 2 pi). Otherwise it is halved.
    """
    length = abs(b - a)

    def ev(t: FloatArray) -> tuple[ComplexArray, ComplexArray]:
        z = np.asarray(a + (b - a) * t, dtype=np.complex128)
        v = np.asarray(f(z), dtype=np.complex128)
        d = np.asarray(df(z), dtype=np.complex128)
        bad = ~np.isfinite(v) | ~np.isfinite(d) | (v == 0)
        if np.any(bad):
            zb = complex(z[np.flatnonzero(bad)[0]])
            raise ContourError(
                f"the function is zero or not finite on the contour at {zb:.6g}", z=zb
            )
        return v, np.asarray(d / v, dtype=np.complex128)

    t = np.linspace(0.0, 1.0, n_start + 1)
    fv, gv = ev(t)
    ta, tb, fa, fb, ga, gb = t[:-1], t[1:], fv[:-1], fv[1:], gv[:-1], gv[1:]
    phase = 0.0
    quad = 0j
    used = t.size
    tiny = 64 * np.finfo(float).eps * max(1.0, abs(a), abs(b)) / max(length, 1e-300)
    while ta.size:
        tm = 0.5 * (ta + tb)
        fm, gm = ev(tm)
        used += tm.size
        dz = (b - a) * (tb - ta)
        simpson = dz / 6 * (ga + 4 * gm + gb)
        logd = np.log(fb / fa)
        steep = np.abs(dz) * np.maximum(np.maximum(np.abs(ga), np.abs(gb)), np.abs(gm))
        ok = (steep <= 1.0) & (np.abs(simpson - logd) <= 0.05)
        phase += float(np.sum(logd.imag[ok]))
        quad += complex(np.sum(simpson[ok]))
        split = ~ok
        if not np.any(split):
            break
        if np.any((tb - ta)[split] <= tiny) or used > budget:
            k = np.flatnonzero(split)[0]
            zb = complex(a + (b - a) * tm[k])
            why = "sampling budget exhausted" if used > budget else "interval at round-off"
            raise ContourError(
                f"a zero lies on or within round-off of the contour near {zb:.6g} ({why})", z=zb
            )
        ta, tm_, tb = ta[split], tm[split], tb[split]
        fa, fm_, fb = fa[split], fm[split], fb[split]
        ga, gm_, gb = ga[split], gm[split], gb[split]
        ta, tb = np.concatenate([ta, tm_]), np.concatenate([tm_, tb])
        fa, fb = np.concatenate([fa, fm_]), np.concatenate([fm_, fb])
        ga, gb = np.concatenate([ga, gm_]), np.concatenate([gm_, gb])
    return phase, quad, used


def winding(
    f: ComplexFunction,
    rect: Rectangle,
    *,
    df: ComplexFunction | None = None,
    h: float | None = None,
    max_points: int = 400_000,
    n_start: int = 32,
) -> Winding:
    """Certified number of zeros of an analytic ``f`` inside a rectangle.

    Each side is walked counter-clockwise and bisected until every interval is
    shorter than the distance to the nearest zero as ``f'/f`` sees it, and a
    Simpson estimate of ``int f'/f dz`` over it agrees with the phase change of
    ``f`` (see :func:`_edge_winding`). The count is the phase sum over ``2 pi``;
    it is reported only when the independent Simpson sum rounds to the same
    integer within 0.1 turn.

    Parameters
    ----------
    f : callable
        Vectorised analytic function, with no zero on the boundary.
    rect : Rectangle
    df : callable, optional
        Its derivative; default a 4-point complex stencil of width ``h``.
    h : float, optional
        Stencil width, default ``1e-6`` of the rectangle's longer side.
    max_points : int
        Sampling budget for the whole boundary.
    n_start : int
        Initial samples per side.

    Returns
    -------
    Winding

    Raises
    ------
    ContourError
        If a zero lies on the boundary or too near it to be resolved (its
        ``z`` says where: move the contour).
    ConvergenceError
        If the two estimates disagree (the region could not be certified).

    Examples
    --------
    ``sinh`` has zeros at ``j n pi``: seven of them between ``-10.5j`` and ``10.5j``.

    >>> winding(np.sinh, Rectangle(-1, 1, -10.5, 10.5)).count
    7

    Two zeros ``1e-9`` outside an edge, closer together than the first samples,
    are resolved and not counted:

    >>> g = lambda z: (z - (1.1 + 3.3j)) * (z - (1.1 + 3.3000001j))
    >>> winding(g, Rectangle(-1, 1.1 - 1e-9, 0, 10)).count
    0
    """
    corners = [
        complex(rect.re_min, rect.im_min),
        complex(rect.re_max, rect.im_min),
        complex(rect.re_max, rect.im_max),
        complex(rect.re_min, rect.im_max),
    ]
    step = h if h is not None else 1e-6 * max(rect.re_max - rect.re_min, rect.im_max - rect.im_min)
    deriv = df if df is not None else (lambda z: numerical_derivative(f, z, step))
    phase, quad, used = 0.0, 0j, 0
    for k in range(4):
        p, q, u = _edge_winding(
            f, deriv, corners[k], corners[(k + 1) % 4], n_start, max_points - used
        )
        phase, quad, used = phase + p, quad + q, used + u
    n = phase / (2 * np.pi)
    nq = quad.imag / (2 * np.pi)
    count = round(n)
    margin = 0.1
    if abs(n - count) > 1e-6 or abs(nq - count) > margin:
        raise ConvergenceError(
            f"argument principle on {rect}: phase count {n:.4f} and quadrature {nq:.4f} "
            f"do not agree on an integer (within {margin}); the region could not be certified"
        )
    return Winding(count=count, quadrature=float(nq), margin=margin, points=used)


def argument_count(
    f: ComplexFunction,
    rect: Rectangle,
    *,
    df: ComplexFunction | None = None,
    h: float | None = None,
    max_points: int = 400_000,
    n_start: int = 32,
) -> int:
    """Number of zeros of an analytic ``f`` inside a rectangle: ``winding(...).count``.

    See :func:`winding` for the parameters and the certification rule.

    Examples
    --------
    >>> argument_count(np.sinh, Rectangle(-1, 1, -10.5, 10.5))
    7
    """
    return winding(f, rect, df=df, h=h, max_points=max_points, n_start=n_start).count


@dataclass(frozen=True)
class HalfPlaneCount:
    """Roots of a real-symmetric ``f`` (``f(conj z) = conj f(z)``) near and right of the axis.

    Attributes
    ----------
    upper : int
        Roots with ``Re z > band`` and ``Im z > band`` (each has its conjugate).
    real : int
        Roots in ``band < Re z``, ``|Im z| < band``: divergence (real) roots.
    on_axis : int
        Roots in ``|Re z| <= band``, ``band < Im z`` (upper half): neutral, counted
        apart and never as unstable.
    band : float
        Half-width of the strip around the imaginary axis that counts as "on the axis".
    re_max, im_max : float
        The region actually certified (edges moved off roots, if any).
    points : int
        Boundary samples used by the three contours.
    """

    upper: int
    real: int
    on_axis: int
    band: float
    re_max: float
    im_max: float
    points: int

    @property
    def total(self) -> int:
        """Roots with ``Re z > band``: ``2 upper + real``."""
        return 2 * self.upper + self.real


def half_plane_count(
    f: ComplexFunction,
    *,
    re_max: float,
    im_max: float,
    band: float,
    h: float | None = None,
    max_points: int = 400_000,
    retries: int = 4,
) -> HalfPlaneCount:
    """Certified counts of the unstable, divergent and neutral roots of a real-symmetric ``f``.

    Three rectangles are counted by :func:`winding`: ``(band, re_max) x (band, im_max)``
    (upper right), ``(band, re_max) x (-band, band)`` (the positive real axis) and
    ``(-band, band) x (band, im_max)`` (the strip around the imaginary axis, whose
    roots are reported as *on the axis*, never as inside). The box ``|z| < band`` at
    the origin is left out (a trivial zero there is not a mode). When a root lies on
    one of the contours (:class:`ContourError`), the band is widened threefold and the
    outer edges moved out by 0.1 %, up to ``retries`` times.

    Parameters
    ----------
    f : callable
        Vectorised analytic function, real on the real axis.
    re_max, im_max : float
        Extent of the region, same unit as ``z``.
    band : float
        Half-width of the strip that counts as the imaginary axis.
    h : float, optional
        Derivative stencil width (default ``1e-6 im_max``).
    max_points, retries

    Returns
    -------
    HalfPlaneCount

    Raises
    ------
    ConvergenceError
        If the region cannot be certified (a root on every contour tried, or the
        two estimates of a count disagree).

    Examples
    --------
    ``cosh`` has its zeros on the axis; ``z - 1`` adds a divergent one.

    >>> c = half_plane_count(lambda z: np.cosh(z) * (z - 1), re_max=2, im_max=10, band=1e-9)
    >>> (c.upper, c.real, c.on_axis)
    (0, 1, 3)
    """
    if not (re_max > band > 0 and im_max > band):
        raise InputError(
            f"need re_max > band > 0 and im_max > band (got {re_max}, {im_max}, {band})"
        )
    step = h if h is not None else 1e-6 * max(re_max, im_max)
    last: ContourError | None = None
    for _ in range(retries + 1):
        try:
            kw = {"h": step, "max_points": max_points}
            up = winding(f, Rectangle(band, re_max, band, im_max), **kw)  # type: ignore[arg-type]
            re = winding(f, Rectangle(band, re_max, -band, band), **kw)  # type: ignore[arg-type]
            ax = winding(f, Rectangle(-band, band, band, im_max), **kw)  # type: ignore[arg-type]
            return HalfPlaneCount(
                upper=up.count,
                real=re.count,
                on_axis=ax.count,
                band=band,
                re_max=re_max,
                im_max=im_max,
                points=up.points + re.points + ax.points,
            )
        except ContourError as exc:
            last = exc
            band, re_max, im_max = 3 * band, 1.001 * re_max, 1.001 * im_max
    raise ConvergenceError(
        f"the region could not be certified: a root lies on every contour tried ({last})"
    )


def roots_in_disc(
    f: ComplexFunction,
    centre: complex,
    radius: float,
    *,
    h: float | None = None,
    n_points: int = 256,
    max_roots: int = 4,
) -> ComplexArray:
    """Every zero of an analytic ``f`` inside a circle, from contour moments (Delves-Lyness).

    The moments ``m_k = (1/2 pi j) oint (z - c)^k f'/f dz`` are computed by the
    trapezoidal rule (exponentially accurate on a circle); ``m_0`` is the count and
    must be an integer to 1e-3, the roots are those of the polynomial whose power
    sums are ``m_1 .. m_n`` (Newton's identities). Meant for a few close roots (a
    branch point), not for many.

    Parameters
    ----------
    f : callable
    centre : complex
    radius : float
    h : float, optional
        Derivative stencil width (default ``1e-3 radius``).
    n_points : int
        Trapezoid nodes on the circle.
    max_roots : int
        More roots than this inside is refused.

    Returns
    -------
    ndarray of complex, shape (count,)

    Raises
    ------
    ContourError
        If the count is not an integer (a root on or near the circle).
    ConvergenceError
        If more than ``max_roots`` roots lie inside.

    Examples
    --------
    >>> r = roots_in_disc(lambda z: (z - 0.1) * (z + 0.1j), 0.0, 1.0)
    >>> np.sort_complex(r).round(9).tolist()
    [-0.1j, (0.1+0j)]
    """
    theta = 2 * np.pi * np.arange(n_points) / n_points
    u = radius * np.exp(1j * theta)
    z = centre + u
    step = h if h is not None else 1e-3 * radius
    v = f(z)
    if np.any(~np.isfinite(v)) or np.any(v == 0):
        raise ContourError(
            f"a zero or a singularity lies on the circle |z - {centre:.6g}| = {radius:.3g}",
            z=centre + radius,
        )
    g = numerical_derivative(f, z, step) / v
    m0 = complex(np.mean(g * u))
    n = round(m0.real)
    if abs(m0 - n) > 1e-3:
        raise ContourError(
            f"the root count {m0:.4f} in |z - {centre:.6g}| < {radius:.3g} is not an integer",
            z=centre + radius,
        )
    if n > max_roots:
        raise ConvergenceError(f"{n} roots in a disc meant for at most {max_roots}")
    if n == 0:
        return np.zeros(0, dtype=complex)
    w = u / radius  # moments in the unit-scaled variable keep the power sums O(1)
    p = [complex(np.mean(g * u * w**k)) for k in range(1, n + 1)]
    e = [1.0 + 0j]  # elementary symmetric functions by Newton's identities
    for k in range(1, n + 1):
        e.append(sum((-1) ** (i - 1) * e[k - i] * p[i - 1] for i in range(1, k + 1)) / k)
    coeffs = [(-1) ** k * e[k] for k in range(n + 1)]
    return np.asarray(centre + radius * np.roots(coeffs), dtype=complex)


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
        Parameters of the steps across which two roots met (a double root) and
        were re-seeded from the roots of a small disc.
    mates : ndarray of complex, shape (n_params, n_roots)
        With ``conjugate=True``: where root ``k`` met its own conjugate and both
        became real, the other (smaller) real root, followed from then on; nan
        elsewhere. The pair is an over-critical mode (or a divergent one).
    """

    params: FloatArray
    roots: ComplexArray
    substeps: int
    branch_points: tuple[float, ...]
    mates: ComplexArray | None = None


def _separation(z: ComplexArray, scale: float, conjugate: bool) -> tuple[FloatArray, IntArray]:
    """Distance of each root to its nearest partner, and that partner (``-1``: its own conjugate)."""
    n = z.size
    d = np.abs(z[:, None] - z[None, :]) + np.diag(np.full(n, np.inf))
    if conjugate:
        own = np.where(np.abs(z.imag) > 1e-12 * scale, 2 * np.abs(z.imag), np.inf)
        d = np.concatenate([d, own[:, None]], axis=1)
    j = np.argmin(d, axis=1) if n > 1 or conjugate else np.zeros(n, dtype=int)
    sep = d[np.arange(n), j] if d.shape[1] else np.full(n, np.inf)
    j = np.where(j == n, -1, j)
    return np.minimum(sep, scale), j


def _reseed_pair(
    g: ComplexFunction,
    z: ComplexArray,
    pred: ComplexArray,
    i: int,
    j: int,
    *,
    scale: float,
    h: float,
    conjugate: bool,
    tol: float,
) -> tuple[ComplexArray, complex | None] | None:
    """Both roots of a close pair at the new parameter from a certified disc, or ``None``.

    Returns the new roots and, when a root met its own conjugate and both are now
    real, the other real root (its *mate*).
    """
    zi = pred[i]
    zj = np.conj(zi) if j < 0 else pred[j]
    centre = 0.5 * (zi + zj)
    if j < 0:
        centre = complex(centre.real, 0.0)
    others = np.delete(pred, [i] if j < 0 else [i, j])
    if conjugate:
        others = np.concatenate([others, np.conj(others)])
    dist = float(np.min(np.abs(others - centre), initial=2 * scale))
    radius = min(0.45 * dist, 0.5 * scale)
    if radius <= 2 * abs(zi - centre):
        return None
    try:
        found = roots_in_disc(g, centre, radius)
    except ConvergenceError:
        return None
    if found.size != 2:
        return None
    if j < 0:  # a root meets its own conjugate on the real axis
        upper = found[found.imag > 1e-9 * scale]
        # two real roots: follow the larger (divergence when it is positive)
        larger = np.array([complex(float(np.max(found.real)), 0.0)])
        new = upper[:1] if upper.size else larger
        mate = None if upper.size else complex(float(np.min(found.real)), 0.0)
        idx = [i]
    else:
        a, b = found
        same = abs(a - zi) + abs(b - zj) <= abs(a - zj) + abs(b - zi)
        new = np.array([a, b] if same else [b, a])
        mate = None
        idx = [i, j]
    gap = float(np.min(np.abs(found[:, None] - found[None, :]) + np.diag([np.inf, np.inf])))
    try:  # polish: quadratic convergence once the pair is resolved
        if gap > 1e-6 * scale:
            new = newton(g, new, tol=tol, max_step=gap / 3, h=h)
            if mate is not None:
                mate = complex(newton(g, np.array([mate]), tol=tol, max_step=gap / 3, h=h)[0])
    except ConvergenceError:
        pass
    if j < 0 and not np.any(upper):  # real roots of a real function stay real
        new = new.real + 0j
        mate = None if mate is None else complex(mate.real, 0.0)
    out = pred.copy()
    out[idx] = new
    return out, mate


def continue_roots(
    f: Callable[[ComplexArray, float], ComplexArray],
    z0: ArrayLike,
    params: ArrayLike,
    *,
    scale: float,
    tol: float = 1e-12,
    max_halvings: int = 40,
    check_back: bool = True,
    conjugate: bool = False,
) -> ContinuationResult:
    """Follow roots of ``f(z, p)`` as ``p`` runs through ``params`` (starting at the roots ``z0``).

    Each step predicts by the secant of the last two steps, corrects by damped
    Newton (a step never longer than a third of the distance to the nearest
    other root), and is accepted only if (i) every root converged, (ii) the
    correction stayed within a third of that distance, and (iii) Newton run
    back from the new roots at the old parameter returns the old roots (no
    jump between branches). Where two roots are close (a branch point: a
    double root, where ``dz/dp`` is infinite), both are re-seeded at the new
    parameter from :func:`roots_in_disc` on a disc that holds that pair and no
    other root (certified by its count of two), and keep their labels by
    nearness to the prediction. Otherwise the step is halved.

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
    conjugate : bool
        ``f`` is real on the real axis and the roots are the upper-half-plane
        representatives of conjugate pairs: a root that meets its own conjugate on
        the real axis (critical damping, divergence) is followed onto the real axis,
        taking the larger of the two real roots (the one that destabilises).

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
    mates = np.full(z.size, np.nan + 0j)
    mates_out = np.full((p_out.size, z.size), np.nan + 0j)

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
                sep, partner = _separation(z, scale, conjugate)
                g = functools.partial(_at, f, p_new)
                try:
                    z_new = newton(g, pred, tol=tol, max_step=sep / 3, h=h)
                    ok = bool(np.all(np.abs(z_new - pred) <= sep / 3 + 1e-12 * scale))
                    if ok and check_back:
                        back = newton(
                            functools.partial(_at, f, p), z_new, tol=tol, max_step=sep / 3, h=h
                        )
                        ok = bool(np.all(np.abs(back - z) <= 1e-6 * sep + 1e-9 * scale))
                except ConvergenceError:
                    ok = False
                if ok:
                    new_mates = _follow_mates(g, mates, z_new, tol=tol, h=h)
                    if new_mates is not None:
                        break
                    ok = False
                i = int(np.argmin(sep))
                if sep[i] < 0.3 * scale:  # a close pair: re-seed it from a certified disc
                    reseed = _reseed_pair(
                        g,
                        z,
                        pred,
                        i,
                        int(partner[i]),
                        scale=scale,
                        h=h,
                        conjugate=conjugate,
                        tol=tol,
                    )
                    if reseed is not None:
                        seeded, mate = reseed
                        rest = np.ones(z.size, dtype=bool)
                        rest[[i] if partner[i] < 0 else [i, int(partner[i])]] = False
                        try:
                            if np.any(rest):
                                seeded[rest] = newton(
                                    g, pred[rest], tol=tol, max_step=sep[rest] / 3, h=h
                                )
                            z_new, ok = seeded, True
                            new_mates = _follow_mates(g, mates, z_new, tol=tol, h=h)
                            if new_mates is not None:
                                if mate is not None:
                                    new_mates[i] = mate
                                branches.append(p_new)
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
            z, p, mates = z_new, p_new, new_mates
            substeps += 1
        out[k] = z
        mates_out[k] = mates
    return ContinuationResult(
        params=p_out,
        roots=out,
        substeps=substeps,
        branch_points=tuple(sorted(set(branches))),
        mates=mates_out,
    )


def _follow_mates(
    g: ComplexFunction, mates: ComplexArray, z: ComplexArray, *, tol: float, h: float
) -> ComplexArray | None:
    """The mates (second real roots) polished at the new parameter; ``None`` if one is lost."""
    have = np.isfinite(mates)
    out = mates.copy()
    if not np.any(have):
        return out
    cap = np.abs(mates[have] - z[have]) / 3
    try:
        new = newton(g, mates[have], tol=tol, max_step=cap, h=h)
    except ConvergenceError:
        return None
    if np.any(np.abs(new - mates[have]) > cap + 1e-12):
        return None
    out[have] = new.real + 0j
    return out

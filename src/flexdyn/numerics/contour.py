"""Counting and locating roots in a region of the complex plane, with certificates.

* :func:`winding` / :func:`argument_count` -- zeros inside a rectangle by the
  argument principle, refined until each boundary interval is provably resolved;
* :func:`half_plane_count` -- unstable, divergent and on-the-axis roots of a real
  function, counted apart;
* :func:`roots_in_disc` -- the few roots inside a small circle from its contour
  moments (used at branch points).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.exceptions import ContourError, ConvergenceError, InputError
from flexdyn.numerics.real_axis import real_root_count
from flexdyn.numerics.roots import numerical_derivative

__all__ = [
    "HalfPlaneCount",
    "Rectangle",
    "Winding",
    "argument_count",
    "half_plane_count",
    "roots_in_disc",
    "winding",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
ComplexFunction = Callable[[ComplexArray], ComplexArray]
#: ``f`` and ``f'`` from one evaluation (an analytic derivative that shares ``f``'s work).
ValueAndDerivative = Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]]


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


def _accepted(
    dz: NDArray[Any],
    fa: ComplexArray,
    fb: ComplexArray,
    ga: ComplexArray,
    gm: ComplexArray,
    gb: ComplexArray,
) -> tuple[NDArray[np.bool_], ComplexArray, ComplexArray]:
    """The intervals a round accepts: ``(ok, log(f_b / f_a), Simpson's integral of f'/f)``.

    An interval of length ``|dz|`` is accepted when it is shorter than the distance to the
    nearest zero as ``f'/f`` sees it (``|dz| max|f'/f| <= 1``) and Simpson's rule of
    ``f'/f`` agrees with the log of the end values to 0.05 (no branch of the log skipped).
    """
    simpson = dz / 6 * (ga + 4 * gm + gb)
    logd = np.log(fb / fa)
    steep = np.abs(dz) * np.maximum(np.maximum(np.abs(ga), np.abs(gb)), np.abs(gm))
    ok = (steep <= 1.0) & (np.abs(simpson - logd) <= 0.05)
    return ok, logd, simpson


def _halves(
    split: NDArray[np.bool_], *triples: tuple[NDArray[Any], NDArray[Any], NDArray[Any]]
) -> list[tuple[NDArray[Any], NDArray[Any]]]:
    """Each split interval's two halves: per ``(lo, mid, hi)``, the ends of ``[lo, mid]``
    then ``[mid, hi]`` (lows first, in the order of the split intervals)."""
    out = []
    for lo, mid, hi in triples:
        lo, mid, hi = lo[split], mid[split], hi[split]
        out.append((np.concatenate([lo, mid]), np.concatenate([mid, hi])))
    return out


def _edge_winding(
    fdf: ValueAndDerivative,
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
        fz, dfz = fdf(z)
        v = np.asarray(fz, dtype=np.complex128)
        d = np.asarray(dfz, dtype=np.complex128)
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
        ok, logd, simpson = _accepted((b - a) * (tb - ta), fa, fb, ga, gm, gb)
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
        (ta, tb), (fa, fb), (ga, gb) = _halves(split, (ta, tm, tb), (fa, fm, fb), (ga, gm, gb))
    return phase, quad, used


def _edges_winding(
    fdf: ValueAndDerivative, corners: list[complex], n_start: int, budget: int
) -> tuple[float, complex, int] | None:
    """:func:`_edge_winding` on every side at once: one evaluation of ``fdf`` per round for
    all four sides (the same intervals, the same acceptance rule, so the same phase and
    count). None on anything but a clean finish (a bad value, an interval at round-off,
    the budget): the caller then walks the sides one by one, whose error is the one raised.
    """
    a = np.asarray(corners, dtype=complex)
    ab = np.roll(a, -1) - a
    length = np.abs(ab)
    tiny = 64 * np.finfo(float).eps * np.maximum(1.0, np.maximum(np.abs(a), np.abs(a + ab)))
    tiny = tiny / np.maximum(length, 1e-300)

    def ev(e: NDArray[np.intp], t: FloatArray) -> tuple[ComplexArray, ComplexArray] | None:
        fz, dfz = fdf(np.asarray(a[e] + ab[e] * t, dtype=np.complex128))
        v = np.asarray(fz, dtype=np.complex128)
        d = np.asarray(dfz, dtype=np.complex128)
        if np.any(~np.isfinite(v) | ~np.isfinite(d) | (v == 0)):
            return None
        return v, np.asarray(d / v, dtype=np.complex128)

    t = np.tile(np.linspace(0.0, 1.0, n_start + 1), a.size)
    first = ev(np.repeat(np.arange(a.size), n_start + 1), t)
    if first is None:
        return None
    fv, gv = (x.reshape(a.size, n_start + 1) for x in first)
    tt = t.reshape(a.size, n_start + 1)
    e = np.repeat(np.arange(a.size), n_start)
    ta, tb = tt[:, :-1].ravel(), tt[:, 1:].ravel()
    fa, fb, ga, gb = fv[:, :-1].ravel(), fv[:, 1:].ravel(), gv[:, :-1].ravel(), gv[:, 1:].ravel()
    phase, quad, used = 0.0, 0j, t.size
    while ta.size:
        tm = 0.5 * (ta + tb)
        mid = ev(e, tm)
        if mid is None:
            return None
        fm, gm = mid
        used += tm.size
        ok, logd, simpson = _accepted(ab[e] * (tb - ta), fa, fb, ga, gm, gb)
        phase += float(np.sum(logd.imag[ok]))
        quad += complex(np.sum(simpson[ok]))
        split = ~ok
        if not np.any(split):
            break
        if np.any((tb - ta)[split] <= tiny[e[split]]) or used > budget:
            return None
        e = np.concatenate([e[split], e[split]])
        (ta, tb), (fa, fb), (ga, gb) = _halves(split, (ta, tm, tb), (fa, fm, fb), (ga, gm, gb))
    return phase, quad, used


def winding(
    f: ComplexFunction,
    rect: Rectangle,
    *,
    df: ComplexFunction | None = None,
    h: float | None = None,
    max_points: int = 400_000,
    n_start: int = 32,
    fdf: ValueAndDerivative | None = None,
) -> Winding:
    """Certified number of zeros of an analytic ``f`` inside a rectangle.

    Each side is walked counter-clockwise (all four in one evaluation per round) and
    bisected until every interval is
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
    fdf : callable, optional
        ``z -> (f(z), f'(z))`` in one evaluation (an exact derivative sharing ``f``'s
        work); replaces ``f`` and ``df`` for the sampling. The acceptance rules and the
        certificate are the same whichever derivative is given.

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
    if fdf is None:
        deriv = df if df is not None else (lambda z: numerical_derivative(f, z, step))

        def fdf(z: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
            return f(z), deriv(z)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        together = _edges_winding(fdf, corners, n_start, max_points)
    if together is not None:
        phase, quad, used = together
    else:  # side by side, so that the error raised is the first side's
        phase, quad, used = 0.0, 0j, 0
        for k in range(4):
            c0, c1 = corners[k], corners[(k + 1) % 4]
            p, q, u = _edge_winding(fdf, c0, c1, n_start, max_points - used)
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
    fdf: ValueAndDerivative | None = None,
) -> int:
    """Number of zeros of an analytic ``f`` inside a rectangle: ``winding(...).count``.

    See :func:`winding` for the parameters and the certification rule.

    Examples
    --------
    >>> argument_count(np.sinh, Rectangle(-1, 1, -10.5, 10.5))
    7
    """
    return winding(f, rect, df=df, h=h, max_points=max_points, n_start=n_start, fdf=fdf).count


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

    The real roots in ``(band, re_max)`` are counted by the sign changes of ``f`` and
    certified against a rectangle ``(band, re_max) x (-H, H)`` clear of them
    (:func:`~flexdyn.numerics.real_axis.real_root_count`: all its roots real, so the strip
    ``band < |Im z| < H`` is empty); two more rectangles are counted by :func:`winding`:
    ``(band, re_max) x (H, im_max)`` (upper right) and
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

            def count(
                a: float, b: float, c: float, d: float, step: float = step
            ) -> tuple[int, int]:
                w = winding(f, Rectangle(a, b, c, d), h=step, max_points=max_points)
                return w.count, w.points

            # the real roots by sign changes, against a rectangle clear of them (never a
            # contour within ``band`` of a real root: its phase is round-off there)
            tall = max(min(0.25 * re_max, 0.5 * im_max), band)
            re = real_root_count(f, count, lo=band, hi=re_max, height=tall, floor=band)
            up = winding(f, Rectangle(band, re_max, re.height, im_max), **kw)  # type: ignore[arg-type]
            ax = winding(f, Rectangle(-band, band, band, im_max), **kw)  # type: ignore[arg-type]
            return HalfPlaneCount(
                upper=up.count,
                real=re.real,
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
    z = (centre + u).astype(np.complex128, copy=False)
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

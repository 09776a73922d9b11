"""Analyses of acceleration feedback on the flexible spacecraft (Garg, UTIAS 1979, §4).

* :func:`track_modes` -- the first modified unconstrained modes versus gain, with
  or without delay, by certified continuation from the open-loop modes;
* :func:`rhp_count` -- the number of right-half-plane roots in a region,
  certified by the argument principle;
* :func:`delay_margin` -- the smallest loop delay that puts a root on the
  imaginary axis, from the exact frequency response;
* :func:`one_mode_comparison` -- the one-mode modal model of the same feedback
  next to the exact one (where truncation misleads: "rigidization").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.control.spacecraft.feedback import FeedbackLaw, ModifiedSpacecraft
from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.numerics.continuation import continue_roots
from flexdyn.numerics.contour import half_plane_count
from flexdyn.numerics.origin import check_origin
from flexdyn.numerics.roots import bracket_roots
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.membrane_derivative import (
    numerator_denominator_derivative,
    rotation_numerator_derivative,
    zero_function_and_derivative,
)

__all__ = [
    "DelayMargin",
    "OneModeComparison",
    "RhpCount",
    "RootTrack",
    "delay_margin",
    "one_mode_comparison",
    "rhp_count",
    "track_modes",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, eq=False, repr=False)
class RootTrack(Displayable):
    """Modified unconstrained modes versus feedback gain.

    Attributes
    ----------
    gains_kg_m : ndarray, shape (n_gains,)
        Ascending gains ``K``, kg m.
    roots : ndarray of complex, shape (n_gains, n_modes)
        Column ``j``: the root that continues open-loop U-mode ``j`` (ascending at ``K = 0``).
    delay_s : float
        The feedback law's delay, s.
    open_loop : ndarray of complex, shape (n_modes,)
        The roots at ``K = 0``.
    neutral_tol : float
        ``|Re s| <= neutral_tol |s|`` counts as on the axis (neutral), not unstable.
    """

    gains_kg_m: FloatArray
    roots: ComplexArray
    delay_s: float
    open_loop: ComplexArray
    neutral_tol: float = 1e-9

    @property
    def stable(self) -> NDArray[np.bool_]:
        """Strictly in the left half-plane, shape ``(n_gains, n_modes)``."""
        return np.asarray(self.roots.real < -self.neutral_tol * np.abs(self.roots))

    @property
    def unstable(self) -> NDArray[np.bool_]:
        """Strictly in the right half-plane."""
        return np.asarray(self.roots.real > self.neutral_tol * np.abs(self.roots))

    @property
    def divergent(self) -> NDArray[np.bool_]:
        """Unstable and real (``s > 0``): the mode has collapsed through ``s = 0`` (divergence)."""
        return np.asarray(
            self.unstable & (np.abs(self.roots.imag) <= self.neutral_tol * np.abs(self.roots))
        )

    @property
    def status(self) -> NDArray[np.str_]:
        """Per gain and mode: ``"stable"``, ``"neutral"``, ``"flutter"`` or ``"divergence"``."""
        out = np.full(self.roots.shape, "neutral", dtype="<U10")
        out[self.stable] = "stable"
        out[self.unstable] = "flutter"
        out[self.divergent] = "divergence"
        return out

    def stable_gain_ranges(self) -> list[tuple[float, float]]:
        """Gain intervals (between grid points) where every tracked root is strictly stable."""
        return self.gain_ranges(np.all(self.stable, axis=1))

    def gain_ranges(self, mask: ArrayLike) -> list[tuple[float, float]]:
        """Contiguous runs of the gains flagged by ``mask`` (shape ``(n_gains,)``), as intervals.

        Parameters
        ----------
        mask : array_like of bool, shape (n_gains,)
            One flag per gain of the track (e.g. ``track.unstable``).
        """
        ok = np.asarray(mask, dtype=bool)
        out, start = [], None
        for k, flag in enumerate(ok):
            if flag and start is None:
                start = k
            if (not flag or k == ok.size - 1) and start is not None:
                end = k if flag else k - 1
                out.append((float(self.gains_kg_m[start]), float(self.gains_kg_m[end])))
                start = None
        return out

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: ``roots`` and ``stable`` per mode, one entry per gain."""
        return {
            "gains": self.gains_kg_m.tolist(),
            "delay_s": self.delay_s,
            "roots": [
                [[float(z.real), float(z.imag)] for z in self.roots[:, j]]
                for j in range(self.roots.shape[1])
            ],
            "stable": [self.stable[:, j].tolist() for j in range(self.roots.shape[1])],
            "status": [self.status[:, j].tolist() for j in range(self.roots.shape[1])],
            "stable_gain_ranges": self.stable_gain_ranges(),
            "flutter_gain_ranges": self.gain_ranges(np.any(self.status == "flutter", axis=1)),
            "divergence_gain_ranges": self.gain_ranges(np.any(self.divergent, axis=1)),
        }

    def _summary(self) -> str:
        g = self.gains_kg_m

        def ranges(mask: ArrayLike) -> str:
            return ", ".join(f"{a:.4g}..{b:.4g}" for a, b in self.gain_ranges(mask)) or "none"

        return (
            f"{self.roots.shape[1]} modes over {g.size} gains {g[0]:.4g}..{g[-1]:.4g} kg m,"
            f" delay {self.delay_s:g} s; stable for K in [{ranges(self.stable.all(axis=1))}],"
            f" unstable for K in [{ranges(self.unstable.any(axis=1))}] kg m"
        )

    def _table(self) -> dict[str, object]:
        table: dict[str, object] = {"gain_kg_m": self.gains_kg_m}
        for j in range(self.roots.shape[1]):
            table[f"mode {j + 1}"] = self.roots[:, j]
        table["unstable_modes"] = np.count_nonzero(self.unstable, axis=1)
        return table


def _characteristic_and_derivative(
    modified: ModifiedSpacecraft, s: ArrayLike, scale: str = "right"
) -> tuple[ComplexArray, ComplexArray]:
    """``G(s)`` of :meth:`ModifiedSpacecraft.characteristic
    <flexdyn.control.spacecraft.feedback.ModifiedSpacecraft.characteristic>` and ``dG/ds``:
    ``G = Z + x K R prod_(k != i) Delta_k`` by the product rule, every factor's derivative
    in closed form (the law's from :meth:`FeedbackLaw.derivative
    <flexdyn.control.spacecraft.feedback.FeedbackLaw.derivative>`).

    Parameters
    ----------
    modified : ModifiedSpacecraft
        Every appendage a :class:`~flexdyn.structures.membrane.MembraneArray`.
    s : array_like of complex
        Laplace variable, rad/s, any shape, nonzero.
    scale : {"right", "left"}
        The fixed analytic factor of the appendages' functions.
    """
    sv = np.asarray(s, dtype=complex)
    sc = modified.spacecraft
    acc = modified.accelerometer
    z, dz = zero_function_and_derivative(sc, sv, scale)
    r, dr = rotation_numerator_derivative(modified._array(), acc.y_m, sv, scale)
    for k, (a, _) in enumerate(sc.appendages):
        if k != acc.appendage:
            _, d, _, dd = numerator_denominator_derivative(a, sv, scale)  # type: ignore[arg-type]
            r, dr = r * d, dr * d + r * dd
    law, dlaw = modified.law(sv), modified.law.derivative(sv)
    return np.asarray(z + acc.x_m * law * r), np.asarray(dz + acc.x_m * (dlaw * r + law * dr))


def track_modes(
    modified: ModifiedSpacecraft, gains_kg_m: ArrayLike, *, n_modes: int = 5
) -> RootTrack:
    """Follow the first ``n_modes`` unconstrained modes as the gain of ``K(s)`` varies.

    The law's delay and filter are kept; its scalar gain takes each value of
    ``gains_kg_m`` (both signs allowed). Continuation starts at ``K = 0`` from the
    certified open-loop U-modes and runs outwards in each direction.

    Parameters
    ----------
    modified : ModifiedSpacecraft
        The spacecraft with its acceleration loop (the law's gain is varied).
    gains_kg_m : array_like, shape (n_gains,)
        Feedback gains ``K``, kg m, in the order tracked.
    n_modes : int
        Number of unconstrained modes followed from ``K = 0``.
    """
    g = np.unique(np.asarray(gains_kg_m, dtype=float))
    if g.size == 0:
        raise InputError("give at least one gain")
    sc = modified.spacecraft
    spacing = math.pi / sc.transit_time_s
    z0 = sc.modes("unconstrained", n=n_modes).roots

    def f(z: ComplexArray, k: float) -> ComplexArray:
        # One analytic scale (e^{-a l s}) everywhere: the disc moments at branch points need
        # it. The trivial zero at s = 0 is divided out, so a mode that collapses onto it
        # (divergence, K -> -I/x) meets its own conjugate there and leaves along the real
        # axis. Far left of the axis the fixed scale overflows to inf or nan: Newton then
        # halves its step instead of warning (no tracked root lies there).
        with np.errstate(over="ignore", invalid="ignore", under="ignore"):
            return modified.with_law(modified.law.with_gain(k)).characteristic(z, "right") / z

    def fdf(z: ComplexArray, k: float) -> tuple[ComplexArray, ComplexArray]:
        # f and its exact derivative (the same function): one evaluation per Newton step
        with np.errstate(over="ignore", invalid="ignore", under="ignore", divide="ignore"):
            g, dg = _characteristic_and_derivative(
                modified.with_law(modified.law.with_gain(k)), z, "right"
            )
            return g / z, (dg - g / z) / z

    exact = all(isinstance(a, MembraneArray) for a, _ in sc.appendages)

    roots = np.empty((g.size, n_modes), dtype=complex)
    pos, neg = g[g >= 0], g[g < 0][::-1]
    for part, sel in ((pos, g >= 0), (neg, g < 0)):
        if part.size == 0:
            continue
        path = np.concatenate([[0.0], part])
        res = continue_roots(f, z0, path, scale=spacing, conjugate=True, fdf=fdf if exact else None)
        vals = res.roots[1:]
        roots[np.flatnonzero(sel)] = vals if part is pos else vals[::-1]
    return RootTrack(gains_kg_m=g, roots=roots, delay_s=modified.law.delay_s, open_loop=z0)


@dataclass(frozen=True)
class RhpCount(Displayable):
    """Closed-loop roots right of, and on, the imaginary axis in a region, certified.

    Attributes
    ----------
    total : int
        ``2 * upper + real``: roots with ``Re s > band`` (the roots come in conjugate pairs).
    upper : int
        In ``band < Re s < re_max``, ``band < Im s < im_max``.
    real : int
        On the positive real axis (divergence), ``band < s < re_max``.
    on_axis : int
        Neutral roots, ``|Re s| <= band``, ``band < Im s < im_max`` (upper half only):
        counted apart, never as unstable.
    region : tuple of float
        ``(re_max, im_max)`` in 1/s, as certified (edges moved off roots, if any).
    band : float
        Half-width of the strip that counts as the imaginary axis, 1/s.
    """

    total: int
    upper: int
    real: int
    on_axis: int
    region: tuple[float, float]
    band: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready count."""
        return {
            "total": self.total,
            "upper": self.upper,
            "real": self.real,
            "on_axis": self.on_axis,
            "re_max": self.region[0],
            "im_max": self.region[1],
            "axis_band": self.band,
            "certified": True,
        }

    def _summary(self) -> str:
        lo, hi = self.region
        return (
            f"{self.total} roots in the right half-plane (Re < {lo:g}, |Im| < {hi:g}), "
            f"{self.real} real, {self.on_axis} on the axis"
        )


def rhp_count(
    modified: ModifiedSpacecraft, *, re_max: float, im_max: float, axis_tol: float = 1e-9
) -> RhpCount:
    """Certified count of closed-loop roots with ``Re s > 0`` in ``(0, re_max) x (-im_max, im_max)``.

    Roots within ``axis_tol`` of the mode spacing of the imaginary axis are the
    normal case of an undamped craft: they are counted apart as ``on_axis`` and never
    as unstable (see ``flexdyn.numerics.contour.half_plane_count``). The contours use
    the analytic scaling ``e^{-a l s}``.

    Parameters
    ----------
    modified : ModifiedSpacecraft
        The spacecraft with its acceleration loop.
    re_max : float
        Right edge of the counted rectangle, 1/s (rad/s), > 0.
    im_max : float
        Half-height of the counted rectangle, rad/s, > 0.
    axis_tol : float
        Distance from the imaginary axis, as a fraction of the mode spacing (dimensionless),
        within which a root is ``on_axis``.

    Raises
    ------
    ConvergenceError
        If the region cannot be certified (say so; do not guess a count), and at once
        (``flexdyn.numerics.origin.check_origin``) when roots besides the trivial zero
        sit at ``s = 0`` to within round-off (the gain is the divergence gain).
    """
    if not (re_max > 0 and im_max > 0 and np.isfinite(re_max) and np.isfinite(im_max)):
        raise InputError(f"re_max and im_max must be positive and finite (got {re_max}, {im_max})")
    spacing = math.pi / modified.spacecraft.transit_time_s

    def g(z: ComplexArray) -> ComplexArray:
        return modified.characteristic(z, "right")

    band = axis_tol * spacing  # roots piled up at s = 0 (at the divergence gain): refused at once
    r0 = 0.25 * min(re_max, im_max)
    check_origin(g, trivial=1, r_max=r0, r_min=min(4 * band, 0.5 * r0), h=1e-6 * spacing)
    c = half_plane_count(g, re_max=re_max, im_max=im_max, band=band, h=1e-6 * spacing)
    return RhpCount(
        total=c.total,
        upper=c.upper,
        real=c.real,
        on_axis=c.on_axis,
        region=(c.re_max, c.im_max),
        band=c.band,
    )


@dataclass(frozen=True)
class DelayMargin(Displayable):
    """The smallest delay that puts a closed-loop root on the imaginary axis.

    Attributes
    ----------
    delay_s : float
        ``inf`` when no delay does (within the band searched), s.
    omega_rad_s : float
        Frequency of that crossing, rad/s.
    crossings : tuple of (float, float)
        Every ``(omega, smallest delay)`` where ``|Z(j w)| = |x K R(j w)|``.
    omega_max_rad_s : float
        Top of the band searched, rad/s.
    converged : bool
        False when doubling the band finds a smaller delay: the acceleration loop
        does not roll off, crossings recur at higher modes and the exact margin
        shrinks with the band; add a roll-off filter to the law, or read the margin
        as that of the band only.
    """

    delay_s: float
    omega_rad_s: float
    crossings: tuple[tuple[float, float], ...]
    omega_max_rad_s: float = float("nan")
    converged: bool = True

    def to_dict(self) -> dict[str, object]:
        """JSON-ready margin."""
        return {
            "delay_s": self.delay_s,
            "omega_rad_s": self.omega_rad_s,
            "omega_max_rad_s": self.omega_max_rad_s,
            "converged": self.converged,
            "crossings": [list(c) for c in self.crossings],
        }

    def _summary(self) -> str:
        if not np.isfinite(self.delay_s):
            text = "no crossing of the unit circle: stable for any delay"
        else:
            text = f"stable for delays below {self.delay_s:.4g} s (at {self.omega_rad_s:.4g} rad/s)"
        return text + ("" if self.converged else "; NOT converged")


def delay_margin(
    modified: ModifiedSpacecraft, *, omega_max_rad_s: float | None = None
) -> DelayMargin:
    """Exact delay margin of the acceleration loop with the law's gain (its delay is replaced).

    On ``s = j w`` the characteristic equation ``Z + x K e^{-j w T} R = 0`` needs
    ``|Z| = |x K R|``; at each such frequency the delay follows from the phase,
    ``T = arg(-x K R / Z) / w`` (mod ``2 pi / w``). Meaningful when the loop without
    delay is stable; for an undamped spacecraft its roots sit on the axis and the
    margin is that of the first crossing found. The band is searched on a grid of
    1/64 of the mode spacing and searched again to twice its top: a smaller delay
    there means the margin has not converged (the loop gain does not roll off), and
    ``DelayMargin.converged`` says so.

    Parameters
    ----------
    modified : ModifiedSpacecraft
        The spacecraft with its acceleration loop; the law's gain is used, its delay replaced.
    omega_max_rad_s : float, optional
        Top of the searched band, rad/s (default: 12 mode spacings, ``12 pi / T_transit``;
        at most 2000 spacings).
    """
    sc = modified.spacecraft
    spacing = math.pi / sc.transit_time_s
    w_top = omega_max_rad_s or 12 * spacing
    if not (np.isfinite(w_top) and w_top > 0):
        raise InputError(f"omega_max_rad_s must be positive and finite, got {w_top}")
    if w_top > 2000 * spacing:
        raise InputError(
            f"omega_max_rad_s = {w_top:g} rad/s spans more than 2000 modes; choose a smaller band"
        )
    base = modified.with_law(modified.law.with_gain(0.0))
    law = FeedbackLaw(modified.law.gain_kg_m, 0.0, modified.law.lti, modified.law.func)
    loop = modified.with_law(law)

    def parts(w: FloatArray) -> tuple[ComplexArray, ComplexArray]:
        s = 1j * np.asarray(w)
        z = base.characteristic(s, "none")
        xkr = loop.characteristic(s, "none") - z  # x K R
        return z, xkr

    def h(w: FloatArray) -> FloatArray:
        z, xkr = parts(w)
        return np.asarray(np.log(np.abs(z) + 1e-300) - np.log(np.abs(xkr) + 1e-300))

    def search(lo: float, hi: float) -> list[tuple[float, float]]:
        grid = np.linspace(lo, hi, max(64, int(64 * (hi - lo) / spacing)) + 1)
        ws = bracket_roots(h, grid)
        if ws.size == 0:
            return []
        z, xkr = parts(ws)  # all crossings in one evaluation
        phase = np.angle(-xkr / z)  # e^{-j w T} = -Z/(xKR)  =>  w T = arg(-xKR/Z)
        delays = (phase % (2 * np.pi)) / ws
        return list(zip(ws.tolist(), delays.tolist(), strict=True))

    crossings = search(1e-4 * spacing, w_top)
    beyond = search(w_top, 2 * w_top)
    if not crossings:
        return DelayMargin(float("inf"), float("nan"), (), w_top, not beyond)
    w_best, t_best = min(crossings, key=lambda c: c[1])
    converged = not beyond or min(c[1] for c in beyond) >= t_best
    return DelayMargin(t_best, w_best, tuple(crossings), w_top, converged)


@dataclass(frozen=True, eq=False)
class OneModeComparison(Displayable):
    """The one-mode modal model of acceleration feedback against the exact solution.

    Attributes
    ----------
    gains_kg_m : ndarray, shape (n,)
        Feedback gains ``K``, kg m.
    exact_rad_s : ndarray, shape (n,)
        First modified U-mode frequency (exact, no delay), rad/s.
    one_mode_rad_s : ndarray, shape (n,)
        ``w'_1 = w_1 sqrt((I + K x)/(I + K x (1 + d_1)))`` (``nan`` where the model diverges), rad/s.
    omega_c1_rad_s : float
        First constrained mode ``W_1 = w_1 / sqrt(1 + k_1)`` of the one-mode model, rad/s.
    exact_c1_rad_s : float
        The exact first constrained mode, rad/s.
    k1, d1 : float
        One-mode gains (attitude and tip acceleration).
    rigidization_gain_one_mode : float
        ``K_rig = I k_1 / (x (d_1 - k_1))``: the one-mode model's pole-zero cancellation.
    rigidization_gain_exact : float
        The exact gain at which the first U-mode meets the first C-mode; only that pair
        cancels, the higher modes remain.
    higher_modes_at_rigidization : ndarray
        Exact modified U-modes 2.. at the exact cancellation gain (the craft is not rigid).
    """

    gains_kg_m: FloatArray
    exact_rad_s: FloatArray
    one_mode_rad_s: FloatArray
    omega_c1_rad_s: float
    exact_c1_rad_s: float
    k1: float
    d1: float
    rigidization_gain_one_mode: float
    rigidization_gain_exact: float
    higher_modes_at_rigidization: FloatArray

    def to_dict(self) -> dict[str, object]:
        """JSON-ready comparison."""
        return {
            "gains": self.gains_kg_m.tolist(),
            "exact_rad_s": self.exact_rad_s.tolist(),
            "one_mode_rad_s": [
                None if not np.isfinite(v) else float(v) for v in self.one_mode_rad_s
            ],
            "k1": self.k1,
            "d1": self.d1,
            "omega_c1_rad_s": self.omega_c1_rad_s,
            "exact_c1_rad_s": self.exact_c1_rad_s,
            "rigidization_gain_one_mode": self.rigidization_gain_one_mode,
            "rigidization_gain_exact": self.rigidization_gain_exact,
            "higher_modes_at_rigidization": self.higher_modes_at_rigidization.tolist(),
        }

    def _summary(self) -> str:
        return (
            f"{self.gains_kg_m.size} gains; rigidization at K = "
            f"{self.rigidization_gain_exact:.4g} kg m exact, "
            f"{self.rigidization_gain_one_mode:.4g} kg m with one mode"
        )

    def _table(self) -> dict[str, object]:
        return {
            "gain_kg_m": self.gains_kg_m,
            "exact_rad_s": self.exact_rad_s,
            "one_mode_rad_s": self.one_mode_rad_s,
        }


def one_mode_comparison(modified: ModifiedSpacecraft, gains_kg_m: ArrayLike) -> OneModeComparison:
    """Side by side: the exact first modified frequency and the one-mode prediction (no delay).

    Theory §11.1: with ``d_1 = k_1 (theta + alpha(y))/theta`` at U-mode 1,
    ``w'_1^2 = w_1^2 (I + K x)/(I + K x (1 + d_1))`` and ``W_1^2 = w_1^2/(1 + k_1)``;
    the one-mode model cancels pole and zero at ``K_rig = I k_1/(x (d_1 - k_1))``.

    Parameters
    ----------
    modified : ModifiedSpacecraft
        The spacecraft with its acceleration loop (its law's gain is replaced).
    gains_kg_m : array_like, shape (n_gains,)
        Feedback gains ``K``, kg m.
    """
    sc = modified.spacecraft
    acc = modified.accelerometer
    arr = modified._array()
    u = sc.modes("unconstrained", n=4)
    c = sc.modes("constrained", n=1)
    w1, k1 = float(u.omega_rad_s[0]), float(u.gains[0])
    d1 = float(k1 * arr.absolute_rotation(acc.y_m, u.roots[0]).real)
    i_tot = sc.rigid_inertia_kg_m2
    g = np.asarray(gains_kg_m, dtype=float)
    num = i_tot + g * acc.x_m
    den = i_tot + g * acc.x_m * (1 + d1)
    with np.errstate(invalid="ignore", divide="ignore"):
        one = np.where((num / den) > 0, w1 * np.sqrt(num / den), np.nan)
    law0 = FeedbackLaw(0.0, 0.0, modified.law.lti, modified.law.func)
    track = track_modes(modified.with_law(law0), g, n_modes=4)
    exact = np.abs(track.roots[:, 0])
    # exact cancellation: G = c N + x K R at the first pole (Delta = 0)
    s1 = c.roots[0]
    base = modified.with_law(law0.with_gain(0.0))
    z = base.characteristic(np.array([s1]), "none")[0]
    xr = modified.with_law(law0.with_gain(1.0)).characteristic(np.array([s1]), "none")[0] - z
    k_exact = float((-z / xr).real)
    higher = np.abs(track_modes(modified.with_law(law0), [k_exact], n_modes=4).roots[0, 1:])
    return OneModeComparison(
        gains_kg_m=g,
        exact_rad_s=exact,
        one_mode_rad_s=one,
        omega_c1_rad_s=w1 / math.sqrt(1 + k1),
        exact_c1_rad_s=float(c.omega_rad_s[0]),
        k1=k1,
        d1=d1,
        rigidization_gain_one_mode=i_tot * k1 / (acc.x_m * (d1 - k1)),
        rigidization_gain_exact=k_exact,
        higher_modes_at_rigidization=higher,
    )

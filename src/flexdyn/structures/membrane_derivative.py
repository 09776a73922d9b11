"""Exact ``d/ds`` of a membrane array's entire functions and of the spacecraft's zero function.

:meth:`MembraneArray.numerator_denominator
<flexdyn.structures.membrane.MembraneArray.numerator_denominator>` (unscaled, ``F = 1``)
is made of polynomials in ``s``, ``sinh``, ``cosh`` of ``lambda = a l s`` and one ``1/s``;
each factor is differentiated in closed form (the product rule on each product), so a
root finder given ``f`` and ``f'`` needs one evaluation per iterate, where the 4-point
difference needs five. Unscaled values overflow for ``|Re a l s|`` beyond a few hundred:
meant near the imaginary axis (damped modes), as
:meth:`~flexdyn.structures.membrane.MembraneArray.denominator_derivative`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.numerics.roots import numerical_derivative
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.scaled_hyperbolic import _hyperbolic
from flexdyn.structures.spacecraft import Spacecraft

__all__ = [
    "numerator_denominator_derivative",
    "rotation_numerator_derivative",
    "zero_function_and_derivative",
]

ComplexArray = NDArray[np.complex128]


def _end_pieces(array: MembraneArray, k: float, sv: ComplexArray) -> tuple[Any, ...]:
    """The tip's and the root's spring-damper ``g = c s + k`` and impedance ``z = m s^2 + g``
    with their s-derivatives, the root's flag ``eps`` (0 for a rigid root) and mass, kg."""
    mt, kt, ct = array.tip_mass_kg * 1.0, k * array.tip_spring_nm_rad, k * array.tip_damper_nms_rad
    g_t, dg_t = ct * sv + kt, ct
    z_t, dz_t = mt * sv**2 + g_t, 2 * mt * sv + ct
    if array.rigid_root:
        one = np.ones_like(sv)
        return 0.0, 0.0, g_t, dg_t, z_t, dz_t, one, 0.0, one, 0.0
    kr, cr, m_r = k * array.root_spring_nm_rad, k * array.root_damper_nms_rad, array.root_mass_kg
    g_r, dg_r = cr * sv + kr, cr
    z_r, dz_r = m_r * sv**2 + g_r, 2 * m_r * sv + cr
    return 1.0, m_r, g_t, dg_t, z_t, dz_t, g_r, dg_r, z_r, dz_r


def _factor(scale: str) -> float:
    """``f`` of the fixed scale ``F = e^{f lambda}``: 0, 1 or -1."""
    try:
        return {"none": 0.0, "right": 1.0, "left": -1.0}[scale]
    except KeyError:
        raise ValueError(
            f"scale must be 'none', 'right' or 'left' (analytic), got {scale!r}"
        ) from None


def numerator_denominator_derivative(
    array: MembraneArray, s: ArrayLike, scale: str = "none"
) -> tuple[ComplexArray, ComplexArray, ComplexArray, ComplexArray]:
    """``N, Delta, dN/ds, dDelta/ds`` of one array, divided by the fixed factor ``F`` of
    ``scale`` (``"none"``: 1; ``"right"``, ``"left"``: ``e^{+-lambda}``).

    Parameters
    ----------
    array : MembraneArray
        The array (any tip and root elements).
    s : array_like of complex
        Laplace variable, rad/s, any shape, near the imaginary axis (at ``s = 0`` the
        derivative of ``N`` is not its limit: see :func:`zero_function_and_derivative`).
    scale : {"none", "right", "left"}
        The analytic factor divided out, as in :meth:`MembraneArray.numerator_denominator
        <flexdyn.structures.membrane.MembraneArray.numerator_denominator>`.

    Returns
    -------
    tuple of ndarray of complex
        ``N`` (kg m^2 times ``Delta``'s units), ``Delta``, and their derivatives in ``s``.

    Examples
    --------
    >>> arr = MembraneArray(tension_n=44.48, area_density_kg_m2=1.0996, width_m=1.2954,
    ...                     length_m=7.3152, tip_mass_kg=1.0216, tip_damper_nms_rad=0.3)
    >>> s = np.array([0.01 + 1.3j])
    >>> n, d, dn, dd = numerator_denominator_derivative(arr, s)
    >>> bool(np.allclose([n, d], arr.numerator_denominator(s, "none"), rtol=1e-12))
    True
    """
    sv = np.asarray(s, dtype=complex)
    a, p, lgt = array.a_s_m, array.tension_n, array.length_m
    k = 12.0 / array.width_m**2
    al = a * lgt
    lam = al * sv
    f = _factor(scale)
    sh, ch, cm1, inv_f = _hyperbolic(lam, scale)  # type: ignore[arg-type]
    # F = e^{f lambda}, F' = f a l F: d(sinh / F) = a l (C - f S), and so on
    dsh, dch, dcm1, dinv = (
        al * (ch - f * sh),
        al * (sh - f * ch),
        al * (sh - f * cm1),
        -f * al * inv_f,
    )
    eps, m_r, g_t, dg_t, z_t, dz_t, g_r, dg_r, z_r, dz_r = _end_pieces(array, k, sv)
    qp, dqp = a * p * sv, a * p
    # Delta = -(qP (eps z_t + z_r) C + (eps (qP)^2 + z_r z_t) S)
    u, du = qp * (eps * z_t + z_r), dqp * (eps * z_t + z_r) + qp * (eps * dz_t + dz_r)
    v, dv = eps * qp**2 + z_r * z_t, 2 * eps * qp * dqp + dz_r * z_t + z_r * dz_t
    delta = -(u * ch + v * sh)
    d_delta = -(du * ch + u * dch + dv * sh + v * dsh)
    # quad = -(g_r z_t + z_r g_t) (C - 1) - qP (g_r + eps g_t) S
    w1, dw1 = g_r * z_t + z_r * g_t, dg_r * z_t + g_r * dz_t + dz_r * g_t + z_r * dg_t
    w2, dw2 = qp * (g_r + eps * g_t), dqp * (g_r + eps * g_t) + qp * (dg_r + eps * dg_t)
    quad = -(w1 * cm1 + w2 * sh)
    d_quad = -(dw1 * cm1 + w1 * dcm1 + dw2 * sh + w2 * dsh)
    # n_b = -(eps qP g_t / F + g_r (z_t S + qP C))
    w3, dw3 = z_t * sh + qp * ch, dz_t * sh + z_t * dsh + dqp * ch + qp * dch
    pg, dpg = qp * g_t * inv_f, (dqp * g_t + qp * dg_t) * inv_f + qp * g_t * dinv
    n_b = -(eps * pg + g_r * w3)
    d_n_b = -(eps * dpg + dg_r * w3 + g_r * dw3)
    # tip = -(g_r qP / F + g_t (z_r S + eps qP C))
    w4, dw4 = z_r * sh + eps * qp * ch, dz_r * sh + z_r * dsh + eps * (dqp * ch + qp * dch)
    rq, drq = g_r * qp * inv_f, (dg_r * qp + g_r * dqp) * inv_f + g_r * qp * dinv
    tip = -(rq + g_t * w4)
    d_tip = -(drq + dg_t * w4 + g_t * dw4)
    rho = array.area_density_kg_m2 * array.width_m / a
    safe = np.where(sv == 0, 1.0, sv)  # as numerator_denominator: quad(0) = 0 there
    blanket = rho / safe * quad
    d_blanket = rho * (d_quad / safe - quad / safe**2)  # not the limit at s = 0
    num = array.norm * (blanket + m_r * n_b + array.tip_mass_kg * tip)
    d_num = array.norm * (d_blanket + m_r * d_n_b + array.tip_mass_kg * d_tip)
    return (
        np.asarray(num, dtype=complex),
        np.asarray(delta, dtype=complex),
        np.asarray(d_num, dtype=complex),
        np.asarray(d_delta, dtype=complex),
    )


def zero_function_and_derivative(
    spacecraft: Spacecraft, s: ArrayLike, scale: str = "none"
) -> tuple[ComplexArray, ComplexArray]:
    """``I_e(s) prod_i Delta_i(s)`` (:meth:`Spacecraft.zero_function
    <flexdyn.structures.spacecraft.Spacecraft.zero_function>` with a fixed ``scale``) and
    its exact derivative in ``s``.

    Parameters
    ----------
    spacecraft : Spacecraft
        Every appendage a :class:`~flexdyn.structures.membrane.MembraneArray`.
    s : array_like of complex
        Laplace variable, rad/s, any shape, near the imaginary axis (at ``s = 0`` the
        derivative is a 4-point difference of the function).
    scale : {"none", "right", "left"}
        The analytic factor each appendage's functions are divided by.

    Returns
    -------
    tuple of ndarray of complex
        The function and its derivative.

    Raises
    ------
    TypeError
        If an appendage is not a membrane array (no closed-form derivative here).
    """
    sv = np.asarray(s, dtype=complex)
    parts = []
    for a, c in spacecraft.appendages:
        if not isinstance(a, MembraneArray):
            raise TypeError(f"no closed-form derivative for a {type(a).__name__} appendage")
        parts.append((c, *numerator_denominator_derivative(a, sv, scale)))
    n = len(parts)

    def product(skip: set[int], diff: int | None) -> ComplexArray:
        out = np.ones_like(sv)
        for k, (_, _, d, _, dd) in enumerate(parts):
            if k not in skip:
                out = out * (dd if k == diff else d)
        return out

    total = spacecraft.hub_inertia_kg_m2 * product(set(), None)
    d_total = spacecraft.hub_inertia_kg_m2 * sum(
        (product(set(), j) for j in range(n)), np.zeros_like(sv)
    )
    for i, (c, num, _, d_num, _) in enumerate(parts):
        others = product({i}, None)
        d_others = sum((product({i}, j) for j in range(n) if j != i), np.zeros_like(sv))
        total = total + c * num * others
        d_total = d_total + c * (d_num * others + num * d_others)
    zero = sv == 0
    if np.any(zero):  # 1/s: the derivative at 0 by differences of the function itself
        h = 1e-6 * np.pi / spacecraft.transit_time_s
        d_total = np.where(
            zero,
            numerical_derivative(lambda z: spacecraft.zero_function(z, scale), 0j * sv, h),
            d_total,
        )
    return np.asarray(total), np.asarray(d_total)


def rotation_numerator_derivative(
    array: MembraneArray, y_m: float, s: ArrayLike, scale: str = "right"
) -> tuple[ComplexArray, ComplexArray]:
    """:meth:`MembraneArray.rotation_numerator
    <flexdyn.structures.membrane.MembraneArray.rotation_numerator>` in its exponential form
    (a fixed half-plane scale) and its exact derivative in ``s``.

    Each of its four terms is a polynomial in ``s`` times ``e^{c s}``: ``d/ds`` is the
    polynomial's derivative plus ``c`` times the polynomial, times the same exponential.

    Parameters
    ----------
    array : MembraneArray
        The array carrying the station.
    y_m : float
        Span station from the root, m.
    s : array_like of complex
        Laplace variable, rad/s, any shape.
    scale : {"right", "left"}
        The analytic factor ``F = e^{+-lambda}``.

    Returns
    -------
    tuple of ndarray of complex
        The function and its derivative (``inf`` or ``nan`` off the scale's half-plane,
        as the function itself).
    """
    f = _factor(scale)
    if f == 0.0:
        raise ValueError("the exponential form needs scale 'right' or 'left'")
    sv = np.asarray(s, dtype=complex)
    a, p, lgt = array.a_s_m, array.tension_n, array.length_m
    k = 12.0 / array.width_m**2
    eps, _m_r, g_t, dg_t, z_t, dz_t, g_r, dg_r, z_r, dz_r = _end_pieces(array, k, sv)
    qp, dqp = a * p * sv, a * p
    # exponents of e^{lam_y - lam}, e^{lam_y}, e^{lam - lam_y}, e^{-lam_y}, all / F
    rates = [a * (y_m - lgt), a * y_m, a * (lgt - y_m), -a * y_m]
    coef = [
        (-g_r * (qp - z_t), -(dg_r * (qp - z_t) + g_r * (dqp - dz_t))),
        (-g_t * (z_r + eps * qp), -(dg_t * (z_r + eps * qp) + g_t * (dz_r + eps * dqp))),
        (-g_r * (qp + z_t), -(dg_r * (qp + z_t) + g_r * (dqp + dz_t))),
        (g_t * (z_r - eps * qp), dg_t * (z_r - eps * qp) + g_t * (dz_r - eps * dqp)),
    ]
    out = np.zeros_like(sv)
    d_out = np.zeros_like(sv)
    with np.errstate(under="ignore", over="ignore", invalid="ignore"):  # inf: off its half-plane
        for rate, (c, dc) in zip(rates, coef, strict=True):
            rate_f = rate - f * a * lgt
            e = np.exp(rate_f * sv)
            out = out + c * e
            d_out = d_out + (dc + c * rate_f) * e
    return np.asarray(0.5 * out), np.asarray(0.5 * d_out)

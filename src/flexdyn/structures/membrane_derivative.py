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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.numerics.roots import numerical_derivative
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.spacecraft import Spacecraft

__all__ = ["numerator_denominator_derivative", "zero_function_and_derivative"]

ComplexArray = NDArray[np.complex128]


def numerator_denominator_derivative(
    array: MembraneArray, s: ArrayLike
) -> tuple[ComplexArray, ComplexArray, ComplexArray, ComplexArray]:
    """``N, Delta, dN/ds, dDelta/ds`` of one array, unscaled (``scale="none"``).

    Parameters
    ----------
    array : MembraneArray
        The array (any tip and root elements).
    s : array_like of complex
        Laplace variable, rad/s, any shape, near the imaginary axis (at ``s = 0`` the
        derivative of ``N`` is not its limit: see :func:`zero_function_and_derivative`).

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
    sh, ch = np.sinh(lam), np.cosh(lam)
    cm1 = 2.0 * np.sinh(0.5 * lam) ** 2
    dsh, dch = al * ch, al * sh  # d(cosh - 1) = d cosh
    mt, kt, ct = array.tip_mass_kg * 1.0, k * array.tip_spring_nm_rad, k * array.tip_damper_nms_rad
    g_t, dg_t = ct * sv + kt, ct
    z_t, dz_t = mt * sv**2 + g_t, 2 * mt * sv + ct
    if array.rigid_root:
        eps, m_r = 0.0, 0.0
        g_r, dg_r = np.ones_like(sv), 0.0
        z_r, dz_r = np.ones_like(sv), 0.0
    else:
        kr, cr, m_r = (
            k * array.root_spring_nm_rad,
            k * array.root_damper_nms_rad,
            array.root_mass_kg,
        )
        eps = 1.0
        g_r, dg_r = cr * sv + kr, cr
        z_r, dz_r = m_r * sv**2 + g_r, 2 * m_r * sv + cr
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
    d_quad = -(dw1 * cm1 + w1 * dch + dw2 * sh + w2 * dsh)
    # n_b = -(eps qP g_t + g_r (z_t S + qP C))
    w3, dw3 = z_t * sh + qp * ch, dz_t * sh + z_t * dsh + dqp * ch + qp * dch
    n_b = -(eps * qp * g_t + g_r * w3)
    d_n_b = -(eps * (dqp * g_t + qp * dg_t) + dg_r * w3 + g_r * dw3)
    # tip = -(g_r qP + g_t (z_r S + eps qP C))
    w4, dw4 = z_r * sh + eps * qp * ch, dz_r * sh + z_r * dsh + eps * (dqp * ch + qp * dch)
    tip = -(g_r * qp + g_t * w4)
    d_tip = -(dg_r * qp + g_r * dqp + dg_t * w4 + g_t * dw4)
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
    spacecraft: Spacecraft, s: ArrayLike
) -> tuple[ComplexArray, ComplexArray]:
    """``I_e(s) prod_i Delta_i(s)`` (:meth:`Spacecraft.zero_function
    <flexdyn.structures.spacecraft.Spacecraft.zero_function>` with ``scale="none"``) and
    its exact derivative in ``s``.

    Parameters
    ----------
    spacecraft : Spacecraft
        Every appendage a :class:`~flexdyn.structures.membrane.MembraneArray`.
    s : array_like of complex
        Laplace variable, rad/s, any shape, near the imaginary axis (at ``s = 0`` the
        derivative is a 4-point difference of the function).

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
        parts.append((c, *numerator_denominator_derivative(a, sv)))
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
            numerical_derivative(lambda z: spacecraft.zero_function(z, "none"), 0j * sv, h),
            d_total,
        )
    return np.asarray(total), np.asarray(d_total)

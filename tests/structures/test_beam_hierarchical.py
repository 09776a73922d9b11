"""Hierarchical (p-version) beam elements against exact roots and a second method (issue 14, item 6)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

from flexdyn import Beam, InputError, LumpedMass, Spring

L, MASS, EI = 100.0, 2000.0, 4e11
#: free-free roots of cos(bL) cosh(bL) = 1
FREE = np.array(
    [
        4.730040744862704,
        7.853204624095838,
        10.995607838001671,
        14.137165491257464,
        17.278759657399480,
        20.420352245626059,
        23.561944902040455,
        26.703537555508188,
        29.845130209103253,
        32.986722862692822,
    ]
)


def _omega(beta_l: np.ndarray) -> np.ndarray:
    return (beta_l / L) ** 2 * np.sqrt(EI / MASS)


def test_ten_free_free_modes_to_round_off():
    beam = Beam.uniform(length_m=L, n_elements=8, mass_per_length=MASS, ei=EI)
    md = beam.modes(10, order=14)
    assert md.n_rigid == 2
    np.testing.assert_allclose(md.omega_rad_s, _omega(FREE), rtol=2e-13)
    v, m = md.vectors, md.mass_matrix
    np.testing.assert_allclose(v.T @ m @ v, np.eye(10), atol=1e-12)


def test_error_falls_exponentially_with_the_order():
    beam = Beam.uniform(length_m=L, n_elements=4, mass_per_length=MASS, ei=EI)
    errors = [
        np.max(np.abs(beam.modes(6, order=p).omega_rad_s / _omega(FREE[:6]) - 1))
        for p in (6, 8, 10, 12)
    ]
    assert all(b < a / 20 for a, b in itertools.pairwise(errors)), errors


def test_the_cubic_element_cannot_reach_what_order_14_does():
    """Round-off of the cubic element grows like N^4: at its best mesh it stays above 1e-7,
    while eight elements of order 14 reach 1e-13 (the benchmark times both)."""
    best = min(
        np.max(
            np.abs(
                Beam.uniform(length_m=L, n_elements=n, mass_per_length=MASS, ei=EI)
                .modes(5)
                .omega_rad_s
                / _omega(FREE[:5])
                - 1
            )
        )
        for n in (200, 1000, 3000)
    )
    assert best > 1e-9


def test_cantilever_with_tip_mass_against_its_characteristic_equation():
    ratio = 0.3  # tip mass / beam mass
    beam = Beam.uniform(
        length_m=L,
        n_elements=6,
        mass_per_length=MASS,
        ei=EI,
        lumped=[LumpedMass(L, ratio * MASS * L)],
    )
    md = beam.modes(4, order=16, fixed=[("w", 0.0), ("theta", 0.0)])

    def f(bl: float) -> float:
        return (
            1
            + np.cos(bl) * np.cosh(bl)
            + ratio * bl * (np.cos(bl) * np.sinh(bl) - np.sin(bl) * np.cosh(bl))
        )

    grid = np.linspace(0.5, 12.0, 2000)
    vals = [f(x) for x in grid]
    roots = [
        brentq(f, a, b, xtol=1e-15)
        for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:], strict=False)
        if fa * fb < 0
    ][:4]
    np.testing.assert_allclose(md.omega_rad_s, _omega(np.array(roots)), rtol=1e-11)


def test_stepped_beam_with_springs_and_rotary_inertia_against_the_cubic_element():
    """A second method: the cubic (Rayleigh) element on a fine mesh, to its own accuracy."""
    nodes = np.linspace(0.0, L, 5)
    args = dict(
        mass_per_length=np.array([2500.0, 2000.0, 1500.0, 900.0]),
        ei=np.array([6e11, 4e11, 3e11, 1e11]),
        rotary_inertia=np.array([30.0, 20.0, 15.0, 8.0]),
        lumped=(LumpedMass(75.0, 4000.0, 1e4),),
        springs=(Spring(0.0, k_n_m=5e5), Spring(25.0, k_nm_rad=2e7, x2_m=50.0)),
    )
    coarse = Beam(nodes_m=nodes, **args)
    md = coarse.modes(6, order=16)
    fine_nodes = np.linspace(0.0, L, 161)  # 40 cubic elements per section (round-off ~1e-6)
    per = {k: np.repeat(v, 40) for k, v in args.items() if isinstance(v, np.ndarray)}
    fine = Beam(nodes_m=fine_nodes, lumped=args["lumped"], springs=args["springs"], **per)
    ref = fine.modes(6).omega_rad_s
    np.testing.assert_allclose(md.omega_rad_s, ref, rtol=1e-5)
    # mode shapes between the nodes include the bubbles: compare at the fine nodes
    a = md.to_modal_model(fine_nodes).shapes
    b = fine.modes(6).to_modal_model(fine_nodes).shapes
    np.testing.assert_allclose(a, b, atol=1e-5 * np.abs(b).max())


def test_orders_and_shear_flexibility_are_checked():
    beam = Beam.uniform(length_m=L, n_elements=4, mass_per_length=MASS, ei=EI)
    with pytest.raises(InputError, match="order"):
        beam.modes(3, order=2)
    with pytest.raises(InputError, match="order"):
        beam.modes(3, order=99)
    shear = Beam.uniform(length_m=L, n_elements=4, mass_per_length=MASS, ei=EI, kga=1e9)
    with pytest.raises(InputError, match="Timoshenko"):
        shear.modes(3, order=10)


def test_bounce_on_a_grounded_spring():
    """A stiff free-free bar on one end spring: pitch about the spring is rigid, and the other
    rigid-body motion bounces at omega^2 ~ 4 k / (m L) (bending lowers it by ~(w/w_1)^2). The
    rigid mode does not move the spring's DOF, so the deflation support must be chosen
    elsewhere: the cubic Lanczos path (beyond 400 DOFs) fixed the spring's own DOF before,
    and lost this mode (2.6 % off on a stepped beam)."""
    k = 5e5
    found = []
    for n_elements, order in ((450, 3), (150, 3), (4, 12)):  # Lanczos, dense, hierarchical
        bar = Beam.uniform(
            length_m=L,
            n_elements=n_elements,
            mass_per_length=MASS,
            ei=4e13,
            springs=[Spring(0.0, k_n_m=k)],
        )
        md = bar.modes(2, order=order)
        assert md.n_rigid == 1
        found.append((md.omega_rad_s[0], md.roundoff_estimate[0]))
    exact_p = found[2][0]
    for omega, roundoff in found[:2]:  # the cubic element to within its own round-off
        assert abs(omega / exact_p - 1) <= roundoff
    assert exact_p == pytest.approx(np.sqrt(4 * k / (MASS * L)), rel=3e-4)


def test_the_sparse_lanczos_path_agrees_with_the_dense_one():
    """Beyond 600 unknowns the lowest modes come from shift-invert Lanczos on the same
    deflated flexibility: the same ten modes, to the exact roots."""
    many = Beam.uniform(length_m=L, n_elements=80, mass_per_length=MASS, ei=EI)
    md = many.modes(10, order=10)
    assert md.vectors.shape[0] > 600
    # eighty short elements: round-off ~eps/(beta h)^4 = 2e-11 for mode 1
    np.testing.assert_allclose(md.omega_rad_s, _omega(FREE), rtol=1e-10)
    np.testing.assert_allclose(md.vectors.T @ (md.mass_matrix @ md.vectors), np.eye(10), atol=1e-10)

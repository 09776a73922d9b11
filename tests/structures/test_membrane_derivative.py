"""The membrane array's exact ``d/ds`` and the damper study run on it (issue 30)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexdyn.control.spacecraft import passive
from flexdyn.control.spacecraft.passive import damper_study
from flexdyn.numerics.continuation import continue_roots
from flexdyn.numerics.roots import numerical_derivative
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.membrane_derivative import (
    numerator_denominator_derivative,
    rotation_numerator_derivative,
    zero_function_and_derivative,
)
from flexdyn.structures.spacecraft import Spacecraft

BASE = {
    "tension_n": 44.48,
    "area_density_kg_m2": 1.0996,
    "width_m": 1.2954,
    "length_m": 7.3152,
    "tip_mass_kg": 1.0216,
}
#: rigid and elastic roots, with and without springs and dampers at both ends
ARRAYS = [
    MembraneArray(**BASE),
    MembraneArray(**BASE, tip_spring_nm_rad=20.0, tip_damper_nms_rad=0.4),
    MembraneArray(
        **BASE,
        tip_spring_nm_rad=5.0,
        tip_damper_nms_rad=2.0,
        root_mass_kg=3.0,
        root_spring_nm_rad=400.0,
        root_damper_nms_rad=1.5,
    ),
]
S = np.array([0.03 + 0.4j, -0.2 + 1.9j, -1.0 + 7.5j, 0.5 - 3.0j, -2.0 + 0.0j])


@pytest.mark.parametrize("scale", ["none", "right", "left"])
@pytest.mark.parametrize("arr", ARRAYS)
def test_values_and_derivatives_against_differences(arr, scale):
    """The values equal ``numerator_denominator(s, scale)``; the derivatives the 4-point
    complex difference of it (good to about 1e-10 relative at this step), written apart."""
    n, d, dn, dd = numerator_denominator_derivative(arr, S, scale)
    n0, d0 = arr.numerator_denominator(S, scale)
    np.testing.assert_allclose(n, n0, rtol=1e-13)
    np.testing.assert_allclose(d, d0, rtol=1e-13)
    h = 1e-4
    dn0 = numerical_derivative(lambda z: arr.numerator_denominator(z, scale)[0], S, h)
    dd0 = numerical_derivative(lambda z: arr.numerator_denominator(z, scale)[1], S, h)
    np.testing.assert_allclose(dn, dn0, rtol=1e-9)
    np.testing.assert_allclose(dd, dd0, rtol=1e-9)


@pytest.mark.parametrize("scale", ["right", "left"])
@pytest.mark.parametrize("arr", ARRAYS)
def test_rotation_numerator_and_derivative_against_differences(arr, scale):
    """The exponential form equals ``rotation_numerator``; its derivative the difference."""
    for y in (0.0, 0.4 * arr.length_m, arr.length_m):
        r, dr = rotation_numerator_derivative(arr, y, S, scale)
        np.testing.assert_allclose(r, arr.rotation_numerator(y, S, scale), rtol=1e-12)
        dr0 = numerical_derivative(lambda z, y=y: arr.rotation_numerator(y, z, scale), S, 1e-4)
        np.testing.assert_allclose(dr, dr0, rtol=1e-9)


def test_spacecraft_zero_function_and_derivative_two_arrays():
    """Two different arrays (the product rule over both), and ``s = 0`` where ``N`` has its 1/s."""
    sc = Spacecraft(30.0, ((ARRAYS[1], 1.0), (ARRAYS[2], 2.0)))
    s = np.concatenate([S, [0j]])
    f, df = zero_function_and_derivative(sc, s)
    f0 = sc.zero_function(s, "none")
    # s = 0 is a root: there both are round-off of the same cancellation
    np.testing.assert_allclose(f, f0, rtol=1e-13, atol=1e-15 * np.abs(f0).max())
    df0 = numerical_derivative(lambda z: sc.zero_function(z, "none"), s, 1e-4)
    # s = 0 is a double root (the rigid rotation, f ~ s^2): there f' is 0 up to round-off
    np.testing.assert_allclose(df, df0, rtol=1e-9, atol=1e-15 * np.abs(df0).max())
    assert np.all(np.isfinite(df))


def test_continuation_with_the_derivative_finds_the_analytic_roots_in_fewer_calls():
    """z^2 = 1 + p: roots +-sqrt(1 + p); given f' the Newton steps take one call each."""
    calls = {"f": 0, "fdf": 0}

    def f(z, p):
        calls["f"] += 1
        return z**2 - (1.0 + p)

    def fdf(z, p):
        calls["fdf"] += 1
        return z**2 - (1.0 + p), 2 * z

    p = np.linspace(0.0, 3.0, 13)
    plain = continue_roots(f, np.array([1.0, -1.0]), p, scale=1.0)
    n_plain = calls["f"]
    calls["f"] = 0
    exact = continue_roots(f, np.array([1.0, -1.0]), p, scale=1.0, fdf=fdf)
    want = np.stack([np.sqrt(1 + p), -np.sqrt(1 + p)], axis=1)
    np.testing.assert_allclose(exact.roots, want, rtol=1e-13)
    np.testing.assert_allclose(plain.roots, want, rtol=1e-13)
    assert calls["f"] == 0 and 0 < calls["fdf"] < n_plain / 3


def _by_differences_none(s: Spacecraft, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The old path: the function and its 4-point difference (the study's own step)."""
    h = 1e-6 * math.pi / s.transit_time_s

    def g(w: np.ndarray) -> np.ndarray:
        return s.zero_function(w, "none")

    return g(z), numerical_derivative(g, z, h)


@pytest.fixture(scope="module")
def hermes_b():
    from flexdyn.app.vehicle.load import embedded_path, load_vehicle

    return load_vehicle(embedded_path("hermes")).require_arrays().spacecraft("B")


@pytest.mark.parametrize(
    "dampers",
    [
        [0.02, 0.1, 0.3],  # below critical: the bounded search for the best damper
        pytest.param([0.3, 1.0, 3.0], marks=pytest.mark.slow),  # through critical (8 s old)
    ],
)
def test_damper_study_exact_equals_the_difference_path(monkeypatch, hermes_b, dampers):
    """The study on the exact derivative and on the 4-point difference (the old path) gives
    the same roots, best damper and critical flag."""
    exact = damper_study(hermes_b, dampers, n_modes=2)
    monkeypatch.setattr(passive, "zero_function_and_derivative", _by_differences_none)
    with np.errstate(over="ignore", invalid="ignore"):  # its difference steps overflow here
        old = damper_study(hermes_b, dampers, n_modes=2)
    np.testing.assert_allclose(exact.roots, old.roots, rtol=1e-12)
    assert exact.critical == old.critical
    assert exact.best_damper_nms_rad == pytest.approx(old.best_damper_nms_rad, rel=1e-6)
    assert exact.best_damping_ratio == pytest.approx(old.best_damping_ratio, rel=1e-9)


def _characteristic_by_differences(m, z, scale):
    """The old path of ``track_modes``: ``G`` and its 4-point difference."""
    return m.characteristic(z, scale), m.characteristic_derivative(z, scale)


@pytest.mark.parametrize("law", ["gain", "filter and delay"])
def test_characteristic_derivative_against_the_difference(hermes_b, law):
    """``G`` and ``dG/ds`` of the modified spacecraft (product rule over the closed forms)
    against ``characteristic`` and its own 4-point ``characteristic_derivative``."""
    import control

    from flexdyn.control.spacecraft.feedback import Accelerometer, FeedbackLaw, ModifiedSpacecraft
    from flexdyn.control.spacecraft.modification import _characteristic_and_derivative

    arr = hermes_b.appendages[0][0]
    acc = Accelerometer(arr.width_m / 2, 0.8 * arr.length_m)
    k = (
        FeedbackLaw(40.0)
        if law == "gain"
        else FeedbackLaw.from_lti(control.tf([1.0], [0.2, 1.0]), gain_kg_m=-25.0, delay_s=0.3)
    )
    m = ModifiedSpacecraft(hermes_b, acc, k)
    g, dg = _characteristic_and_derivative(m, S, "right")
    np.testing.assert_allclose(g, m.characteristic(S, "right"), rtol=1e-12)
    np.testing.assert_allclose(dg, m.characteristic_derivative(S, "right"), rtol=1e-8)


def test_track_modes_exact_equals_the_difference_path(monkeypatch, hermes_b):
    """The tracked roots with the exact derivative equal the old difference path's."""
    from flexdyn.control.spacecraft import modification
    from flexdyn.control.spacecraft.feedback import Accelerometer, FeedbackLaw, ModifiedSpacecraft

    arr = hermes_b.appendages[0][0]
    m = ModifiedSpacecraft(
        hermes_b, Accelerometer(arr.width_m / 2, arr.length_m), FeedbackLaw.delayed(0.0, 1.0)
    )
    gains = [-30.0, -10.0, 10.0, 40.0, 80.0]
    exact = modification.track_modes(m, gains, n_modes=3)
    monkeypatch.setattr(
        modification, "_characteristic_and_derivative", _characteristic_by_differences
    )
    old = modification.track_modes(m, gains, n_modes=3)
    np.testing.assert_allclose(exact.roots, old.roots, rtol=1e-11)

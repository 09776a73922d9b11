"""Certified means certified (issue 18): counts, tracks and verdicts where the numerics are hard.

Each test names the reproducer it guards and checks it against something
independent: a closed form, the finite-element array model of
``membrane_fe`` (which shares no code with the exact model), or a law.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.spacecraft.feedback import Accelerometer, FeedbackLaw, ModifiedSpacecraft
from flexdyn.control.spacecraft.modification import rhp_count, track_modes
from flexdyn.exceptions import ContourError, ConvergenceError
from flexdyn.numerics.continuation import continue_roots
from flexdyn.numerics.contour import (
    Rectangle,
    argument_count,
    half_plane_count,
    roots_in_disc,
    winding,
)
from flexdyn.numerics.roots import newton

from . import membrane_fe

LBF_S2 = 4.4482216152605  # kg m per lbf s^2
FLUTTER_KG_M = 217.547  # the flutter onset, tip-corner accelerometer, case A, no delay


@pytest.fixture(scope="module")
def craft():
    d = load_vehicle(embedded_path("hermes")).require_arrays()
    sc = d.spacecraft("A")
    return sc, Accelerometer(*d.accelerometer_xy_m)


def _fe_root(sc, acc, k, z0, n_elem=24):
    """Newton on the independent FE model's closed-loop characteristic from ``z0``."""
    arr = sc.appendages[0][0]

    def g(z):
        return np.array(
            [
                membrane_fe.closed_loop_char(
                    arr, sc.hub_inertia_kg_m2, 2, acc.x_m, k, 0.0, zi, n_elem
                )
                for zi in np.atleast_1d(z)
            ]
        )

    return complex(newton(g, np.array([z0]), h=1e-6, tol=1e-11)[0])


# ---------------------------------------------------------------- item 1: the argument principle
def test_two_roots_just_outside_an_edge_are_not_counted():
    """Two zeros 1e-9 outside an edge, 1e-7 apart (far closer than one initial sample step):
    a fixed-step phase walk aliases their two half-turns; the certified count does not."""
    r1, r2 = 1.1 + 3.3j, 1.1 + (3.3 + 1e-7) * 1j

    def f(z):
        return (z - r1) * (z - r2) * np.exp(0.3 * z)

    assert winding(f, Rectangle(-1, 1.1 - 1e-9, 0, 10)).count == 0
    w = winding(f, Rectangle(-1, 1.1 + 1e-9, 0, 10))
    assert w.count == 2 and abs(w.quadrature - 2) < w.margin


def test_root_on_the_contour_is_refused_with_its_place():
    with pytest.raises(ContourError) as info:
        argument_count(lambda z: z - (0.5 + 1j), Rectangle(-1, 0.5, 0, 2))
    assert abs(info.value.z - (0.5 + 1j)) < 1e-6


def test_axis_roots_are_counted_apart():
    """cosh(z)(z - 1)(z - 0.2 - 5j)(z - 0.2 + 5j): axis zeros j(n + 1/2)pi, one divergent, one pair."""

    def f(z):
        return np.cosh(z) * (z - 1) * (z - 0.2 - 5j) * (z - 0.2 + 5j)

    c = half_plane_count(f, re_max=2, im_max=12, band=1e-9)
    assert (c.upper, c.real, c.on_axis, c.total) == (1, 1, 4, 3)


def test_flutter_reproducer_count_is_zero_with_all_roots_on_the_axis(craft):
    """K = 48.8 lbf s^2 (217.07 kg m), below flutter at 217.547: every root lies on the axis, so the
    certified right-half-plane count is 0 (it was 1 with edge/64 sampling), at any height."""
    sc, acc = craft
    ms = ModifiedSpacecraft(sc, acc, FeedbackLaw.constant(48.8 * LBF_S2))
    w_next = sc.modes("unconstrained", n=6).omega_rad_s[-1]
    tr = track_modes(ms.with_law(FeedbackLaw()), [48.8 * LBF_S2], n_modes=5)
    assert np.all(tr.status == "neutral")
    top = 0.5 * (float(np.max(np.abs(tr.roots))) + float(w_next))
    c = rhp_count(ms, re_max=3.0, im_max=top)
    assert c.total == 0 and c.on_axis >= 5
    for im_max in (29.0, 35.0):  # ran 15 minutes before
        assert rhp_count(ms, re_max=3.0, im_max=im_max).total == 0


# ---------------------------------------------------------------- item 2: through branch points
def test_disc_roots_by_moments():
    r = roots_in_disc(lambda z: (z - 0.3j) * (z - 0.3j - 1e-7) * np.cos(z), 0.3j, 0.5)
    np.testing.assert_allclose(np.sort_complex(r), [0.3j, 0.3j + 1e-7], atol=1e-9)


def test_square_root_branch_point_is_crossed():
    """z^2 = p - 1: two real roots meet at p = 1 and leave as +-j sqrt(p - 1) (Puiseux)."""
    res = continue_roots(
        lambda z, p: z**2 - (1 - p) + 0 * z, np.array([1.0, -1.0]), np.linspace(0, 2, 9), scale=1.0
    )
    np.testing.assert_allclose(np.sort(np.abs(res.roots[-1])), [1.0, 1.0], rtol=1e-10)
    assert abs(res.roots[-1].real).max() < 1e-10 and res.branch_points


def test_tracking_through_flutter_matches_the_fe_model(craft):
    """The default gain range plus 30 % beyond flutter, 50 gains: tracked without stalling (it raised
    ConvergenceError at 50 and 60 lbf s^2); beyond 217.547 modes 1 and 2 form a pair +-a + jb, and
    the FE model with the same feedback finds the same roots."""
    sc, acc = craft
    gains = np.linspace(-88.96, 1.3 * FLUTTER_KG_M, 50)
    tr = track_modes(ModifiedSpacecraft(sc, acc, FeedbackLaw()), gains, n_modes=5)
    below, above = gains < FLUTTER_KG_M - 0.01, gains > FLUTTER_KG_M + 0.01
    assert np.all(tr.status[below] == "neutral")
    pair = tr.roots[above][:, :2]
    np.testing.assert_allclose(pair[:, 0].imag, pair[:, 1].imag, rtol=1e-9)
    np.testing.assert_allclose(pair[:, 0].real, -pair[:, 1].real, atol=1e-12)
    assert np.all(np.sum(tr.status[above] == "flutter", axis=1) >= 1)
    k = int(np.flatnonzero(above)[-1])
    for z in tr.roots[k, :3]:
        assert abs(_fe_root(sc, acc, gains[k], z) - z) < 1e-7 * abs(z)
    for kk in (int(np.flatnonzero(above)[0]), k):  # the count agrees with the tracked set
        ms = ModifiedSpacecraft(sc, acc, FeedbackLaw.constant(gains[kk]))
        top = 0.5 * (np.abs(tr.roots[kk, 4]) + sc.modes("unconstrained", n=6).omega_rad_s[5])
        assert rhp_count(ms, re_max=3.0, im_max=float(top)).total == 2 * int(tr.unstable[kk].sum())


def test_flutter_onset_gain_against_the_fe_model(craft):
    """The double root (flutter onset) located by bisection on the tracked pair agrees with the
    issue's 217.547 kg m, and the FE model's roots split across it the same way."""
    sc, acc = craft
    ms = ModifiedSpacecraft(sc, acc, FeedbackLaw())
    lo, hi = 210.0, 225.0
    for _ in range(16):  # 15 / 2^16 = 2.3e-4 kg m wide, inside the 1e-3 asked (30 took 2x)
        mid = 0.5 * (lo + hi)
        tr = track_modes(ms, [mid], n_modes=2)
        lo, hi = (mid, hi) if np.all(tr.status[0] == "neutral") else (lo, mid)
    assert hi == pytest.approx(FLUTTER_KG_M, abs=1e-3)
    z_fe = _fe_root(sc, acc, hi + 5.0, track_modes(ms, [hi + 5.0], n_modes=1).roots[0, 0])
    assert abs(z_fe.real) > 1e-2  # the FE model has left the axis too


# ---------------------------------------------------------------- item 3: divergence
def test_divergence_root_is_real_and_unstable(craft):
    """K = -49 lbf s^2, beyond -I/x_t: mode 1 has gone through s = 0; the true root is s = +0.1305,
    found by the FE model and counted as one real right-half-plane root."""
    sc, acc = craft
    k = -49 * LBF_S2
    assert k < -sc.rigid_inertia_kg_m2 / acc.x_m
    tr = track_modes(ModifiedSpacecraft(sc, acc, FeedbackLaw()), [k, -100.0], n_modes=3)
    z = tr.roots[0, 0]
    assert tr.status[0, 0] == "divergence" and z.imag == 0
    assert z.real == pytest.approx(0.1305, abs=5e-5)
    assert _fe_root(sc, acc, k, z) == pytest.approx(z, rel=1e-7)
    assert tr.status[1, 0] == "neutral"
    c = rhp_count(ModifiedSpacecraft(sc, acc, FeedbackLaw.constant(k)), re_max=2.0, im_max=12.0)
    assert c.real == 1 and c.upper == int(tr.unstable[0, 1:].sum())


def test_divergence_gain_is_minus_i_over_x(craft):
    """The divergence gain is -I/x_t exactly: the static inertance I + x K vanishes."""
    sc, acc = craft
    k_div = -sc.rigid_inertia_kg_m2 / acc.x_m
    tr = track_modes(
        ModifiedSpacecraft(sc, acc, FeedbackLaw()), [1.001 * k_div, 0.999 * k_div], n_modes=1
    )
    assert list(tr.status[:, 0]) == ["divergence", "neutral"]
    assert abs(tr.roots[0, 0]) < 0.05 and abs(tr.roots[1, 0]) < 0.05


# ---------------------------------------------------------------- item 4: verdict at the true gain
def test_autopilot_verdict_is_the_pole_at_gain_one(booster):
    """psi11 = psi12 = +20 %: the closed-loop pole at gain 1 has Re = +7.1e-6, so the branch is not
    stable at nominal, and its (single) crossing gain lies just below 1."""
    from flexdyn.control.autopilot import PitchLoop
    from flexdyn.control.bending_stability import bending_branches
    from flexdyn.sensing.modal_errors import error_coefficients

    psi = booster.require_modes().slopes_at(np.asarray(booster.stations_m))
    err = np.zeros_like(psi)
    err[0, :] = 0.2
    a = error_coefficients(psi, psi * (1 + err)).a
    loop = PitchLoop(booster.autopilot, tuple(float(x) for x in a))
    poles = loop.closed_loop_poles()
    b1 = bending_branches(loop.root_locus())[0]
    assert not loop.is_stable() and not b1.stable_at_nominal
    assert b1.real_at_nominal == pytest.approx(float(np.max(poles.real)), rel=1e-6)
    assert b1.real_at_nominal == pytest.approx(7.1e-6, abs=2e-7)
    assert len(b1.crossing_gains) == 1 and 0.999 < b1.crossing_gains[0] < 1.0


# ---------------------------------------------------------------- item 5: results that agree
def test_truncation_error_falls_as_n_cubed_damped_case(craft):
    """Case C (tip damper): the complex-residue expansion's error falls with N (it stayed at 2.1e-2
    with real gains), and at a fixed complex s like N^-3."""
    d = load_vehicle(embedded_path("hermes")).require_arrays()
    sc = d.spacecraft("C")
    c = sc.modes("constrained", n=80)
    w = np.linspace(0.01, 0.9 * c.omega_rad_s[0], 100)
    err = sc.truncation_error(c, [1, 2, 5, 20], w)
    assert np.all(np.diff(err) < 0) and err[0] < 1e-3
    s = np.array([0.3 + 0.5j, -0.05 + 2.0j])
    e = [np.abs(x) for x in sc.truncation_error_at(c, [10, 20, 40, 80], s)]
    slopes = np.log2(np.asarray(e[:-1]) / np.asarray(e[1:]))
    np.testing.assert_allclose(slopes, 3.0, atol=0.25)


def test_undamped_constrained_shapes_are_real(craft):
    """Hub held, undamped: the shape is real (the report plotted the real part of an imaginary one)."""
    sc, _ = craft
    c = sc.modes("constrained", n=3)
    y = np.linspace(0, sc.appendages[0][0].length_m, 51)
    for k in range(3):
        shape = sc.mode_shape("constrained", c.roots[k], y)
        assert np.max(np.abs(shape.imag)) < 1e-12
        assert np.max(shape.real) == pytest.approx(1.0, abs=5e-3)
        ref = np.sin(c.w_star[k] * y / y[-1])
        ref = ref / np.max(np.abs(np.sin(c.w_star[k] * np.linspace(0, 1, 257))))
        np.testing.assert_allclose(shape.real * np.sign(shape.real @ ref), ref, atol=1e-10)


def test_rhp_count_refuses_when_it_cannot_certify(craft):
    sc, acc = craft
    ms = ModifiedSpacecraft(sc, acc, FeedbackLaw.constant(10.0))
    with pytest.raises(ConvergenceError):
        half_plane_count(
            lambda z: ms.characteristic(z, "right") * np.nan, re_max=1.0, im_max=2.0, band=1e-9
        )
    # undamped, no delay: the loop is conservative, every root on the axis, none unstable
    c = rhp_count(ms, re_max=1.0, im_max=2.0)
    assert c.total == 0 and c.on_axis == 1


# ---------------------------------------------------------------- item 6: where numerics gave up
def test_delay_margin_says_when_it_depends_on_the_band():
    """Constant-gain acceleration feedback never rolls off: the margin shrank from 9.7 ms to 23 us
    as the band grew, unflagged. It is now flagged; with a second-order roll-off it converges and
    does not depend on the band."""
    import control

    from flexdyn.control.spacecraft.modification import delay_margin

    d = load_vehicle(embedded_path("hermes")).require_arrays()
    sc, acc = d.spacecraft("C"), Accelerometer(*d.accelerometer_xy_m)
    raw = ModifiedSpacecraft(sc, acc, FeedbackLaw.constant(20.0))
    assert not delay_margin(raw).converged
    lp = control.tf([1.0], [0.5, 1.0]) ** 2
    rolled = ModifiedSpacecraft(sc, acc, FeedbackLaw.from_lti(lp, gain_kg_m=20.0))
    a, b = delay_margin(rolled), delay_margin(rolled, omega_max_rad_s=150.0)
    assert a.converged and b.converged
    assert a.delay_s == pytest.approx(b.delay_s, rel=1e-9)
    at = rolled.with_law(FeedbackLaw.from_lti(lp, gain_kg_m=20.0, delay_s=a.delay_s))
    g = at.characteristic(np.array([1j * a.omega_rad_s]))
    assert abs(g[0]) < 1e-8 * abs(at.characteristic(np.array([1.01j * a.omega_rad_s]))[0])


def test_over_critical_tip_damper_against_the_fe_pencil():
    """c't = 3 N m s/rad, beyond critical (1.38): mode 1 is two real roots; modes() gives both,
    certified, and each is an eigenvalue of the FE model's quadratic pencil (it failed or hung)."""
    from dataclasses import replace

    from scipy.linalg import eig

    d = load_vehicle(embedded_path("hermes")).require_arrays()
    sc0 = d.spacecraft("C")
    arr = replace(sc0.appendages[0][0], tip_damper_nms_rad=3.0)
    sc = replace(sc0, appendages=((arr, 2),))
    u = sc.modes("unconstrained", n=4)
    assert u.certified and u.overdamped.tolist() == [True, False, False, False]
    assert u.damping_ratio[0] > 1 and np.all(u.damping_ratio[1:] < 1)
    r1, r2 = u.roots[0], u.mates[0]
    assert r1.imag == 0 and r2.imag == 0 and r2.real < r1.real < 0
    m, cm, kk = membrane_fe.assemble(arr, 24)
    m = m.copy()
    m[0, 0] += 12.0 / arr.width_m**2 * sc.hub_inertia_kg_m2 / 2
    n = m.shape[0]
    ev = eig(
        np.block([[np.zeros((n, n)), np.eye(n)], [-kk, -cm]]),
        np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), m]]),
        right=False,
    )
    for z in (r1, r2, *u.roots[1:]):
        assert np.min(np.abs(ev - z)) < 1e-7 * abs(z)

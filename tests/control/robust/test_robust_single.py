"""The exact margin of one real parameter (``control/robust/single.py``).

* the LOX slosh mass +-30 % at 80 s: stable up to the model's cap (the mass reaching 0), and
  the output says so instead of an upper bound; checked by an eigenvalue sweep of the directly
  built loop over masses in (0, 12 000] kg (no LFT, no mu);
* one bending frequency: the exact margin is the first crossing, verified by the directly
  built loop at 0.99 and 1.01 of it, and an eigenvalue sweep of the LFT finds no earlier one;
* the attitude gain alone: the classical gain margin (the Nyquist plot's phase crossings,
  found apart in ``test_robust_margin.classical_gain_factors``) to 1e-8, no gap;
* a 2 x 2 textbook LFT whose boundary is an imaginary pair, a pole at 0, or ill-posedness,
  each in closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec, robust_margin
from flexdyn.control.robust.lft import build_lft, direct_loop
from flexdyn.control.robust.single import single_parameter_margin
from flexdyn.control.robust.uncertain import resolve


@pytest.fixture(scope="module")
def flight():
    v = load_vehicle(embedded_path("booster_flight")).launch
    return v, frozen_points(v.schedule, [80.0])[0]


def test_lox_slosh_mass_is_stable_up_to_the_cap(flight):
    v, pt = flight
    m = robust_margin(v, pt, [UncertainSpec("flight.slosh[1].mass", 30)], worst_case=False)
    m0 = pt.slosh[0].mass_kg
    assert m.lower == pytest.approx(1 / 0.3, rel=1e-12)  # the mass reaches 0 at d = -1/0.3
    assert m.capped and m.stable_to_cap and m.certified and not m.verified
    out = m.to_dict()["stability_margin"]
    assert out["upper"] is None and out["stable_to_cap"] is True
    assert "stable up to the model's cap" in out["upper_side"]
    assert "cap" in str(m)
    w = v.weights(pt)
    for mass in np.linspace(0.0, 2 * m0, 9)[1:]:  # (0, 12 000] kg
        assert direct_loop(v, pt, {"flight.slosh[1].mass": float(mass)}, w).is_stable()


def test_one_frequency_first_crossing_is_verified(flight):
    v, pt = flight
    m = robust_margin(v, pt, [UncertainSpec("flight.frequencies[1]", 5)], worst_case=False)
    assert m.verified and m.certified and not m.stable_to_cap
    assert m.gap == pytest.approx(0.0, abs=1e-7)
    lft = build_lft(v, pt, m.params)
    g = np.linspace(-0.999 * m.lower, 0.999 * m.lower, 401)
    assert all(lft.is_stable([x]) for x in g)  # no earlier crossing on either side
    # the crossing's frequency is a closed-loop pole's at the destabilising value
    ((key, val),) = m.destabilizing.items()
    poles = direct_loop(v, pt, {key: val}).closed_loop_poles()
    near = poles[np.argmin(np.abs(poles.real))]
    assert abs(near.imag) == pytest.approx(m.frequency_rad_s, rel=1e-3)


def test_gain_alone_is_the_classical_gain_margin(flight):
    from tests.control.robust.test_robust_margin import classical_gain_factors

    v, pt = flight
    m = robust_margin(v, pt, [UncertainSpec("flight.attitude_gain", 20)], worst_case=False)
    factors = classical_gain_factors(v.loop(pt))
    low = max(f for f in factors if f < 1)
    high = min((f for f in factors if f > 1), default=np.inf)
    classical = min((1 - low) / 0.2, (high - 1) / 0.2)
    assert m.lower == pytest.approx(classical, rel=1e-8)
    assert m.lower <= m.upper * (1 + 1e-12)


def test_textbook_boundaries():
    # x' = [[-1, 1], [-4 d, -2]] x: characteristic s^2 + 3 s + 2 + 4 d, stable iff d > -0.5;
    # as an LFT A + B d C with B = [0, -4]^T, C = [1, 0]: the pole at 0 at d = -0.5
    a = np.array([[-1.0, 1.0], [0.0, -2.0]])
    b, c, z = np.array([[0.0], [-4.0]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))
    s = single_parameter_margin(a, b, c, z)
    assert (s.kind, s.negative) == ("pole at 0", pytest.approx(-0.5, rel=1e-12))
    assert s.positive > 1e6 and s.margin == pytest.approx(0.5)  # none (round-off only)
    # x'' + (1 - d) x' + x = 0: damping 1 - d crosses 0 at d = 1 (a pair at +-j)
    a = np.array([[0.0, 1.0], [-1.0, -1.0]])
    b, c = np.array([[0.0], [1.0]]), np.array([[0.0, 1.0]])
    s = single_parameter_margin(a, b, c, z)
    assert s.kind == "imaginary pair" and s.positive == pytest.approx(1.0, rel=1e-10)
    assert s.negative == -np.inf
    # with D = 0.8: the feedback d / (1 - 0.8 d) reaches 1 at d = 1 / 1.8, and the LFT is
    # ill-posed at d = 1.25 (beyond); a cap 0.3 below both: stable up to the cap
    s = single_parameter_margin(a, b, c, np.array([[0.8]]))
    assert s.positive == pytest.approx(1 / 1.8, rel=1e-10)
    s = single_parameter_margin(a, b, c, np.array([[0.8]]), cap=0.3)
    assert s.stable_to_cap and s.margin == 0.3 and s.kind == "cap"
    # ill-posed first: D = -2, the feedback d / (1 + 2 d) runs to -inf (the damping to +inf)
    # as d falls to -0.5, where I - D d is singular; it reaches 1 only at d = -1, beyond
    s = single_parameter_margin(a, b, c, np.array([[-2.0]]))
    assert s.negative == pytest.approx(-0.5, rel=1e-10) and s.kind == "ill-posed"


def test_resolves_only_one_real_parameter(flight):
    v, pt = flight
    params = resolve(v, pt, [UncertainSpec("flight.slosh[2].mass", 30)])
    lft = build_lft(v, pt, params)
    s = single_parameter_margin(lft.A, lft.B, lft.C, lft.D, params[0].max_scale())
    assert s.stable_to_cap


def test_many_states_take_the_sylvester_path():
    """41 decoupled stable states added to the damping example (above 40 states the
    Kronecker sum is solved column by column): the same boundary, d = 1."""
    import scipy.linalg

    a = scipy.linalg.block_diag([[0.0, 1.0], [-1.0, -1.0]], -np.diag(np.arange(1.0, 42.0)))
    b = np.zeros((43, 1))
    b[1, 0] = 1.0
    c = np.zeros((1, 43))
    c[0, 1] = 1.0
    s = single_parameter_margin(a, b, c, np.zeros((1, 1)))
    assert s.kind == "imaginary pair" and s.positive == pytest.approx(1.0, rel=1e-9)


def test_first_crossing_along_a_direction_finds_a_narrow_window(flight):
    """Gain and bending 1 at 80 s along the direction (0, -1): the window of instability
    between about -3.78 and -5, which a coarse scan of t can step over; the exact crossing
    agrees with bisection on the LFT's eigenvalues started inside the window."""
    from flexdyn.control.robust.single import first_crossing

    v, pt = flight
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.frequencies[1]", 5)]
    lft = build_lft(v, pt, resolve(v, pt, specs))
    u = np.array([0.0, -1.0])
    t = first_crossing(lft.A, lft.B, lft.C, lft.D, lft.delta(u))
    assert not lft.is_stable(4.0 * u) and lft.is_stable(5.2 * u)  # the window
    lo, hi = 0.0, 4.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if lft.is_stable(mid * u) else (lo, mid)
    assert t == pytest.approx(hi, rel=1e-9)

"""The worst-case gain's skewed-mu upper bound against closed forms, and on the vehicle."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.control.robust.mu import Block
from flexdyn.control.robust.worstcase import skewed_mu_gain


def _oscillator(w0: float, z0: float, r: float):
    """1 / (s^2 + 2 zeta w0 s + w0^2), zeta = z0 + r d, |d| <= 1, as an LFT (z = x', w = d z)."""
    a = np.array([[0.0, 1.0], [-(w0**2), -2 * w0 * z0]])
    b = np.array([[0.0], [-2 * w0 * r]])
    c = np.array([[0.0, 1.0]])
    z = np.zeros((1, 1))
    return a, b, c, z, np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), z, z


def test_second_order_worst_damping_closed_form():
    """sup over the box of the peak is at the smallest damping: 1 / (2 zeta sqrt(1 - zeta^2) w0^2)
    (2.5031 for w0 = 2, zeta in [0.05, 0.15]); the bound is above it, within 3 %, and proved
    between frequency points."""
    w0, z0, r = 2.0, 0.1, 0.05
    zm = z0 - r
    exact = 1 / (2 * zm * np.sqrt(1 - zm**2) * w0**2)
    sb = skewed_mu_gain(*_oscillator(w0, z0, r), [Block("real")])
    assert exact <= sb.upper <= 1.03 * exact
    assert sb.guaranteed
    assert sb.frequency_rad_s == pytest.approx(w0 * np.sqrt(1 - 2 * zm**2), rel=0.02)
    # a fine grid over the parameter, as a brute-force check of the closed form
    zs = np.linspace(z0 - r, z0 + r, 201)
    ws = np.linspace(0.01, 4, 4001)
    grid = max(np.max(1 / np.abs(w0**2 - ws**2 + 2j * z * w0 * ws)) for z in zs)
    assert grid == pytest.approx(exact, rel=1e-4)


def test_half_box_and_points_only():
    """The box scaled by 0.5 (zeta in [0.075, 0.125]): the bound follows, pointwise only."""
    w0, z0, r = 2.0, 0.1, 0.05
    zm = z0 - 0.5 * r
    exact = 1 / (2 * zm * np.sqrt(1 - zm**2) * w0**2)
    sb = skewed_mu_gain(*_oscillator(w0, z0, r), [Block("real")], scale=0.5, between=False)
    assert exact <= sb.upper <= 1.011 * exact
    assert not sb.guaranteed and "NOT" not in sb.how


def test_booster_worst_case_lower_upper_and_check():
    """booster_flight at 80 s, gain +-30 %, normal force +-10 %: the worst found is checked on
    the loop rebuilt with its values, and the pointwise upper bound lies above it."""
    from flexdyn.app.vehicle.load import embedded_path, load_vehicle
    from flexdyn.control.launch.schedule import frozen_points
    from flexdyn.control.robust.lft import build_lft, direct_wind
    from flexdyn.control.robust.uncertain import UncertainSpec, resolve
    from flexdyn.control.robust.worstcase import worst_case_gain

    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.normal_force", 10)]
    lft = build_lft(v, pt, resolve(v, pt, specs))
    wc = worst_case_gain(lft, check=lambda vals: direct_wind(v, pt, vals))
    for name in ("theta", "delta"):
        assert wc.verified[name] < 1e-8
        assert wc.nominal[name] <= wc.worst[name] <= wc.upper[name] <= 1.05 * wc.worst[name]
        assert not wc.upper_guaranteed[name]
    d = wc.to_dict()
    assert d["upper_bound"]["theta"] == wc.upper["theta"]


def test_a_delay_cover_that_does_not_hold_at_the_scale_proves_nothing():
    """A cover built to hold from the box scale 1.78 on says nothing at scale 1: no upper bound
    (robust_margin rebuilds it at the worst case's scale); the worst found is still there."""
    from flexdyn.app.vehicle.load import embedded_path, load_vehicle
    from flexdyn.control.launch.schedule import frozen_points
    from flexdyn.control.robust.lft import build_lft
    from flexdyn.control.robust.uncertain import UncertainSpec, resolve
    from flexdyn.control.robust.worstcase import worst_case_gain

    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.delay", lower=0.0099, upper=0.06)]
    lft = build_lft(v, pt, resolve(v, pt, specs), cover_from=1.78)
    wc = worst_case_gain(lft, scale=1.0)
    assert wc.upper == {} and wc.gap("theta") == float("inf")
    assert wc.worst["theta"] >= wc.nominal["theta"]
    assert wc.parameters["theta"]["flight.delay"] == pytest.approx(0.06)  # the most delay

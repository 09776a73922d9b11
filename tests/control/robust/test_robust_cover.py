"""The convex-hull certificate over a frequency interval (``control/robust/cover.py``).

* the polygon holds the arc ``1 / (jw - p)`` (checked against the polygon's convex hull,
  scipy's Qhull, at 2,001 points of the arc);
* where the hull test says a certificate proves ``mu <= b`` on an interval, the same
  scalings re-evaluated on the directly computed ``M(jw)`` (``certificate_value``, no hull)
  give at most ``b`` at 400 points inside it, next to a 0.4 %-damped slosh pole;
* it never proves a bound below a mu that a destabilising ``Delta`` shows (a law).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec
from flexdyn.control.robust.cover import (
    arc_polygon,
    covers_interval,
    interval_scalings,
    near_poles,
    vertices,
)
from flexdyn.control.robust.frequency import _modal
from flexdyn.control.robust.lft import build_lft
from flexdyn.control.robust.margin import regularised
from flexdyn.control.robust.mu import Block, certificate_value, mu_lower_bound
from flexdyn.control.robust.uncertain import resolve


@pytest.mark.parametrize(
    ("p", "w0", "w1"),
    [(-0.0156 + 3.7227j, 3.70, 3.73), (-0.0156 + 3.7227j, 3.0, 3.72), (-0.5 + 1j, 0.0, 4.0)],
)
def test_polygon_holds_the_arc(p, w0, w1):
    poly = arc_polygon(p, w0, w1)
    assert poly is not None
    hull = ConvexHull(np.column_stack([poly.real, poly.imag]))
    u = 1 / (1j * np.linspace(w0, w1, 2001) - p)
    pts = np.column_stack([u.real, u.imag, np.ones(u.size)])
    scale = float(np.max(np.abs(poly)))
    assert np.all(pts @ hull.equations.T <= 1e-9 * scale)


@pytest.fixture(scope="module")
def loop60():
    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [60.0])[0]
    specs = [
        UncertainSpec("flight.attitude_gain", 30),
        UncertainSpec("flight.normal_force", 10),
        UncertainSpec("flight.frequencies", 5),
    ]
    lft = build_lft(v, pt, resolve(v, pt, specs))
    a, b, c, d, blocks = regularised(lft, 0.02)
    return lft, (a, b, c, d), blocks


def _scaled(a, b, c, d, w0, w1, blocks, target):
    def m(w):
        return c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d

    lam, cv, ub = _modal(a, b, c)
    rho0 = np.linalg.norm(cv, axis=0) * np.linalg.norm(ub, axis=1)
    near = near_poles(lam, rho0, w0, w1, target)
    verts = vertices(lam, cv, ub, m(w0), m(w1), w0, w1, near)
    dd, gg = interval_scalings(verts, blocks, None, target)
    low = np.linalg.cholesky(dd)
    li = np.linalg.inv(low)
    gt = li @ gg @ li.conj().T
    gt = 0.5 * (gt + gt.conj().T)
    ev, q = np.linalg.eigh(gt)
    half = (q / np.sqrt(target**2 + ev**2)) @ q.conj().T
    left, right = low.conj().T @ cv, ub @ li.conj().T
    rho = np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=1)
    ends = [low.conj().T @ m(w) @ li.conj().T for w in (w0, w1)]
    ok = covers_interval(lam, left, right, rho, *ends, w0, w1, gt, half, target, near=near)
    return ok, dd, gg, m


def test_hull_certificate_holds_at_every_point_near_a_slosh_pole(loop60):
    _lft, (a, b, c, d), blocks = loop60
    w0, w1, target = 3.70712, 3.72266, 0.38  # the fuel slosh pole (zeta 0.0042) at 3.7227
    ok, dd, gg, m = _scaled(a, b, c, d, w0, w1, blocks, target)
    assert ok
    worst = max(certificate_value(m(w), dd, gg) for w in np.linspace(w0, w1, 400))
    assert worst <= target * (1 + 1e-9)


def test_hull_never_proves_less_than_a_destabilising_delta(loop60):
    lft, (a, b, c, d), blocks = loop60
    w = 0.165  # the rigid-body peak: a real Delta with det(I - M Delta) = 0 exists here
    lb, dl = mu_lower_bound(lft.response(w), [Block("real", r) for r in lft.repetitions.values()])
    assert dl is not None and lb > 0.3
    ok, *_ = _scaled(a, b, c, d, 0.16, 0.17, blocks, 0.95 * lb)
    assert not ok

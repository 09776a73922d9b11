"""The exact path for one real scalar entering once (``control.robust.scalar``).

Checked against results computed apart from it:

* the classical gain margins of python-control's ``stability_margins`` on the directly
  built open loop (``LaunchLoop.open_loop``, no LFT), refined by a bisection of that loop's
  closed-loop eigenvalues; both sides, and asymmetric ranges where either side binds;
* a bisection of the directly built loop's eigenvalues along the normal force;
* the frequencies where ``M(jw)`` is real against Brent's method on every sign change of
  ``Im M`` on a fine grid, for random lightly damped systems;
* a repeated scalar (a bending frequency enters twice), two parameters and a delay must
  not take the path.
"""

from __future__ import annotations

from dataclasses import replace

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec, resolve, robust_margin
from flexdyn.control.robust.lft import build_lft, direct_loop
from flexdyn.control.robust.scalar import real_frequencies, scalar_margin


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(embedded_path("booster_flight")).launch


def _point(v, t):
    return frozen_points(v.schedule, [t])[0]


def _factors(v, pt) -> tuple[float, float]:
    """The largest gain factor below 1 and the smallest above 1 at which the loop goes
    unstable: python-control's gain margins (every phase crossing) of the open loop, each
    refined by a bisection of the closed-loop eigenvalues of the loop times the factor
    (``stability_margins`` alone is good to about 2e-5 here: its polynomial phase
    crossings)."""
    loop = v.loop(pt)
    gm = np.atleast_1d(control.stability_margins(loop.open_loop, returnall=True)[0])
    gm = gm[np.isfinite(gm)]

    def unstable(f: float) -> bool:
        return bool(np.max(replace(loop, gain=f).closed_loop_poles().real) >= 0)

    def refine(g: float) -> float:
        a, b = (0.999 * g, 1.001 * g) if g > 1 else (1.001 * g, 0.999 * g)
        assert not unstable(a) and unstable(b)  # the classical value brackets the change
        for _ in range(60):
            mid = 0.5 * (a + b)
            a, b = (a, mid) if unstable(mid) else (mid, b)
        return b

    low = max((g for g in gm if g < 1), default=0.0)
    high = min((g for g in gm if g > 1), default=np.inf)
    return refine(low) if low > 0 else 0.0, refine(high) if np.isfinite(high) else np.inf


def _exact(v, pt, spec):
    params = resolve(v, pt, [spec])
    return params[0], scalar_margin(build_lft(v, pt, params), params[0].max_scale())


@pytest.mark.parametrize("t", [60.0, 100.0])
def test_gain_margin_both_sides_against_stability_margins(vehicle, t):
    pt = _point(vehicle, t)
    low, high = _factors(vehicle, pt)
    k0 = vehicle.law.gains_at(t)[0]
    p, ex = _exact(vehicle, pt, UncertainSpec("flight.attitude_gain", 20))
    assert ex is not None and ex.added == 0
    assert p.value(-ex.lower_side) == pytest.approx(k0 * low, rel=1e-9)
    assert p.value(ex.upper_side) == pytest.approx(k0 * high, rel=1e-9)
    # the margin of the box: the nearer side, in units of the 20 % range
    m = robust_margin(vehicle, pt, [UncertainSpec("flight.attitude_gain", 20)], worst_case=False)
    classical = min((1 - low) / 0.2, (high - 1) / 0.2)
    assert m.verified and m.certified and m.search.guaranteed
    assert m.lower == pytest.approx(classical, rel=1e-9)
    assert m.upper == pytest.approx(classical, rel=1e-9)
    assert m.gap <= 1e-9
    assert "exact" in m.search.how


@pytest.mark.parametrize(
    ("lo", "hi", "side"),
    [(0.6, 1.05, "lower"), (0.9, 1.5, "upper")],
)
def test_asymmetric_range_either_side(vehicle, lo, hi, side):
    """At 100 s both gain margins are finite (0.103 and 1.90 of K0); an asymmetric range
    reaches only one of them (``p = p0 + c d / (1 - e d)`` is bounded on the other side)."""
    t = 100.0
    pt = _point(vehicle, t)
    low, high = _factors(vehicle, pt)
    k0 = vehicle.law.gains_at(t)[0]
    spec = UncertainSpec("flight.attitude_gain", lower=lo * k0, upper=hi * k0)
    p, ex = _exact(vehicle, pt, spec)
    assert ex is not None
    m = robust_margin(vehicle, pt, [spec], worst_case=False)
    assert m.verified and m.gap <= 1e-9
    want = k0 * (low if side == "lower" else high)
    assert m.destabilizing["flight.attitude_gain"] == pytest.approx(want, rel=1e-8)
    if side == "lower":
        assert p.value(-ex.lower_side) == pytest.approx(want, rel=1e-9)
        assert ex.upper_side == np.inf
    else:
        assert p.value(ex.upper_side) == pytest.approx(want, rel=1e-9)
        assert ex.lower_side == np.inf


def test_normal_force_against_an_eigenvalue_bisection(vehicle):
    """The first normal force that destabilises the directly built loop, by a scan and a
    bisection of its eigenvalues (both sides up to 20 times the nominal and down to 0)."""
    pt = _point(vehicle, 80.0)
    p, ex = _exact(vehicle, pt, UncertainSpec("flight.normal_force", 10))
    assert ex is not None
    w = vehicle.weights(pt)

    def stable(n: float) -> bool:
        return direct_loop(vehicle, pt, {p.key: n}, w).is_stable()

    def first(values) -> float:
        prev = p.nominal
        for x in values:
            if not stable(float(x)):
                a, b = prev, float(x)
                for _ in range(36):
                    mid = 0.5 * (a + b)
                    a, b = (a, mid) if not stable(mid) else (mid, b)
                return b
            prev = float(x)
        return np.nan

    up = first(np.linspace(p.nominal, 20 * p.nominal, 100)[1:])
    down = first(np.linspace(p.nominal, 1e-3 * p.nominal, 40)[1:])
    assert p.value(ex.upper_side) == pytest.approx(up, rel=1e-7)
    assert np.isnan(down) and ex.lower_side == np.inf


def _random_stable(rng, n_modes: int):
    """A SISO system of lightly damped modes and a real pole (random, stable)."""
    blocks, n = [], 2 * n_modes + 1
    a = np.zeros((n, n))
    for k in range(n_modes):
        w0 = 10 ** rng.uniform(-1, 1.5)
        z = 10 ** rng.uniform(-3, -0.5)
        a[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [[0, 1], [-(w0**2), -2 * z * w0]]
        blocks.append(w0)
    a[-1, -1] = -(10 ** rng.uniform(-1, 1))
    t = rng.normal(size=(n, n))
    a = t @ a @ np.linalg.inv(t)
    return a, rng.normal(size=(n, 1)), rng.normal(size=(1, n))


def test_pencil_frequencies_against_brent_on_a_fine_grid():
    """Every sign change of ``Im M(jw)`` on a 200,000-point grid holds one of the pencil's
    frequencies and every pencil frequency is a root (the pencil alone, no check)."""
    rng = np.random.default_rng(11)
    for _ in range(6):
        a, b, c = _random_stable(rng, int(rng.integers(2, 6)))
        om, added = real_frequencies(a, b, c, check=False)
        assert added == 0 and om[0] == 0.0

        def im(w, a=a, b=b, c=c):
            return complex((c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b))[0, 0]).imag

        grid = np.geomspace(1e-4, 1e4, 200_000)
        lam, v = np.linalg.eig(a)
        res = (c @ v)[0] * np.linalg.solve(v, b)[:, 0]
        vals = np.imag((res / (1j * grid[:, None] - lam)).sum(axis=1))
        brent = [
            brentq(im, grid[k], grid[k + 1], xtol=1e-15)
            for k in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]
        ]
        inside = om[(om > 1e-4) & (om < 1e4)]
        assert len(inside) == len(brent)
        np.testing.assert_allclose(inside, brent, rtol=1e-9)


@pytest.mark.parametrize(
    "specs",
    [
        [UncertainSpec("flight.frequencies[1]", 5)],  # repeated twice (w^2)
        [UncertainSpec("flight.attitude_gain", 20), UncertainSpec("flight.normal_force", 10)],
        [UncertainSpec("flight.delay", lower=0.0099, upper=0.03)],  # a complex cover
    ],
)
def test_not_for_repeated_or_several_or_complex(vehicle, specs):
    pt = _point(vehicle, 80.0)
    params = resolve(vehicle, pt, specs)
    assert scalar_margin(build_lft(vehicle, pt, params)) is None


@pytest.mark.parametrize("key", ["flight.attitude_gain", "flight.normal_force"])
def test_two_exact_methods_written_apart_agree(vehicle, key):
    """The pencil of ``M(s) - M(-s)`` (``.scalar``) and the Kronecker sum's real eigenvalues
    (``.single``, written apart for a repeated scalar) give the same margin on a scalar
    entering once: the gain's to 1e-8 at three times, the normal force stable to its cap."""
    from flexdyn.control.robust.single import single_parameter_margin

    for pt in frozen_points(vehicle.schedule, [60.0, 80.0, 100.0]):
        spec = UncertainSpec(key, 30.0 if key.endswith("gain") else 10.0)
        p, ex = _exact(vehicle, pt, spec)
        assert ex is not None
        lft = build_lft(vehicle, pt, [p])
        other = single_parameter_margin(lft.A, lft.B, lft.C, lft.D, p.max_scale())
        if ex.search.bound > 0 and 1 / ex.search.bound < p.max_scale():
            assert not other.stable_to_cap
            assert other.margin == pytest.approx(1 / ex.search.bound, rel=1e-8)
        else:
            assert other.stable_to_cap and other.margin == pytest.approx(p.max_scale())

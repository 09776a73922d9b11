"""The delay as a complex cover: the cover proved, wired into the LFT, and the margin
against the classical delay margin (phase margin / crossover) computed apart."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust.delaycover import cover_check, cover_weight, delay_gap
from flexdyn.control.robust.lft import build_lft, direct_loop
from flexdyn.control.robust.uncertain import UncertainSpec, resolve


@pytest.fixture(scope="module")
def flight():
    v = load_vehicle(embedded_path("booster_flight")).launch
    return v, frozen_points(v.schedule, [80.0])[0]


def _w(num, den, w):
    s = 1j * np.asarray(w)
    return np.polyval(num, s) / np.polyval(den, s)


def test_cover_holds_pointwise_and_by_its_proof():
    """|W(jw)| >= |exp(-j w dtau) - 1| for every |dtau| <= rho, and at most 4 % above the
    largest such value; W_kappa / kappa covers every scaling k >= kappa (concavity)."""
    assert cover_check() > 0
    rng = np.random.default_rng(0)
    rho = 0.03
    w = np.geomspace(1e-3, 1e5, 20001)
    num, den = cover_weight(rho)
    mag = np.abs(_w(num, den, w))
    f = delay_gap(w * rho)
    assert np.all(mag >= f) and np.max(mag / f) < 1.04
    for dt in rng.uniform(-rho, rho, 50):
        assert np.all(np.abs(np.exp(-1j * w * dt) - 1) <= mag)
    # the scaled cover: kappa = 0.3, every k in [kappa, 10] and |dtau| <= k rho
    num, den = cover_weight(rho, 0.3)
    mag = np.abs(_w(num, den, w))
    for k in (0.3, 0.5, 1.0, 3.0, 10.0):
        assert np.all(delay_gap(w * k * rho) <= k * mag * (1 + 1e-12))


def test_cover_channel_reproduces_a_real_delay(flight):
    """Closing the LFT's delay channel with delta = (exp(-j w dtau) - 1) / W(jw) gives the wind
    response of the loop with the delay tau0 + dtau (exactly substituted), and |delta| <= 1."""
    v, pt = flight
    params = resolve(v, pt, [UncertainSpec("flight.delay", lower=0.005, upper=0.04)])
    lft = build_lft(v, pt, params)
    kappa, r = lft.cover
    num, den = cover_weight(r, kappa)
    for w, dt in ((0.7, 0.03), (3.0, -0.004), (12.0, 0.02)):
        n = lft.A.shape[0]
        res = np.linalg.solve(1j * w * np.eye(n) - lft.A, np.hstack([lft.B, lft.Bp]))
        m = lft.C @ res[:, :1] + lft.D
        mzp = lft.C @ res[:, 1:] + lft.Dzp
        mpw = lft.Cp @ res[:, :1] + lft.Dpw
        mpp = lft.Cp @ res[:, 1:]
        delta = (np.exp(-1j * w * dt) - 1) / _w(num, den, w)
        assert abs(delta) <= 1.0
        t_lft = mpp + mpw * delta / (1 - m * delta) @ mzp
        d = np.array([dt / (r if dt > 0 else 0.005)])
        a, b, c, dd = lft.closed_system(d)
        t_exact = c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + dd
        # the Pade approximants of tau0 and tau against the exact exp(-j w dtau)
        assert np.allclose(t_lft, t_exact, rtol=1e-6, atol=1e-9)


def _classical_delay_margin(v, pt) -> tuple[float, float]:
    """min over gain crossovers of (phase margin) / (crossover), the loop without its delay
    and the nominal delay as exp(-j w tau0): s and rad/s."""
    from scipy.optimize import brentq

    l0 = direct_loop(v, pt, {"flight.delay": 0.0})
    tau0 = v.law.delay_s
    w = np.geomspace(1e-2, 1e3, 100001)
    g = np.abs(l0.response(w)) - 1
    best = (np.inf, 0.0)
    for i in np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]:
        wc = brentq(lambda x: abs(l0.response(np.array([x]))[0]) - 1, w[i], w[i + 1], xtol=1e-14)
        ph = np.angle(l0.response(np.array([wc]))[0]) - wc * tau0
        best = min(best, (float(np.mod(ph + np.pi, 2 * np.pi) / wc), wc))
    return best


@pytest.mark.slow
def test_delay_margin_against_the_classical_delay_margin(flight):
    """Only the delay uncertain (its upper side 50 ms): the certified lower bound is at or
    below the classical margin, and the verified destabilising delay is at it."""
    from flexdyn.control.robust.margin import robust_margin

    v, pt = flight
    dm, wc = _classical_delay_margin(v, pt)
    tau0 = v.law.delay_s
    side = 0.05
    spec = [UncertainSpec("flight.delay", lower=tau0 - 1e-4, upper=tau0 + side)]
    m = robust_margin(v, pt, spec, worst_case=False, max_points=60, tolerance=0.05)
    assert m.verified
    assert m.upper == pytest.approx(dm / side, rel=1e-3)  # 16.35 (0.817 s more delay)
    assert m.frequency_rad_s == pytest.approx(wc, rel=0.01)
    assert 0.5 * dm / side < m.lower <= dm / side
    assert m.destabilizing["flight.delay"] == pytest.approx(tau0 + dm, rel=1e-3)

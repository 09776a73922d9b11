"""Butterworth filters: analog prototype, and discrete equivalents against it below Nyquist."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from flexdyn import InputError
from flexdyn.control.filters import Butterworth


@pytest.mark.parametrize("order", [1, 2, 3, 4, 6])
def test_analog_prototype(order):
    """|H|^2 = 1/(1 + (w/wc)^(2k)); poles on the circle; same as scipy.signal.butter."""
    f = Butterworth(order, 5.0)
    w = np.geomspace(0.05, 200, 60)
    np.testing.assert_allclose(
        np.abs(f.response(w)) ** 2, 1 / (1 + (w / 5.0) ** (2 * order)), rtol=1e-12
    )
    np.testing.assert_allclose(np.abs(f.poles), 5.0, rtol=1e-14)
    assert np.all(f.poles.real < 0)
    b, a = signal.butter(order, 5.0, analog=True)
    np.testing.assert_allclose(f.response(w), signal.freqs(b, a, w)[1], rtol=1e-10)
    np.testing.assert_allclose(f.to_control()(1j * w), f.response(w), rtol=1e-10)


@pytest.mark.parametrize("order", [1, 2, 3, 5])
def test_impulse_invariance_is_the_reports_stage_sum(order):
    """Appendix B: H(z) = T sum A_i/(1 - e^{s_i T} z^-1) (before the optional DC rescaling)."""
    f = Butterworth.from_time_constant(order, 0.2)
    dt = 0.25
    d = f.discrete(dt, "impulse", unit_dc=False)
    w = np.array([0.2, 1.0, 3.0, 9.0])
    ez = np.exp(1j * w * dt)
    ref = sum(
        dt * a / (1 - np.exp(p * dt) / ez) for a, p in zip(f.residues(), f.poles, strict=True)
    )
    np.testing.assert_allclose(d.response(w), ref, rtol=1e-12, atol=1e-15)
    # impulse response samples equal T h_a(kT)
    imp = d.filter(np.r_[1.0, np.zeros(20)])
    t = dt * np.arange(21)
    h_a = np.real(sum(a * np.exp(p * t) for a, p in zip(f.residues(), f.poles, strict=True)))
    np.testing.assert_allclose(imp, dt * h_a, atol=1e-12)


@pytest.mark.parametrize("method", ["bilinear", "impulse", "zoh"])
def test_discrete_matches_analog_below_nyquist(method):
    """Well below Nyquist (w T < 0.3) the magnitudes agree to a few percent; DC gain is 1."""
    f = Butterworth.from_time_constant(2, 0.2)
    dt = 0.05  # Nyquist 62.8 rad/s, cutoff 5 rad/s
    d = f.discrete(dt, method)
    w = np.linspace(0.01, 0.3 / dt, 40)
    assert d.dc_gain == pytest.approx(1.0, rel=1e-10)
    np.testing.assert_allclose(np.abs(d.response(w)), np.abs(f.response(w)), atol=0.04)
    if method == "bilinear":  # prewarped: exact -3 dB at the cutoff
        assert abs(d.response(np.array([5.0]))[0]) == pytest.approx(2**-0.5, rel=1e-12)
    step = d.filter(np.ones(400))
    assert step[-1] == pytest.approx(1.0, rel=1e-6)
    tf = d.to_control()
    np.testing.assert_allclose(tf(np.exp(1j * w[:5] * dt)), d.response(w[:5]), rtol=1e-9)


def test_filter_errors():
    with pytest.raises(InputError, match="order"):
        Butterworth(0, 1.0)
    with pytest.raises(InputError, match="Nyquist"):
        Butterworth(2, 20.0).discrete(0.25)
    with pytest.raises(InputError, match="method"):
        Butterworth(2, 1.0).discrete(0.25, "foo")  # type: ignore[arg-type]

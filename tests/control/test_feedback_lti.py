"""The user's own python-control system in the feedback law: continuous, discrete, MIMO."""

from __future__ import annotations

import control
import numpy as np
import pytest

import flexdyn
from flexdyn import FeedbackLaw, InputError

W = np.linspace(0.05, 25.0, 40)  # rad/s, below the 31.4 rad/s Nyquist frequency of dt = 0.1 s


def test_continuous_system_is_evaluated_at_s():
    h = control.tf([2.0], [1.0, 2.0])
    law = FeedbackLaw.from_lti(h, gain_kg_m=3.0, delay_s=0.2)
    expected = 3.0 * np.exp(-0.2j * W) * 2.0 / (1j * W + 2.0)
    np.testing.assert_allclose(law(1j * W), expected, rtol=1e-12)


def test_discrete_system_is_the_digital_response_times_the_hold():
    """H(e^{j w dt}) as python-control computes it for the discrete system, times the ZOH."""
    dt = 0.1
    hd = control.c2d(control.tf([2.0], [1.0, 2.0]), dt, "tustin")
    law = FeedbackLaw.from_lti(hd, gain_kg_m=1.5)
    digital = control.frequency_response(hd, W).complex.ravel()
    zoh = (1.0 - np.exp(-1j * W * dt)) / (1j * W * dt)
    np.testing.assert_allclose(law(1j * W), 1.5 * digital * zoh, rtol=1e-10)
    bare = FeedbackLaw.from_lti(hd, gain_kg_m=1.5, hold=False)
    np.testing.assert_allclose(bare(1j * W), 1.5 * digital, rtol=1e-10)
    assert law(0.0) == pytest.approx(1.5)  # the hold is 1 at s = 0, the filter has unit DC gain
    assert law.with_gain(3.0)(0.0) == pytest.approx(3.0)  # the gain changes, the hold stays


def test_discrete_law_not_evaluated_as_continuous():
    """The old fault: a discrete system taken for a continuous one (H(s) instead of H(e^{s dt}))."""
    hd = control.tf([0.5], [1.0, -0.5], 0.1)
    law = FeedbackLaw.from_lti(hd, hold=False)
    s = 1j * 3.0
    assert law(s) == pytest.approx(0.5 / (np.exp(s * 0.1) - 0.5))
    assert abs(law(s) - 0.5 / (s - 0.5)) > 0.1


@pytest.mark.parametrize(
    ("system", "message"),
    [
        (control.ss(-np.eye(2), np.eye(2), np.eye(2), 0), "2 inputs and 2 outputs"),
        (control.tf([1.0], [1.0, -0.5], True), "unspecified sample time"),
        ("1/(s+1)", "python-control LTI"),
        (np.array([1.0]), "python-control LTI"),
    ],
)
def test_systems_that_cannot_be_used_are_refused_with_a_message(system, message):
    with pytest.raises(InputError, match=message):
        FeedbackLaw.from_lti(system)


def test_mimo_system_one_channel_is_accepted():
    sys = control.ss(-np.eye(2), np.eye(2), np.eye(2), 0)
    law = FeedbackLaw.from_lti(sys[0, 0])
    assert law(1j) == pytest.approx(1.0 / (1j + 1.0))


def test_digital_filter_in_the_modified_spacecraft():
    """A discrete filter in the acceleration feedback gives the same modified inertance as the
    callable law written out by hand."""
    d = flexdyn.load_vehicle("hermes").arrays
    sc = d.spacecraft()
    tip = flexdyn.Accelerometer(d.array.width_m / 2, d.array.length_m)
    hd = control.c2d(control.tf([4.0], [1.0, 4.0]), 0.05, "zoh")
    law = FeedbackLaw.from_lti(hd, gain_kg_m=20.0)

    def by_hand(s):
        z = np.exp(s * 0.05)
        return 20.0 * hd(z) * (1 - np.exp(-s * 0.05)) / (s * 0.05)

    s = 1j * np.linspace(0.3, 10.0, 25)
    a = flexdyn.ModifiedSpacecraft(sc, tip, law).inertance(s)
    b = flexdyn.ModifiedSpacecraft(sc, tip, FeedbackLaw.from_callable(by_hand)).inertance(s)
    np.testing.assert_allclose(a, b, rtol=1e-10)

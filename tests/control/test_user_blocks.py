"""The pitch loop with the user's own filter and servo (python-control systems)."""

from __future__ import annotations

import control
import numpy as np
import pytest

import flexdyn
from flexdyn import InputError, PitchLoop

P = flexdyn.load_vehicle("booster").autopilot
A = (-0.05, 0.08)
W = np.logspace(-1, 2, 60)


def _by_formula(f_of_s, s_of_s, w, a=A, x=1.0):
    """L(jw) = x K_theta (1 + K_R s) F S [K_p1/s^2 + sum a_j D_j] evaluated term by term."""
    s = 1j * w
    plant = P.control_effectiveness / s**2
    for j in range(P.n_modes):
        wj, zj = P.omega_rad_s[j], P.damping_ratio[j]
        d = (P.force_coefficients[j] + P.inertia_coefficients[j] * s**2) / (
            s**2 + 2 * zj * wj * s + wj**2
        )
        plant = plant + a[j] * d
    return x * P.attitude_gain * (1 + P.rate_ratio_s * s) * f_of_s(s) * s_of_s(s) * plant


def test_default_blocks_given_explicitly_change_nothing():
    wf, ws = P.filter_break_rad_s, P.servo_break_rad_s
    ref = PitchLoop(P, A)
    own = PitchLoop(P, A, filter=control.tf([wf], [1, wf]), servo=control.ss(-ws, ws, 1.0, 0.0))
    np.testing.assert_allclose(own.response(W), ref.response(W), rtol=1e-12)
    np.testing.assert_allclose(
        np.sort_complex(own.closed_loop_poles()),
        np.sort_complex(ref.closed_loop_poles()),
        rtol=1e-10,
    )


def test_second_order_servo_and_filter_against_the_transfer_functions():
    servo = control.tf([900.0], [1.0, 2 * 0.6 * 30.0, 900.0])  # 30 rad/s, zeta 0.6 actuator
    filt = control.tf([1.0, 0.0, 12.0**2], [1.0, 2 * 0.5 * 12.0, 12.0**2]) * control.tf(
        [40.0], [1.0, 40.0]
    )  # a notch at 12 rad/s behind a first-order lag (strictly proper)
    loop = PitchLoop(P, A, gain=1.3, filter=filt, servo=servo)
    expected = _by_formula(lambda s: filt(s), lambda s: servo(s), W, x=1.3)
    np.testing.assert_allclose(loop.response(W), expected, rtol=1e-9)
    assert len(loop.state_names) == 3 + 2 + 2 + 2 * P.n_modes
    _, names = loop.open_loop_poles()
    assert names.count("filter") == 3 and names.count("servo") == 2
    # closed loop against python-control's feedback of the same open loop
    ol = loop.open_loop()
    cl = control.feedback(ol, 1)
    np.testing.assert_allclose(
        np.sort_complex(loop.closed_loop_poles()), np.sort_complex(cl.poles()), rtol=1e-8
    )
    locus = loop.root_locus(x_max=3.0)
    assert "servo" in locus.labels and locus.roots.shape[1] == len(loop.state_names)
    w, zeta = loop.rigid_body_mode()
    assert 0 < w < 5 and 0 < zeta < 1


@pytest.mark.parametrize(
    ("block", "message"),
    [
        (control.tf([1.0, 1.0], [1.0, 2.0]), "strictly proper"),
        (control.tf([1.0], [1.0, 0.5], 0.1), "discrete-time"),
        (control.ss(-np.eye(2), np.eye(2), np.eye(2), 0), "SISO"),
        (control.tf([2.0], [1.0]), "order 0"),
        ("40/(s+40)", "python-control system"),
    ],
)
def test_unusable_blocks_are_refused_with_a_message(block, message):
    with pytest.raises(InputError, match=message):
        PitchLoop(P, A, servo=block)
    with pytest.raises(InputError, match=message):
        PitchLoop(P, filter=block)

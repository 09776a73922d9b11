"""The event-stepped simulation against python-control's nlsys of the same discrete loop.

Same sampling instants, same quantised pulse widths and saturation, same sensor
delay (whole samples plus the interpolated fraction), same bilinear ACEA; the plant
advanced by ``scipy.linalg.expm`` there and by the closed-form modal blocks here.
The histories must agree to round-off (issue 14, item 4).
"""

from __future__ import annotations

import control
import numpy as np
import pytest

from flexdyn import AttitudeParameters, ModalPlant, SimulationSettings, load_vehicle, simulate
from flexdyn.exceptions import InputError
from flexdyn.sim.pwm_loop import pwm_loop_nlsys, thruster_input

PARAMS = AttitudeParameters(57.2958, 0.25, 2.5, 105.0, 10.0, 0.05, 127.0, 0.0542327)


@pytest.fixture(scope="module")
def plant():
    d = load_vehicle("hermes").arrays
    return ModalPlant.from_spacecraft(d.spacecraft("C"), 6, accel_xy_m=d.accelerometer_xy_m)


@pytest.mark.parametrize(
    "settings",
    [
        SimulationSettings(
            duration_s=600.0, pulse_start_s=1.0, pulse_width_s=0.5, pulse_spacing_s=5.0
        ),
        SimulationSettings(
            duration_s=300.0,
            pulse_start_s=0.5,
            pulse_width_s=1.25,
            n_pulses=2,
            pulse_spacing_s=20.0,
            pwm_levels=31,
            min_pulse_s=0.02,
            initial_attitude_rad=0.01,
        ),
    ],
    ids=["report", "coarse-quantiser"],
)
def test_histories_agree_to_round_off(plant, settings):
    res = simulate(plant, PARAMS, settings)
    sys = pwm_loop_nlsys(plant, PARAMS, settings)
    x0 = np.zeros(sys.nstates)
    x0[0] = settings.initial_attitude_rad
    out = control.input_output_response(
        sys, T=res.t_s, U=thruster_input(settings, plant, res.t_s.size), X0=x0
    )
    theta, cmd = out.outputs
    assert np.max(np.abs(theta - res.theta_rad)) <= 1e-9 * np.max(np.abs(res.theta_rad))
    assert np.max(np.abs(cmd - res.command_bits)) <= 1e-9 * np.max(np.abs(res.command_bits))
    assert np.max(np.abs(res.command_bits)) > PARAMS.pwm_max_bits / 127  # pulses were fired


@pytest.mark.parametrize("damping", [None, (0.0, 0.5, 1.0, 1.0001, 3.0, 0.9999)])
def test_propagator_against_expm(plant, damping):
    """Closed-form blocks against expm of the whole matrix: light, critical and over-damping."""
    from dataclasses import replace

    from scipy.linalg import expm

    if damping is not None:
        plant = replace(plant, damping_ratio=np.array(damping))
    a, b, _, _ = plant.matrices()
    n = a.shape[0]
    aug = np.zeros((n + 1, n + 1))
    aug[:n, :n], aug[:n, n] = a, b
    for h in (1e-9, 1e-4, 0.002, 0.25, 3.0):
        e = expm(aug * h)
        phi, gam = plant.propagator(h)
        np.testing.assert_allclose(phi, e[:n, :n], rtol=1e-12, atol=1e-14 * np.abs(e[:n, :n]).max())
        np.testing.assert_allclose(gam, e[:n, n], rtol=1e-10, atol=1e-14 * np.abs(e[:n, n]).max())


def test_settings_outside_the_exact_route_are_refused(plant):
    with pytest.raises(InputError, match="ground_gain_bits_per_mg"):
        pwm_loop_nlsys(plant, PARAMS, SimulationSettings(ground_gain_bits_per_mg=10.0))
    with pytest.raises(InputError, match="sample instants"):
        thruster_input(SimulationSettings(pulse_start_s=0.1), plant, 100)

"""Rational models of the exact six-DOF spacecraft: FRD, modal truncation, vector fitting (issue 12)."""

from __future__ import annotations

import control
import numpy as np
import pytest

from flexdyn import (
    InputError,
    ModalPort,
    Placement,
    PortAssembly,
    exact_frd,
    load_vehicle,
    modal_truncation,
    spatial_inertia,
    truncation_errors,
    vector_fit,
)
from flexdyn.control.rational import frequency_grid_from_modes, plant_response


@pytest.fixture(scope="module")
def hermes3():
    return load_vehicle("hermes_3axis").assembly


def modal_spacecraft():
    rng = np.random.default_rng(11)
    n = 4
    m0 = spatial_inertia(6.0, [0.8, 0.3, -0.2], np.diag([0.6, 0.8, 1.0]))
    g = 0.3 * rng.normal(size=(n, 6)) * np.sqrt(np.diag(m0))
    port = ModalPort(m0, g, np.ones(n), np.array([1.5, 2.7, 4.4, 8.0]), np.zeros(n))
    hub = spatial_inertia(40.0, [0, 0, 0.1], np.diag([12.0, 14.0, 11.0]))
    return PortAssembly(hub, (Placement(port, np.eye(3), (0.5, 0.2, 0.3)),))


def test_keeping_every_mode_of_a_modal_appendage_is_exact():
    asm = modal_spacecraft()
    axes = ("x", "roll", "pitch", "yaw")
    model = modal_truncation(asm, 4, axes=axes, band_rad_s=(0.1, 10.0))
    assert model.fit_error < 1e-9
    # the same plant from the assembly's own exact state space (angles per torque)
    ss = asm.state_space()
    idx = [0, 3, 4, 5]
    w = np.array([0.3, 1.1, 3.3, 6.0])
    ref = np.asarray(ss(1j * w))[6:][idx][:, idx]  # positions x..rz per force/torque
    got = np.asarray(model.system(1j * w))
    np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-14)
    assert isinstance(model.system, control.StateSpace)


def test_the_frd_is_the_exact_plant_on_a_grid_from_the_modes(hermes3):
    from flexdyn import assembly_modes

    fm = assembly_modes(hermes3, 6)
    w = frequency_grid_from_modes(fm.omega_rad_s, (0.02, 3.0))
    assert np.min(np.abs(w[:, None] / fm.omega_rad_s[None, :] - 1)) >= 1e-4  # never on a mode
    frd = exact_frd(hermes3, w)
    assert isinstance(frd, control.FrequencyResponseData)
    assert frd.ninputs == 3 and frd.noutputs == 3
    np.testing.assert_allclose(
        np.moveaxis(np.asarray(frd.eval(w)), -1, 0),
        plant_response(hermes3, 1j * w, ("roll", "pitch", "yaw")),
    )


def test_the_static_correction_keeps_the_rigid_body_exact_for_any_order(hermes3):
    low = np.array([1e-4, 1e-3])
    exact = plant_response(hermes3, 1j * low, ("roll", "pitch", "yaw"))
    for n in (1, 3):
        m = modal_truncation(hermes3, n)
        fit = np.moveaxis(np.asarray(m.system(1j * low)), -1, 0)
        err = np.linalg.norm(fit - exact, 2, axis=(1, 2)) / np.linalg.norm(exact, 2, axis=(1, 2))
        assert np.all(err < 1e-5)


def test_vector_fitting_reaches_a_small_error_and_is_a_usable_state_space(hermes3):
    vf = vector_fit(hermes3, 10)
    assert vf.fit_error < 1e-5
    assert vf.method == "vector-fitting" and vf.order == 10
    # a python-control loop around it: a PD attitude controller on each axis
    pd = control.append(*[control.ss(control.tf([200.0, 20.0], [0.01, 1.0]))] * 3)
    cl = control.feedback(vf.system, pd)
    assert np.all(np.real(cl.poles()) < 1e-6)  # undamped flexible modes stay on the axis


def test_the_truncation_error_falls_with_the_modes_kept(hermes3):
    ns, errs = truncation_errors(hermes3, 12)
    assert list(ns) == list(range(1, 13))
    assert errs[-1] < 1e-2 * errs[0]
    assert errs[-1] <= errs[len(errs) // 2]


def test_bad_fit_requests_name_the_input(hermes3):
    with pytest.raises(InputError, match="axis 'spin'"):
        modal_truncation(hermes3, 2, axes=("roll", "spin"))
    with pytest.raises(InputError, match="n_modes"):
        modal_truncation(hermes3, 0)
    with pytest.raises(InputError, match="n_poles"):
        vector_fit(hermes3, 0)
    with pytest.raises(InputError, match="band"):
        frequency_grid_from_modes(np.array([1.0]), (2.0, 1.0))

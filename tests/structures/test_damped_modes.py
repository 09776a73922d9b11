"""Damped modes of a hub with appendages: continuation and the argument principle (issue 12)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from _arrays import ARRAY as BASE_ARRAY
from _arrays import BOOM_UP, SOUTH
from flexdyn import (
    BeamPort,
    InputError,
    MembranePort,
    ModalPort,
    Placement,
    PortAssembly,
    damped_modes,
    load_vehicle,
    spatial_inertia,
    study_spacecraft,
)
from flexdyn.structures.ports.fe import assembly_fe

ARRAY = replace(BASE_ARRAY, tip_damper_nms_rad=0.02)


@pytest.fixture(scope="module")
def damped_spacecraft():
    arr = MembranePort(ARRAY, transverse_tip_spring_n_m=2.0, transverse_tip_damper_ns_m=0.3)
    boom = BeamPort(3.0, 0.5, 300.0, 450.0, tip_mass_kg=2.0, tip_inertia_kg_m2=(0.01, 0.02, 0.03))
    hub = spatial_inertia(300.0, [0.0, 0.0, 0.0], np.diag([130.0, 90.0, 140.0]))
    return PortAssembly(
        hub,
        (
            Placement(arr, np.eye(3), (0.0, 0.9, 0.0), "north"),
            Placement(arr, SOUTH, (0.0, -0.9, 0.0), "south"),
            Placement(boom, BOOM_UP, (0.2, 0.1, 1.0), "boom"),
        ),
    )


def test_damped_modes_match_the_damped_finite_element_model(damped_spacecraft):
    asm = damped_spacecraft
    free = damped_modes(asm, 6)
    held = damped_modes(asm, 6, kind="constrained")
    assert free.certified and held.certified and free.expected == 6
    fe = assembly_fe(asm, elements=6, order=12)  # first-order eigenproblem with C
    np.testing.assert_allclose(fe.damped_roots(6), free.roots, rtol=1e-9)
    np.testing.assert_allclose(fe.damped_roots(6, constrained=True), held.roots, rtol=1e-9)
    assert np.all(free.damping_ratio > 0) and np.all(free.damping_ratio < 0.2)


def test_case_c_arrays_give_the_pitch_models_damped_modes():
    d = load_vehicle("hermes").require_arrays()
    sc = d.spacecraft("C")
    ((array, _),) = sc.appendages
    port = MembranePort(array, transverse_tip_spring_n_m=1.0)
    j_root = array.root_mass_kg * array.width_m**2 / 12
    hub = np.diag([400.0, 400.0, 400.0, 150.0, sc.hub_inertia_kg_m2 - 2 * j_root, 160.0])
    asm = PortAssembly(
        hub, (Placement(port, np.eye(3), (0, 1.0, 0)), Placement(port, SOUTH, (0, -1.0, 0)))
    )
    free = damped_modes(asm, 8)
    assert free.certified
    ref = sc.modes("unconstrained", n=3).roots  # the pitch model's, its own certificate
    ref = ref[ref.imag < free.region.im_max]
    assert ref.size >= 2
    for z in ref:
        assert np.min(np.abs(free.roots - z)) < 1e-9 * abs(z), z


def test_a_damped_modal_appendage_has_its_state_space_eigenvalues():
    rng = np.random.default_rng(2)
    n = 4
    m0 = spatial_inertia(5.0, [0.7, 0.0, 0.2], np.diag([0.5, 0.6, 0.7]))
    g = 0.3 * rng.normal(size=(n, 6)) * np.sqrt(np.diag(m0))
    port = ModalPort(
        m0, g, np.ones(n), np.array([1.5, 2.5, 4.0, 7.0]), np.array([0.02, 0.05, 0.01, 0.1])
    )
    hub = spatial_inertia(30.0, [0, 0, 0], np.diag([9.0, 10.0, 11.0]))
    asm = PortAssembly(hub, (Placement(port, np.eye(3), (0.3, 0.0, 0.2)),))
    ev = np.linalg.eigvals(asm.state_space().A)
    ref = ev[ev.imag > 1e-6]
    ref = ref[np.argsort(np.abs(ref))]
    got = damped_modes(asm, 3)
    assert got.certified
    np.testing.assert_allclose(got.roots, ref[:3], rtol=1e-10)


def test_the_study_reports_damped_modes_and_vector_fitting_refuses_them(damped_spacecraft):
    st = study_spacecraft(damped_spacecraft, n_modes=4)
    d = st.to_dict()
    assert all("damping_ratio" in m and m["certified"] for m in d["modes"] + d["free_modes"])
    assert d["free_modes"][0]["damping_ratio"] > 0
    with pytest.raises(InputError, match="undamped"):
        from flexdyn import vector_fit

        vector_fit(damped_spacecraft, 3)
    assert damped_spacecraft.scaled_damping(0.0).undamped and not damped_spacecraft.undamped


def test_twelve_damped_modes_are_certified_and_the_finite_element_models(damped_spacecraft):
    # the 12th and 13th damped modes sit 1.6e-5 apart (27.51217 and 27.51262 rad/s): the
    # group's roots are found together (Ehrlich-Aberth), so the 12th is not skipped for
    # the 13th (the one-after-the-other deflation did, and the count then refused it)
    free = damped_modes(damped_spacecraft, 12)
    assert free.certified and free.expected == 12
    fe = assembly_fe(damped_spacecraft, elements=4, order=10).damped_roots(13)
    np.testing.assert_allclose(free.roots, fe[:12], rtol=1e-9)
    assert abs(free.roots[-1] - fe[12]) > 1e-4  # not the 13th

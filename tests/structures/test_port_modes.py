"""Certified modes of a hub with exact appendages, against an independent FE model (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest

from _arrays import ARRAY, BOOM_UP, SOUTH
from flexdyn import InputError
from flexdyn.structures.ports.assembly import ModalPort, Placement, PortAssembly, spatial_inertia
from flexdyn.structures.ports.beam_membrane import BeamPort, MembranePort
from flexdyn.structures.ports.fe import assembly_fe
from flexdyn.structures.ports.modes import assembly_count, assembly_modes


def spacecraft(boom_offset=(0.0, 0.0, 1.0)):
    """Two arrays along +-y and a boom along +z with a tip mass."""
    arr = MembranePort(ARRAY, transverse_tip_spring_n_m=2.0)
    boom = BeamPort(
        3.0,
        0.5,
        300.0,
        450.0,
        ea_n=2e6,
        gj_n_m2=80.0,
        polar_inertia_kg_m=1e-3,
        tip_mass_kg=2.0,
        tip_inertia_kg_m2=(0.01, 0.02, 0.03),
    )
    hub = spatial_inertia(300.0, [0.0, 0.0, 0.0], np.diag([130.0, 90.0, 140.0]))
    return PortAssembly(
        hub,
        (
            Placement(arr, np.eye(3), (0.0, 0.9, 0.0), "north"),
            Placement(arr, SOUTH, (0.0, -0.9, 0.0), "south"),
            Placement(boom, BOOM_UP, boom_offset, "boom"),
        ),
    )


@pytest.fixture(scope="module")
def sc_modes():
    asm = spacecraft()
    return asm, assembly_modes(asm, 30), assembly_modes(asm, 30, kind="constrained")


def test_certified_modes_match_a_refined_finite_element_model(sc_modes):
    asm, free, held = sc_modes
    fe = assembly_fe(asm, elements=12, order=16)
    np.testing.assert_allclose(fe.frequencies(30), free.omega_rad_s, rtol=1e-9)
    np.testing.assert_allclose(fe.frequencies(30, constrained=True), held.omega_rad_s, rtol=1e-9)
    assert np.all(free.certified) and np.all(held.certified)


def test_the_count_jumps_by_the_multiplicity(sc_modes):
    asm, free, held = sc_modes
    # identical arrays: each of their constrained modes is double
    assert held.count_check.sum() >= held.omega_rad_s.size
    w = held.omega_rad_s
    pairs = np.isclose(w[1:], w[:-1], rtol=1e-12)
    assert pairs.sum() >= 10
    assert int(assembly_count(asm, np.array([1e-6]))[0]) == 6  # the six rigid-body modes
    top = free.omega_rad_s[-1]
    assert int(assembly_count(asm, np.array([top * (1 + 1e-9)]))[0]) >= 36


def test_the_symmetric_spacecraft_has_the_pitch_models_unconstrained_modes(symmetric_hermes):
    sc, _, asm = symmetric_hermes
    modes = assembly_modes(asm, 40)
    pitch = modes.hub_shapes[:, 4] ** 2 > 1e-12 * np.abs(modes.hub_shapes).max() ** 2
    u = sc.modes("unconstrained", n=6).omega_rad_s
    np.testing.assert_allclose(modes.omega_rad_s[pitch][:6], u[:6], rtol=1e-11)


def test_a_modal_appendage_has_its_state_space_modes_residues_and_effective_masses():
    rng = np.random.default_rng(3)
    n = 5
    g = rng.normal(size=(n, 6))
    m0 = spatial_inertia(4.0, [1.0, 0.2, 0.0], np.diag([0.5, 0.7, 0.9]))
    mm = np.full(n, 1.0)
    g *= 0.3 * np.sqrt(np.diag(m0))  # keep the residual mass positive definite
    port = ModalPort(m0, g, mm, np.array([2.0, 3.5, 5.0, 9.0, 14.0]), np.zeros(n))
    hub = spatial_inertia(20.0, [0, 0, 0], np.diag([8.0, 9.0, 10.0]))
    asm = PortAssembly(hub, (Placement(port, np.eye(3), (0.3, 0.0, 0.4)),))
    free = assembly_modes(asm, n)
    ev = np.linalg.eigvals(asm.state_space().A)
    ref = np.sort(np.abs(ev.imag[ev.imag > 1e-6]))
    np.testing.assert_allclose(free.omega_rad_s, ref, rtol=1e-12)
    # the accelerance is its partial fractions exactly: A(s) = A(inf) + sum R / (s^2 + w^2)
    s = np.array([0.7j, 1.3 + 4.0j])
    a_inf = np.linalg.inv(asm.dynamic_mass(1e9))
    expansion = a_inf + np.einsum(
        "kij,sk->sij", free.residues, 1 / (s[:, None] ** 2 + free.omega_rad_s**2)
    )
    np.testing.assert_allclose(expansion, asm.accelerance(s), atol=1e-9)
    held = assembly_modes(asm, n, kind="constrained")
    phi = asm.placements[0].map
    meff = np.einsum("ja,jb->jab", g @ phi, g @ phi) / mm[:, None, None]
    np.testing.assert_allclose(held.residues, meff, atol=1e-10)
    direct = phi.T @ port.residual_mass @ phi
    np.testing.assert_allclose(held.effective_mass_residual, np.diag(direct), atol=1e-10)


def test_effective_masses_of_exact_ports_rebuild_the_dynamic_mass(sc_modes):
    asm, _, more = sc_modes  # the 30 constrained modes the FE model checks
    sigma = 0.3 * more.omega_rad_s[0]  # real s: the partial fractions converge fast
    total = asm.dynamic_mass(sigma).real
    m_inf = asm.rigid_mass - more.residues.sum(axis=0)
    rebuilt = m_inf + np.einsum(
        "kij,k->ij", more.residues, more.omega_rad_s**2 / (sigma**2 + more.omega_rad_s**2)
    )
    # the modes not kept add about (sigma / w_31)^2 of what remains: 1e-8 of the total here,
    # against 4e-2 for the modes' whole share (rigid_mass - total)
    np.testing.assert_allclose(rebuilt, total, atol=1e-7 * np.abs(total).max())
    assert np.abs(asm.rigid_mass - total).max() > 1e-2 * np.abs(total).max()
    # every kept mode takes a positive share, and the shares never exceed the total
    diag = more.effective_mass
    assert np.all(diag >= -1e-12 * diag.max()) and np.all(more.effective_mass_residual > -1e-9)


def test_damped_ports_are_refused_for_the_count():
    arr = MembranePort(ARRAY, transverse_tip_spring_n_m=2.0, transverse_tip_damper_ns_m=0.3)
    asm = PortAssembly(np.eye(6) * 100, (Placement(arr),))
    with pytest.raises(InputError, match="undamped"):
        assembly_modes(asm, 3)
    with pytest.raises(InputError, match="n_modes"):
        assembly_modes(spacecraft(), -1)


def test_twist_ports_count_by_the_argument_principle_and_agree_with_the_exact_members(
    symmetric_hermes,
):
    from flexdyn.structures.ports.assembly import TwistPort

    sc, array, mem = symmetric_hermes
    hub = np.diag([400.0, 400.0, 400.0, 150.0, sc.hub_inertia_kg_m2, 160.0])
    north = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # port x along +y
    south = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # port x along -y
    twist = PortAssembly(
        hub,
        (
            Placement(TwistPort(array), north, (0, 1.0, 0)),
            Placement(TwistPort(array), south, (0, -1.0, 0)),
        ),
    )
    tm = assembly_modes(twist, 12)  # the pitch modes and the arrays' antisymmetric twist
    moves = tm.hub_shapes[:, 4] ** 2 > 1e-12
    got = tm.omega_rad_s[moves][:6]
    ref = sc.modes("unconstrained", n=6).omega_rad_s
    np.testing.assert_allclose(got, ref, rtol=1e-11)
    held = sc.modes("constrained", n=6).omega_rad_s  # the others: with the hub at rest
    np.testing.assert_allclose(tm.omega_rad_s[~moves][:6], held, rtol=1e-11)
    # the same spacecraft from exact membrane ports (twist only couples pitch)
    modes = assembly_modes(mem, 30)
    pitch = modes.hub_shapes[:, 4] ** 2 > 1e-12
    np.testing.assert_allclose(modes.omega_rad_s[pitch][:6], got, rtol=1e-11)


def test_appendage_shapes_are_the_closed_form_twist_and_own_modes_at_rest(symmetric_hermes):
    from flexdyn.structures.ports.shapes import appendage_shapes

    _, array, asm = symmetric_hermes
    modes = assembly_modes(asm, 8)
    for k in range(8):
        shapes = appendage_shapes(asm, modes, k, stations=9)
        x, twist = shapes["north"]["membrane twist"]
        pitch = modes.hub_shapes[k, 4]
        if abs(pitch) > 1e-9:  # a pitch mode: the closed form's rotation per hub rotation
            w = modes.omega_rad_s[k]
            np.testing.assert_allclose(
                twist[:, 0] / pitch, array.absolute_rotation(x, 1j * w), rtol=1e-9, atol=1e-12
            )
    # a mode with the hub at rest: the arrays' own mode, zero at the root, unit peak
    rest = np.flatnonzero(np.abs(modes.hub_shapes).max(axis=1) < 1e-9)
    assert rest.size
    own = appendage_shapes(asm, modes, int(rest[0]))
    peaks = [np.abs(u).max() for arr in own.values() for _, u in arr.values()]
    assert max(peaks) == pytest.approx(1.0)

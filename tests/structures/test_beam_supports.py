"""Beam boundary conditions, springs to ground and end masses against closed-form frequencies."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from flexdyn import Beam, InputError, LumpedMass, Spring, load_vehicle

L, M, EI = 2.0, 3.0, 5.0  # m, kg/m, N m^2
CLAMPED = (("w", 0.0), ("theta", 0.0))


def roots(f, n: int, hi: float = 20.0) -> np.ndarray:
    """The first n roots of f on (0, hi], one bracket per sign change of a fine grid."""
    xs = np.linspace(0.05, hi, 8000)
    v = np.array([f(x) for x in xs])
    out = [
        brentq(f, xs[i], xs[i + 1], xtol=1e-15) for i in range(xs.size - 1) if v[i] * v[i + 1] < 0
    ]
    return np.array(out[:n])


def omega(beta_l: np.ndarray) -> np.ndarray:
    return beta_l**2 / L**2 * np.sqrt(EI / M)


def tip_mass_equation(mu: float, j: float):
    """Clamped-free Euler-Bernoulli beam with a tip mass (mu = M_t / (m L)) and tip rotary
    inertia (j = J_t / (m L^3)): the frequency equation in lambda = beta L (Blevins,
    *Formulas for natural frequency and mode shape*, table 8-8, with the rotary term)."""

    def f(lam: float) -> float:
        c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
        return (
            1
            + c * ch
            + lam * mu * (c * sh - s * ch)
            - lam**3 * j * (ch * s + sh * c)
            + lam**4 * mu * j * (1 - c * ch)
        )

    return f


@pytest.mark.parametrize(("tip_mass", "tip_inertia"), [(0.0, 0.0), (1.2, 0.0), (1.2, 0.4)])
def test_cantilever_with_a_tip_mass_and_inertia(tip_mass, tip_inertia):
    beam = Beam.uniform(
        length_m=L,
        n_elements=4,
        mass_per_length=M,
        ei=EI,
        lumped=[LumpedMass(x_m=L, mass_kg=tip_mass, inertia_kg_m2=tip_inertia)],
        supports=CLAMPED,
    )
    exact = omega(roots(tip_mass_equation(tip_mass / (M * L), tip_inertia / (M * L**3)), 4))
    if tip_mass == 0.0:
        np.testing.assert_allclose(
            exact[:2], omega(np.array([1.8751040687119611, 4.694091132974175])), rtol=1e-12
        )
    np.testing.assert_allclose(beam.modes(4, order=14).omega_rad_s, exact, rtol=1e-10)
    # the cubic elements converge to it too (fourth order, until round-off at ~1e-7)
    fine = Beam.uniform(
        length_m=L,
        n_elements=60,
        mass_per_length=M,
        ei=EI,
        lumped=[LumpedMass(x_m=L, mass_kg=tip_mass, inertia_kg_m2=tip_inertia)],
        supports=CLAMPED,
    )
    np.testing.assert_allclose(fine.modes(4).omega_rad_s, exact, rtol=2e-6)


def test_pinned_pinned_and_clamped_pinned():
    pinned = Beam.uniform(
        length_m=L, n_elements=3, mass_per_length=M, ei=EI, supports=[("w", 0.0), ("w", L)]
    )
    np.testing.assert_allclose(
        pinned.modes(3, order=14).omega_rad_s, omega(np.pi * np.arange(1, 4)), rtol=1e-10
    )
    propped = Beam.uniform(
        length_m=L, n_elements=3, mass_per_length=M, ei=EI, supports=[*CLAMPED, ("w", L)]
    )
    exact = roots(lambda x: np.sin(x) * np.cosh(x) - np.cos(x) * np.sinh(x), 2)  # tan = tanh
    np.testing.assert_allclose(exact[0], 3.926602312047919, rtol=1e-12)
    np.testing.assert_allclose(propped.modes(2, order=14).omega_rad_s, omega(exact), rtol=1e-10)


def test_springs_to_ground_between_the_limits():
    """A tip spring k: free at k = 0, pinned as k -> infinity; a root rotational spring likewise."""

    def tip_spring(k: float) -> float:
        b = Beam.uniform(
            length_m=L,
            n_elements=3,
            mass_per_length=M,
            ei=EI,
            supports=CLAMPED,
            springs=[Spring(x_m=L, k_n_m=k)],
        )
        return float(b.modes(1, order=14).omega_rad_s[0])

    free, propped = omega(np.array([1.8751040687119611, 3.926602312047919]))
    values = [tip_spring(k) for k in (0.0, 1.0, 10.0, 100.0, 1e9)]
    assert values[0] == pytest.approx(free, rel=1e-10)
    assert np.all(np.diff(values) > 0)
    assert values[-1] == pytest.approx(propped, rel=1e-6)
    # a rotational spring at a pinned root: pinned-free (one rigid rotation) ... clamped-free
    stiff = Beam.uniform(
        length_m=L,
        n_elements=3,
        mass_per_length=M,
        ei=EI,
        supports=[("w", 0.0)],
        springs=[Spring(x_m=0.0, k_nm_rad=1e10)],
    )
    assert stiff.modes(1, order=14).omega_rad_s[0] == pytest.approx(free, rel=1e-6)


def _vehicle(tmp_path, structure: str):
    text = f"""
[vehicle]
name = "bc"
[structure]
type = "beam"
n_elements = 40
n_modes = 2
stations = ["0 m", "2 m"]
mass_per_length = ["3 kg/m", "3 kg/m"]
bending_stiffness = ["5 N*m^2", "5 N*m^2"]
{structure}
[sensors]
stations = ["0.5 m", "1 m", "1.5 m"]
"""
    p = tmp_path / "bc.toml"
    p.write_text(text)
    return load_vehicle(p)


def test_boundary_conditions_in_a_vehicle_file(tmp_path):
    clamped = _vehicle(tmp_path, 'ends = ["clamped", "free"]')
    assert clamped.beam is not None and clamped.beam_modes is not None
    assert clamped.beam_modes.n_rigid == 0
    np.testing.assert_allclose(
        clamped.beam_modes.omega_rad_s, omega(np.array([1.875104069, 4.694091133])), rtol=1e-6
    )
    mid = _vehicle(
        tmp_path,
        'ends = ["pinned", "free"]\n[[structure.supports]]\nstation = "2 m"\ncondition = "pinned"',
    )
    assert mid.beam_modes is not None
    np.testing.assert_allclose(
        mid.beam_modes.omega_rad_s, omega(np.pi * np.arange(1, 3)), rtol=1e-6
    )
    sprung = _vehicle(
        tmp_path,
        'ends = ["clamped", "free"]\n[[structure.springs]]\nstation = "2 m"\n'
        'translational = "1e9 N/m"',
    )
    assert sprung.beam_modes is not None
    assert sprung.beam_modes.omega_rad_s[0] == pytest.approx(
        omega(np.array([3.926602312]))[0], rel=1e-5
    )


@pytest.mark.parametrize(
    ("structure", "message"),
    [
        ('ends = ["clamped"]', "ends"),
        ('ends = ["welded", "free"]', "ends"),
        ('[[structure.supports]]\nstation = "1 m"\ncondition = "free"', "condition"),
        ('[[structure.supports]]\nstation = "9 m"\ncondition = "pinned"', "outside the beam"),
        ('[[structure.springs]]\nstation = "1 m"', "needs a translational or rotational"),
        ('[[structure.springs]]\nstation = "1 m"\ntranslational = "-1 N/m"', "translational"),
        ('[[structure.springs]]\nstation = "1 m"\nrotational = "1 N/m"', "rotational"),
    ],
)
def test_bad_boundary_conditions_are_named(tmp_path, structure, message):
    with pytest.raises(InputError, match=message):
        _vehicle(tmp_path, structure)


def test_attachments_outside_the_beam_are_refused_not_meshed():
    """A mass, spring or support beyond the stations used to extend the mesh silently."""
    for kw in (
        {"lumped": [LumpedMass(x_m=9.0, mass_kg=1.0)]},
        {"springs": [Spring(x_m=-1.0, k_n_m=1.0)]},
        {"supports": [("w", 2.5)]},
    ):
        with pytest.raises(InputError, match="outside the beam"):
            Beam.from_distribution([0.0, L], mass_per_length=[M, M], ei=[EI, EI], **kw)

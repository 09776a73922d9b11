"""The LFT against the loop built by direct substitution (LaunchPlant.state_space, LaunchLoop)."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust.lft import build_lft, direct_loop, lft_check
from flexdyn.control.robust.uncertain import UncertainSpec, resolve
from flexdyn.exceptions import InputError


@pytest.fixture(scope="module")
def flight():
    v = load_vehicle(embedded_path("booster_flight")).launch
    return v, frozen_points(v.schedule, [80.0])[0]


CASES = [
    ("flight.attitude_gain", 20, 1),
    ("flight.frequencies[1]", 10, 2),
    ("flight.damping_ratio[2]", 50, 1),
    ("flight.generalized_mass[1]", 10, 1),
    ("flight.normal_force", 30, 1),
    ("flight.center_of_pressure", 2, 3),
    ("sensors.slopes[2][1]", 20, 1),
    ("flight.actuator.bandwidth", 20, 2),
]


@pytest.mark.parametrize(("key", "pct", "reps"), CASES)
def test_each_parameter_matches_direct_substitution(flight, key, pct, reps):
    v, pt = flight
    params = resolve(v, pt, [UncertainSpec(key, pct)])
    lft = build_lft(v, pt, params)
    assert list(lft.repetitions.values()) == [reps]
    tol = 1e-6 if "center_of_pressure" in key else 1e-9  # the spline's own round-off
    assert lft_check(lft, v, pt, samples=2, seed=3) < tol


def test_all_together_with_products_and_asymmetric_ranges(flight):
    """Frequency, damping and mass of one mode together (their products), an asymmetric gain."""
    v, pt = flight
    specs = [
        UncertainSpec("flight.frequencies[1]", 10),
        UncertainSpec("flight.damping_ratio[1]", 60),
        UncertainSpec("flight.generalized_mass[1]", 15),
        UncertainSpec("flight.attitude_gain", lower=0.6, upper=1.2),
        UncertainSpec("flight.normal_force", 40),
    ]
    params = resolve(v, pt, specs)
    lft = build_lft(v, pt, params)
    assert lft_check(lft, v, pt, samples=4, seed=1) < 1e-9
    # the nominal LFT is the flight command's own loop
    mine = np.sort_complex(np.linalg.eigvals(lft.A))
    theirs = np.sort_complex(v.loop(pt).closed_loop_poles())
    np.testing.assert_allclose(mine, theirs, rtol=1e-9)
    # the bilinear map sends -1, 0, 1 to the range's ends and the nominal
    g = params[3]
    assert (g.value(-1), g.value(0), g.value(1)) == pytest.approx((0.6, 0.75, 1.2))
    assert direct_loop(v, pt, {}).is_stable()


def test_bad_keys_name_the_input(flight):
    v, pt = flight
    for key, msg in [
        ("flight.frequencies[9]", "mode 9"),
        ("flight.slosh[3].mass", "slosh tank 3"),
        ("flight.slosh[1].length", "only the mass"),
        ("flight.delay[1]", "no index"),
        ("flight.nonsense", "unknown"),
    ]:
        with pytest.raises(InputError, match=msg):
            resolve(v, pt, [UncertainSpec(key, 10)])
    with pytest.raises(InputError, match="strictly inside"):
        resolve(v, pt, [UncertainSpec("flight.attitude_gain", lower=0.8, upper=0.9)])


def test_slosh_mass_is_exact_at_the_held_total_mass(flight):
    """The slosh masses enter linearly (rank of the change of [M, C, K]: 4 with the drift and
    bending); LFT against direct substitution at random points, to round-off."""
    v, pt = flight
    params = resolve(
        v, pt, [UncertainSpec("flight.slosh.mass", 60), UncertainSpec("flight.attitude_gain", 20)]
    )
    lft = build_lft(v, pt, params)
    assert lft.repetitions == {
        "flight.slosh[1].mass": 4,
        "flight.slosh[2].mass": 4,
        "flight.attitude_gain": 1,
    }
    assert lft_check(lft, v, pt, samples=4, seed=5) < 1e-9
    # the substitution holds the total mass, hence the axial acceleration
    from flexdyn.control.robust.uncertain import substitute

    _, p2, _ = substitute(v, pt, {"flight.slosh[1].mass": 9000.0})
    assert p2.axial_acceleration_m_s2 == pytest.approx(pt.axial_acceleration_m_s2, rel=1e-14)
    assert p2.slosh[0].mass_kg == 9000.0


def test_delay_substitution_and_cover_structure(flight):
    """The delay is a complex scalar block; closing the LFT at a real delay substitutes that
    delay's own Pade approximant, matching the directly built loop's poles."""
    v, pt = flight
    params = resolve(
        v,
        pt,
        [
            UncertainSpec("flight.delay", lower=0.005, upper=0.05),
            UncertainSpec("flight.normal_force", 20),
        ],
    )
    lft = build_lft(v, pt, params)
    assert [b.kind for b in lft.blocks] == ["complex", "real"]
    assert lft.repetitions == {"flight.delay": 1, "flight.normal_force": 1}
    assert lft_check(lft, v, pt, samples=4, seed=2) < 1e-9
    tau = params[0]
    assert (tau.value(-1), tau.value(0), tau.value(1)) == pytest.approx((0.005, 0.01, 0.05))
    assert tau.value(-0.5) == pytest.approx(0.0075)  # linear each side
    assert tau.max_scale() == pytest.approx(2.0)  # a delay stays >= 0

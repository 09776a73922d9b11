"""The certified margin with a bending frequency in the box, against brute force.

The box: the attitude gain +-30 % and the first bending frequency +-5 % (booster_flight,
80 s). The lower bound must be certified between frequency points (the convex hull of
``control/robust/cover.py`` near the lightly damped poles); then

* a grid of the directly built loop's eigenvalues (``direct_loop``: no LFT, no mu) over the
  box scaled by 1.1 times the verified upper bound never finds instability inside the
  certified box, and finds it within one spacing of the verified upper bound;
* Monte Carlo inside the certified box never finds instability.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec, robust_margin
from flexdyn.control.robust.lft import direct_loop

pytestmark = pytest.mark.slow  # the certified margin: ~15 s of CPU


@pytest.fixture(scope="module")
def case():
    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.frequencies[1]", 5)]
    m = robust_margin(v, pt, specs, max_points=400, worst_case=False)
    return v, pt, m


def _normalised(p, value: float) -> float:
    """``d`` of ``value`` (the inverse of ``p = p0 + c d / (1 - e d)``)."""
    c, e = p.scaling
    x = value - p.nominal
    return x / (c + e * x)


def _stable(v, pt, m, d) -> bool:
    vals = {p.key: p.value(float(x)) for p, x in zip(m.params, d, strict=True)}
    return direct_loop(v, pt, vals, v.weights(pt)).is_stable()


def test_certified_and_close(case):
    _v, _pt, m = case
    assert m.search.guaranteed, m.search.how
    assert m.verified and m.certified
    assert m.repetitions["flight.frequencies[1]"] == 2
    assert m.lower <= m.upper and m.gap < 0.05


def test_grid_of_eigenvalues_brackets_the_certified_margin(case):
    v, pt, m = case
    k = 1.1 * m.upper
    g = np.linspace(-k, k, 15)
    unstable = [max(abs(a), abs(b)) for a in g for b in g if not _stable(v, pt, m, (a, b))]
    spacing = g[1] - g[0]
    assert unstable, "the grid must reach past the destabilising point"
    assert min(unstable) >= m.lower
    assert min(unstable) <= m.upper + spacing
    # along the verified destabilising direction: stable up to the lower bound, not past upper
    u = np.array([_normalised(p, m.destabilizing[p.key]) for p in m.params]) / m.upper
    for t in np.linspace(0, m.lower, 12):
        assert _stable(v, pt, m, t * u)
    assert not _stable(v, pt, m, 1.01 * m.upper * u)


def test_monte_carlo_never_unstable_inside_the_certified_box(case):
    v, pt, m = case
    rng = np.random.default_rng(11)
    for d in rng.uniform(-m.lower, m.lower, (60, 2)):
        assert _stable(v, pt, m, d)

"""A pointwise D-G bound proved optimal by a destabilising ``Delta`` (``control.robust.frequency``).

Where a point's bound stays above the search's goal, the search compares it with
:func:`~flexdyn.control.robust.mu.mu_lower_bound` and, within 1e-6, skips the other starts
(cold, unsmoothed, random). Checked here on the embedded vehicle's rigid-mode band at 60 s
(gain 30 %, normal force 10 %, regularised as the margin does: there every point's bound is
above the goal) against those other starts, run in full: none goes lower than the proved
bound by more than 1e-6, and none below ``1 / |Delta|`` (the law ``mu >= 1 / |Delta|``);
the ``Delta`` is checked apart: ``I - M Delta`` singular, its structure real where it must be.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec, resolve
from flexdyn.control.robust.lft import build_lft
from flexdyn.control.robust.margin import regularised
from flexdyn.control.robust.mu import certificate_value, mu_lower_bound, mu_upper_bound


@pytest.fixture(scope="module")
def band():
    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [60.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.normal_force", 10)]
    a, b, c, d, blocks = regularised(build_lft(v, pt, resolve(v, pt, specs)), 0.02)
    ms = [c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d for w in (0.165, 0.2)]
    return ms, blocks


def test_proved_bound_is_optimal_against_every_other_start(band):
    ms, blocks = band
    rng = np.random.default_rng(3)
    proved = 0
    for m in ms:
        ub = mu_upper_bound(m, blocks, maxiter=400)
        lb, delta = mu_lower_bound(m, blocks, starts=1)
        assert delta is not None
        # the Delta, apart: structured (real scalars real), I - M Delta singular, 1/|Delta| = lb
        dg = np.diag(delta)
        assert np.allclose(delta, np.diag(dg)) and np.all(np.abs(dg[:2].imag) == 0)
        assert np.max(np.abs(dg)) == pytest.approx(1 / lb, rel=1e-9)
        smin = np.linalg.svd(np.eye(m.shape[0]) - m @ delta, compute_uv=False)[-1]
        assert smin <= 1e-7
        # the certificate re-evaluated apart from the optimiser
        assert certificate_value(m, ub.D, ub.G) == pytest.approx(ub.value, rel=1e-12)
        others = [
            mu_upper_bound(m, blocks, maxiter=300, smooth=False),
            mu_upper_bound(
                m, blocks, maxiter=300, smooth=False, theta0=rng.normal(0, 1, ub.theta.size)
            ),
        ]
        for o in others:
            assert o.value >= lb * (1 - 1e-9)  # no certificate below a destabilising Delta
        if ub.value <= lb * (1 + 1e-6):  # proved: the skipped starts would not have helped
            proved += 1
            assert all(o.value >= ub.value * (1 - 1e-6) for o in others)
    assert proved >= 1

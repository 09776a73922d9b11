"""Candidate filters scored as broadcast arrays against the per-case criteria, filter by filter."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from flexdyn import BendingFilter, load_vehicle
from flexdyn.control.launch.candidates import CaseScorer
from flexdyn.control.launch.filter_search import _bounds, _unpack, hand_designs
from flexdyn.control.launch.flight import _dispersions, flight_cases
from flexdyn.control.launch.margins import LaunchLoop, StabilityRequirements, modal_form
from flexdyn.control.launch.schedule import frozen_points


@pytest.mark.parametrize("rate", [None, 10.0])
def test_the_batched_scores_equal_the_per_case_verdicts(rate):
    """Every hand design, random low-pass + two notch filters and no filter: the broadcast
    score (one array for all filters) equals the score from ``judge`` case by case."""
    launch = load_vehicle("booster_flight").launch
    launch = replace(launch, law=replace(launch.law, sample_rate_hz=rate))
    points = frozen_points(launch.schedule, [60.0, 100.0])
    cases = flight_cases(launch, points, _dispersions(points, 1, 2), keep_rate=True)
    scorer = CaseScorer(
        cases, StabilityRequirements(), StabilityRequirements.relaxed_default(), 0.25
    )
    nyquist = np.inf if rate is None else np.pi * rate
    rng = np.random.default_rng(3)
    b = np.array(_bounds(nyquist))
    filters = hand_designs(cases, nyquist)[::25] + [
        _unpack(b[:, 0] + rng.random(len(b)) * (b[:, 1] - b[:, 0])) for _ in range(5)
    ]
    filters.append(BendingFilter())
    fast = scorer.scores(filters)
    slow = np.array([scorer.score(f).score for f in filters])
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-12)
    assert len(set(np.round(slow, 6))) > 3  # the filters differ: the check is not vacuous


@pytest.mark.parametrize("t", [60.0, 100.0])
def test_the_modal_response_equals_the_solve(t):
    """The continuous loop's response by its poles and residues against the direct solve."""
    launch = load_vehicle("booster_flight").launch
    loop = launch.loop(launch.schedule.at(t))
    assert isinstance(loop, LaunchLoop) and loop._modal is not None
    sys = loop.open_loop
    w = np.geomspace(0.01, 200.0, 2000)
    n = sys.A.shape[0]
    direct = (
        np.linalg.solve(
            1j * w[:, None, None] * np.eye(n) - sys.A,
            np.broadcast_to(sys.B[:, 0], (w.size, n))[..., None],
        )[..., 0]
        @ sys.C[0]
        + sys.D[0, 0]
    )
    np.testing.assert_allclose(loop.response(w), direct, rtol=1e-9)
    # a defective matrix (a Jordan block) has no modal form: the solve is kept
    jordan = np.array([[0.0, 1.0], [0.0, 0.0]])
    assert modal_form(jordan, [0.0, 1.0], [1.0, 0.0], 0.0, continuous=True) is None


def test_the_batched_scores_read_the_rigid_crossing_as_the_per_case_verdicts_do():
    """At 60 s and 50 Hz the rigid phase crossing lies in bending 2's window: with each
    case's rigid-only loop the broadcast scores still equal the per-case verdicts, and the
    rigid gain margin they read is the rigid body's (without it, bending 2 takes it). A
    30 dB rigid requirement makes that reading decide the nominal case."""
    launch = load_vehicle("booster_flight").launch
    launch = replace(launch, law=replace(launch.law, sample_rate_hz=50.0))
    points = frozen_points(launch.schedule, [60.0])
    cases = flight_cases(launch, points, _dispersions(points, 1, 2), keep_rate=True)
    assert all(c.rigid is not None for c in cases)
    req = replace(StabilityRequirements(), rigid_gain_margin_db=30.0)
    rel = StabilityRequirements.relaxed_default()
    scorer = CaseScorer(cases, req, rel, 0.25)
    filters = [launch.law.filter, *hand_designs(cases, np.pi * 50.0)[::40], BendingFilter()]
    fast = scorer.scores(filters)
    slow = np.array([scorer.score(f).score for f in filters])
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-10)  # interpolation round-off
    blind = CaseScorer([replace(c, rigid=None) for c in cases], req, rel, 0.25)
    seen, missed = scorer.verdicts(launch.law.filter)[0], blind.verdicts(launch.law.filter)[0]
    assert seen.rigid_gain_margin_db == pytest.approx(28.7, abs=0.3)
    assert missed.rigid_gain_margin_db > 40.0  # bending 2's crossing taken for the rigid one
    assert blind.scores(filters)[0] > fast[0]  # the blind score passes what fails 30 dB

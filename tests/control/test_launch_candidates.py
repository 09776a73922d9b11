"""The lazy scores of a filter search against the full ones: the same winners, the same search."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn import BendingFilter, load_vehicle
from flexdyn.control.launch import candidates
from flexdyn.control.launch.candidates import CaseScorer
from flexdyn.control.launch.filter_search import _bounds, _unpack, hand_designs, search_filter
from flexdyn.control.launch.flight import _dispersions, flight_cases
from flexdyn.control.launch.margins import StabilityRequirements
from flexdyn.control.launch.schedule import frozen_points


@pytest.fixture(scope="module")
def cases():
    launch = load_vehicle("booster_flight").launch
    points = frozen_points(launch.schedule, [60.0, 100.0])
    return flight_cases(launch, points, _dispersions(points, 2, 5), keep_rate=True)


def scorer(cases):
    return CaseScorer(cases, StabilityRequirements(), StabilityRequirements.relaxed_default(), 0.25)


def random_filters(n, seed):
    rng = np.random.default_rng(seed)
    b = np.array(_bounds(np.inf))
    return [_unpack(b[:, 0] + rng.random(len(b)) * (b[:, 1] - b[:, 0])) for _ in range(n)]


def test_a_filter_able_to_win_gets_its_score_the_others_a_bound_below_their_target(cases):
    """Against the full scores (no target): where the full score reaches the target the lazy
    one is the same number, bit for bit; elsewhere it is an upper bound below the target.
    The targets include exact ties, unstable filters (scores below 1) and both kinds of
    outcome, and the lazy scores leave closed loops unchecked (the test is not vacuous)."""
    s = scorer(cases)
    filters = random_filters(40, 1) + hand_designs(cases)[::30] + [BendingFilter()]
    full = s.scores(filters)
    rng = np.random.default_rng(2)
    beat = full[rng.permutation(full.size)]  # another candidate's score, as DE's targets
    beat[:5] = full[:5]  # ties: a trial that equals its target replaces it
    beat[5:10] = -np.inf  # no target: the score
    calls = []
    real = candidates.stable_many

    def counted(*args, **kwargs):
        calls.append(args[4].shape[0])
        return real(*args, **kwargs)

    candidates.stable_many = counted
    try:
        lazy = s.scores(filters, beat)
    finally:
        candidates.stable_many = real
    wins = full >= beat
    assert wins.any() and (~wins).any() and (full < 1).any()
    np.testing.assert_array_equal(lazy[wins], full[wins])
    assert np.all(lazy[~wins] < beat[~wins]) and np.all(lazy[~wins] >= full[~wins])
    assert sum(calls) < 0.8 * len(filters) * len(cases)  # closed loops left unchecked


def test_the_best_is_argmax_of_the_full_scores(cases):
    """Best bound first, stopped when no bound reaches the best score: the index argmax of
    the full scores gives, ties to the first; with the best repeated, its first copy."""
    s = scorer(cases)
    filters = hand_designs(cases)
    full = s.scores(filters)
    assert s.best(filters) == int(np.argmax(full))
    k = int(np.argmax(full))
    again = [*filters[:k], filters[k], *filters[k:]]  # the best twice: the first one wins
    assert s.best(again) == k


def test_the_lazy_search_is_the_full_search(cases, monkeypatch):
    """The differential evolution with lazy scores (targets from its callback) finds the
    same filter, scores and evaluations as with every score worked out in full."""
    kw = dict(seed=1, maxiter=4, popsize=3)
    rows = []
    real = candidates.stable_many

    def counted(*args, **kwargs):
        rows.append(args[4].shape[0])
        return real(*args, **kwargs)

    monkeypatch.setattr(candidates, "stable_many", counted)
    lazy = search_filter(cases, cases[:2], **kw)
    n_lazy, rows[:] = sum(rows), []
    full_scores = CaseScorer.scores
    monkeypatch.setattr(CaseScorer, "scores", lambda self, f, beat=None: full_scores(self, f))
    monkeypatch.setattr(CaseScorer, "best", lambda self, f: int(np.argmax(full_scores(self, f))))
    full = search_filter(cases, cases[:2], **kw)
    a, b = lazy.to_dict(), full.to_dict()
    for d in (a, b):
        d.pop("seconds"), d.pop("cpu_seconds")
    assert a == b
    assert n_lazy < 0.7 * sum(rows)  # the lazy search left closed loops unchecked

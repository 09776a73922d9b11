"""Brute force on three-parameter boxes: the certified margin against an eigenvalue grid.

* **A textbook loop** (default suite, ~2 s): ``K / (s (s + a)(s + b))`` in unity feedback
  with ``a``, ``b`` and ``K`` uncertain (each entering the state matrix once, so ``M(jw)`` is
  a full 3 x 3 matrix, not rank one). Its characteristic polynomial
  ``s^3 + (a + b) s^2 + a b s + K`` is Hurwitz iff ``(a + b) a b > K`` (Routh-Hurwitz, with
  ``a, b, K > 0``); that expression grows with ``a`` and ``b`` and falls with ``K``, so the
  exact margin is the root of ``(a_lo + b_lo) a_lo b_lo = K_hi`` in the box's scaling: a closed
  form apart from mu and from the grid.
* **The booster** (slow, ~40 s of CPU): the attitude gain +-30 %, the normal force +-10 %
  and the first bending frequency +-5 % at 80 s (``booster_flight``), certified between
  frequency points; the grid of the LFT's closed-loop eigenvalues (cheap), and the directly
  built loop (``direct_loop``: no LFT, no mu) at the grid's first unstable points, at the
  certified box's vertices and at Monte Carlo points inside it.

In both: no grid point inside the box scaled to the certified lower bound is unstable, and
the grid finds instability within one spacing above the verified upper bound.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

from flexdyn.control.robust.frequency import guaranteed_peak
from flexdyn.control.robust.mu import Block

A0, B0, K0 = 1.0, 2.0, 2.0  # nominal a, b, K
WA, WB, WK = 0.2, 0.2, 0.5  # relative ranges: a, b +-20 %, K +-50 %


def _textbook():
    """``x1' = -a x1 - K x3, x2' = x1 - b x2, x3' = x2`` and its LFT in ``d = (d_a, d_b, d_K)``."""
    a = np.array([[-A0, 0.0, -K0], [1.0, -B0, 0.0], [0.0, 1.0, 0.0]])
    b = np.zeros((3, 3))
    b[0, 0], b[1, 1], b[0, 2] = -A0 * WA, -B0 * WB, -K0 * WK
    return a, b, np.eye(3)


def _closed_form() -> float:
    def hurwitz(k: float) -> float:
        lo_a, lo_b = A0 * (1 - WA * k), B0 * (1 - WB * k)
        return (lo_a + lo_b) * lo_a * lo_b - K0 * (1 + WK * k)

    return float(brentq(hurwitz, 0.0, 1.99, xtol=1e-14))


def _max_real(a, b, c, ds):
    """Largest real part of ``A + B diag(d) C`` for each row ``d`` of ``ds`` (vectorised)."""
    mats = a[None] + np.einsum("ij,kj,jl->kil", b, ds, c)
    return np.max(np.linalg.eigvals(mats).real, axis=1)


@pytest.fixture(scope="module")
def textbook():
    a, b, c = _textbook()
    assert np.allclose(np.poly(a), [1.0, A0 + B0, A0 * B0, K0])  # the realisation's polynomial
    blocks = [Block("real", 1)] * 3

    # the upper side: the first eigenvalue crossing along each of the box's vertex
    # directions (bisection), the nearest kept, then verified
    def first_crossing(u):
        lo, hi = 0.0, 3.0
        if _max_real(a, b, c, (hi * u)[None])[0] < 0:
            return np.inf
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if _max_real(a, b, c, (mid * u)[None])[0] >= 0 else (mid, hi)
        return hi

    dirs = [np.array(s_) for s_ in itertools.product((-1.0, 1.0), repeat=3)]
    upper, u = min(((first_crossing(x), x) for x in dirs), key=lambda t: t[0])
    # the certified lower bound, as robust_margin computes it: 2 % complex regularisation,
    # a target 1.04 / upper (room between frequency points)
    eps = 0.02
    reg = (np.hstack([b, b]), np.vstack([c, eps * c]), np.zeros((6, 6)))
    search = guaranteed_peak(
        a, *reg, blocks + [Block("complex", 1)] * 3, tolerance=0.01, target=1.04 / upper
    )
    return (a, b, c), u, upper, search


def test_textbook_bounds_bracket_the_closed_form(textbook):
    (a, b, c), u, upper, search = textbook
    exact = _closed_form()
    lower = 1 / search.bound
    assert search.guaranteed, search.how
    assert lower <= exact <= upper * (1 + 1e-12)
    assert (upper - lower) / lower < 0.05
    # verified: stable just inside the destabilising point, unstable just past it
    assert _max_real(a, b, c, (0.99 * upper * u)[None])[0] < 0
    assert _max_real(a, b, c, (1.01 * upper * u)[None])[0] > 0


def test_textbook_grid_never_contradicts_the_certified_bound(textbook):
    (a, b, c), _u, upper, search = textbook
    lower = 1 / search.bound
    k = 1.1 * upper
    g = np.linspace(-k, k, 31)
    ds = np.array(list(itertools.product(g, g, g)))
    unstable = np.max(np.abs(ds[_max_real(a, b, c, ds) >= 0]), axis=1)
    spacing = g[1] - g[0]
    assert unstable.size, "the grid must reach past the destabilising point"
    assert unstable.min() >= lower
    assert unstable.min() <= upper + spacing
    # the closed form's vertex is the grid's first instability, to one spacing
    assert abs(unstable.min() - _closed_form()) <= spacing


@pytest.fixture(scope="module")
def booster():
    from flexdyn.app.vehicle.load import embedded_path, load_vehicle
    from flexdyn.control.launch.schedule import frozen_points
    from flexdyn.control.robust import UncertainSpec, robust_margin
    from flexdyn.control.robust.lft import build_lft

    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [
        UncertainSpec("flight.attitude_gain", 30),
        UncertainSpec("flight.normal_force", 10),
        UncertainSpec("flight.frequencies[1]", 5),
    ]
    m = robust_margin(v, pt, specs, max_points=400, worst_case=False)
    return v, pt, m, build_lft(v, pt, m.params)


def _direct_stable(v, pt, m, d) -> bool:
    from flexdyn.control.robust.lft import direct_loop

    vals = {p.key: p.value(float(x)) for p, x in zip(m.params, d, strict=True)}
    return direct_loop(v, pt, vals, v.weights(pt)).is_stable()


@pytest.mark.slow  # the certified margin with a bending frequency: ~40 s of CPU
def test_booster_three_parameters_against_the_grid(booster):
    v, pt, m, lft = booster
    assert m.certified and m.search.guaranteed, m.search.how
    assert m.repetitions == {
        "flight.attitude_gain": 1,
        "flight.normal_force": 1,
        "flight.frequencies[1]": 2,
    }
    assert m.lower <= m.upper and m.gap < 0.05
    k = 1.1 * m.upper
    g = np.linspace(-k, k, 25)
    ds = np.array(list(itertools.product(g, g, g)))
    stable = np.array([lft.is_stable(d) for d in ds])
    norm = np.max(np.abs(ds), axis=1)
    spacing = g[1] - g[0]
    assert not stable.all(), "the grid must reach past the destabilising point"
    assert norm[~stable].min() >= m.lower
    assert norm[~stable].min() <= m.upper + spacing
    # the directly built loop: the grid's first unstable points are unstable, the certified
    # box's vertices and Monte Carlo points inside it stable
    for d in ds[~stable][np.argsort(norm[~stable])[:6]]:
        assert not _direct_stable(v, pt, m, d)
    for s in itertools.product((-1.0, 1.0), repeat=3):
        assert _direct_stable(v, pt, m, m.lower * np.array(s))
    for d in np.random.default_rng(3).uniform(-m.lower, m.lower, (30, 3)):
        assert _direct_stable(v, pt, m, d)

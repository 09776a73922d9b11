"""Branch and bound over the parameter box (``control/robust/branch.py``) against brute force.

* the re-centred LFT equals the loop at the same point (booster_flight 80 s, four parameters,
  two repeated) to round-off: ``F_u(M, Delta_c + Delta_r Delta') = F_u(M', Delta')``;
* a 2 x 2 complex matrix with two real scalars where the D-G bound alone is 43 % loose: the
  exact real mu comes from solving ``det(I - M diag(d1, d2)) = 0`` along a fine grid of
  ``d1`` (a second method: the determinant's closed form, no mu); branch and bound tightens
  the bound to within 3 % of it, never past it nor past a verified singular ``Delta``;
* a dynamic loop ``x' = (-I + Delta M0) x``: the box at 0.97 of the eigenvalue brute force's
  margin, split at once, is proved by leaves that cover it; the box at 1.03 of it is never
  "proved".
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from flexdyn.app.vehicle.load import embedded_path, load_vehicle
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec
from flexdyn.control.robust.branch import point_margin, prove_box, recentre
from flexdyn.control.robust.lft import build_lft
from flexdyn.control.robust.mu import Block, mu_lower_bound, mu_upper_bound
from flexdyn.control.robust.uncertain import resolve

#: D-G bound 1 / 0.5242 against the exact 1 / 0.9215 (a random search's worst of 400)
M2 = np.array(
    [
        [0.6712082840299992 - 0.06808546857700702j, -0.11748121995916948 - 2.254438505828045j],
        [0.814926491005787 + 1.569383790963872j, -1.1402305085623168 + 1.4462136438155606j],
    ]
)


def _exact_k2(m: np.ndarray) -> float:
    """``min max(|d1|, |d2|)`` on ``det(I - M diag(d)) = 0``, ``d`` real: ``d2(d1)`` in closed
    form, its imaginary part's sign changes on a fine grid of ``d1`` (refined linearly)."""
    b, c, e = -m[0, 0], -m[1, 1], np.linalg.det(m)
    d1 = np.linspace(-5, 5, 400_001)
    d2 = -(1 + b * d1) / (c + e * d1)
    im = d2.imag
    best = np.inf
    for i in np.where(np.sign(im[:-1]) != np.sign(im[1:]))[0]:
        x = d1[i] + im[i] / (im[i] - im[i + 1]) * (d1[i + 1] - d1[i])
        y = -(1 + b * x) / (c + e * x)
        if abs(y.imag) < 1e-6 * max(1.0, abs(y)):
            best = min(best, max(abs(x), abs(y.real)))
    return float(best)


def test_recentred_lft_is_the_loop_at_the_same_point():
    v = load_vehicle(embedded_path("booster_flight")).launch
    assert v is not None
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [
        UncertainSpec("flight.attitude_gain", 30),
        UncertainSpec("flight.normal_force", 10),
        UncertainSpec("flight.frequencies", 5),
    ]
    lft = build_lft(v, pt, resolve(v, pt, specs))
    rng = np.random.default_rng(3)
    k = len(lft.params)
    for _ in range(4):
        cen, rad = rng.uniform(-1, 1, k), rng.uniform(0.1, 1, k)
        a, b, c, d = recentre(lft.A, lft.B, lft.C, lft.D, lft.channel_param, cen, rad)
        dp = rng.uniform(-1, 1, k)
        dl = dp[lft.channel_param]
        closed = a + (b * dl) @ np.linalg.solve(np.eye(dl.size) - d * dl, c)
        ref = lft.closed_loop(cen + rad * dp)
        assert np.max(np.abs(closed - ref)) <= 1e-9 * np.max(np.abs(ref))


def test_point_branch_and_bound_tightens_to_the_exact_real_mu():
    blocks = [Block("real"), Block("real")]
    exact = _exact_k2(M2)
    dg = 1.0 / mu_upper_bound(M2, blocks).value
    lb, delta = mu_lower_bound(M2, blocks)
    assert delta is not None
    assert np.linalg.svd(np.eye(2) - M2 @ delta, compute_uv=False)[-1] < 1e-7
    assert dg < 0.6 * exact  # the D-G bound alone is loose here
    assert abs(1 / lb - exact) < 1e-4 * exact  # the singular Delta is the exact one
    k = point_margin(M2, np.array([0, 1]), blocks, upper=1 / lb, tolerance=0.02)
    assert dg < k <= exact * (1 + 1e-9)
    assert k >= 0.97 * exact


# x' = (-I + Delta M0) x, M(s) = M0 / (s + 1); its margin by brute force over rays of the
# closed loop's eigenvalues (no mu)
M0 = np.array([[-0.4, 1.6], [-1.3, 0.9]])


def _brute_margin() -> float:
    best = np.inf
    for tup in itertools.product(*[np.linspace(-1, 1, 41)] * 2):
        u = np.array(tup)
        if np.max(np.abs(u)) < 1:
            continue

        def unstable(k: float, u: np.ndarray = u) -> bool:
            return bool(np.max(np.linalg.eigvals(-np.eye(2) + np.diag(k * u) @ M0).real) >= 0)

        lo, hi = 0.0, 4.0
        if not unstable(hi):
            continue
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
        best = min(best, hi)
    return float(best)


@pytest.fixture(scope="module")
def dynamic():
    sys = (-np.eye(2), np.eye(2), M0.copy(), np.zeros((2, 2)))
    return sys, [Block("real"), Block("real")], _brute_margin()


def test_split_box_below_the_margin_is_proved(dynamic):
    sys, blocks, k_true = dynamic
    k = 0.97 * k_true
    one = np.ones(2)
    proof = prove_box(sys, np.array([0, 1]), blocks, -k * one, k * one, regularization=0.0,
                      max_leaves=6, split_at_rad_s=0.0, max_points=100)  # fmt: skip
    assert proof.proved, proof
    assert len(proof.leaves) >= 2 and all(g and bd < 1 for _, _, bd, g in proof.leaves)
    # the leaves cover the box: their volumes add up to it
    vol = sum(float(np.prod(hi - lo)) for lo, hi, _, _ in proof.leaves)
    assert vol == pytest.approx(float(np.prod(2 * k * one)), rel=1e-12)


def test_box_past_the_margin_is_never_proved(dynamic):
    sys, blocks, k_true = dynamic
    k = 1.03 * k_true
    one = np.ones(2)
    proof = prove_box(sys, np.array([0, 1]), blocks, -k * one, k * one, regularization=0.0,
                      max_leaves=4, max_points=100)  # fmt: skip
    assert not proof.proved


@pytest.mark.slow  # ~8 s of CPU: 40 directions scanned at 200 scalings
def test_destabilising_search_is_not_beaten_by_brute_force():
    """The search's point (directions and Nelder-Mead) against every vertex and edge point of
    the box scanned finely (booster_flight 80 s, gain and normal force)."""
    from flexdyn.control.robust.destabilise import brute_force, destabilise

    v = load_vehicle(embedded_path("booster_flight")).launch
    assert v is not None
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.normal_force", 10)]
    lft = build_lft(v, pt, resolve(v, pt, specs))
    t, u = destabilise(lft, None, 8.0, 0)
    assert u is not None and not lft.is_stable(1.001 * t * u) and lft.is_stable(0.999 * t * u)
    tb, _ = brute_force(lft, 1.05 * t, edge_points=9, scan=200)
    assert t <= tb * (1 + 1e-3)  # the search finds the brute force's point or a smaller one


@pytest.mark.slow  # ~20 s of CPU: three frequency searches
def test_margin_branch_and_bound_never_proves_past_the_destabilising_point():
    """``gap = 0``: the box to prove is the verified destabilising scaling itself (gain and
    normal force at 80 s; one parameter alone is exact and never branches): a leaf stays
    open, the lower bound and ``certified`` stay the whole box's search's."""
    from flexdyn.control.robust import robust_margin

    v = load_vehicle(embedded_path("booster_flight")).launch
    assert v is not None
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 30), UncertainSpec("flight.normal_force", 10)]
    m = robust_margin(v, pt, specs, worst_case=False, gap=0.0, branch_leaves=2)
    assert m.verified and m.branch is not None
    assert not m.branch.proved and m.branch.open_leaves
    assert m.lower < m.upper  # the search's own bound, not the branch and bound's goal
    assert m.certified == m.search.guaranteed
    one = robust_margin(v, pt, specs[:1], worst_case=False, gap=0.0, branch_leaves=2)
    assert one.branch is None and one.lower == pytest.approx(one.upper, rel=1e-6)


@pytest.mark.slow  # ~15 s of CPU: three frequency searches
def test_several_regularisations_keep_the_best_guaranteed_bound():
    """``regularization=(0.002, 0.02)``: a search per value, the guaranteed and lower bound
    kept; never worse than the default's alone, and still below the verified point."""
    from flexdyn.control.robust import robust_margin

    v = load_vehicle(embedded_path("booster_flight")).launch
    assert v is not None
    pt = frozen_points(v.schedule, [80.0])[0]
    specs = [UncertainSpec("flight.attitude_gain", 20), UncertainSpec("flight.normal_force", 10)]
    one = robust_margin(v, pt, specs, worst_case=False, gap=0.0)
    both = robust_margin(v, pt, specs, worst_case=False, gap=0.0, regularization=(0.002, 0.02))
    assert both.certified and one.certified
    assert both.lower >= one.lower * (1 - 1e-12)
    assert both.lower <= both.upper

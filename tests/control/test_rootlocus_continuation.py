"""Root loci of a large loop by continuation on 1 + x L(s), against one eigen-solve per gain."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from flexdyn import PitchLoop, load_vehicle
from flexdyn.control.locus.continuation import continued_eigenvalues
from flexdyn.control.rootlocus import closed_loop_eigenvalues


@pytest.fixture(scope="module")
def big():
    p = load_vehicle("booster").autopilot
    j = np.arange(1, 21)
    params = replace(
        p,
        omega_rad_s=tuple(5.039 + 6.95 * (j - 1)),
        damping_ratio=(0.005,) * 20,
        force_coefficients=tuple(26.355 / j),
        inertia_coefficients=tuple(0.044 / j),
    )
    return PitchLoop(params, tuple(((-1.0) ** j) * 0.0025 / j))


def test_closed_form_loop_is_the_state_space_loop(big):
    a, b, c = big.matrices()
    s = np.array([0.3 + 1j, 2 + 17j, -1 + 50j, 0.01 + 5.04j])
    lv, dl = big.loop_and_derivative(s)
    ref = np.array([c @ np.linalg.solve(z * np.eye(a.shape[0]) - a, b) for z in s])
    np.testing.assert_allclose(lv, ref, rtol=1e-12)
    h = 1e-4
    stencil = (
        -big.loop_and_derivative(s + 2 * h)[0]
        + 8 * big.loop_and_derivative(s + h)[0]
        - 8 * big.loop_and_derivative(s - h)[0]
        + big.loop_and_derivative(s - 2 * h)[0]
    ) / (12 * h)
    np.testing.assert_allclose(dl, stencil, rtol=1e-8)


def test_continued_roots_equal_the_eigenvalues_at_every_gain(big):
    a, b, c = big.matrices()
    gains = np.concatenate([[0.0], np.geomspace(1e-3, 50.0, 300)])
    cont, sep, n_eig = continued_eigenvalues(a, b, c, gains, big.loop_and_derivative)
    assert n_eig < 20  # continued almost everywhere
    eig = closed_loop_eigenvalues(a, b, c, gains)
    for k in range(gains.size):
        d = np.min(np.abs(cont[k][:, None] - eig[k][None, :]), axis=1)
        assert np.all(d <= 1e-9 * np.maximum(np.abs(cont[k]), 1.0)), k
    for k in range(1, gains.size):  # a set, not just near points (gain 0 has a double root)
        match = np.argmin(np.abs(cont[k][:, None] - eig[k][None, :]), axis=1)
        assert np.unique(match).size == a.shape[0], k
        # each root's separation is its distance to the nearest other eigenvalue
        d = np.abs(eig[k][:, None] - eig[k][None, :]) + np.diag(np.full(a.shape[0], np.inf))
        np.testing.assert_allclose(sep[k], d.min(axis=1)[match], rtol=1e-6, atol=1e-9)


def test_root_locus_with_and_without_continuation_agree(big):
    """The same locus (gains, branches, crossings) whichever way the roots were found."""
    from flexdyn.control.rootlocus import root_locus

    a, b, c = big.matrices()
    poles, names = big.open_loop_poles()
    gains = np.geomspace(1e-3, 20.0, 150)
    fast = root_locus(
        a, b, c, gains=gains, labels=names, label_poles=poles, loop=big.loop_and_derivative
    )
    slow = root_locus(a, b, c, gains=gains, labels=names, label_poles=poles)
    np.testing.assert_allclose(fast.gains, slow.gains)
    # row by row as sets: off the double pole at 0 the two rigid branches are
    # interchangeable, and either order is a valid tracking
    np.testing.assert_allclose(
        np.sort_complex(np.round(fast.roots, 7)), np.sort_complex(np.round(slow.roots, 7))
    )
    assert [(x.label, round(x.gain, 9)) for x in fast.crossings] == [
        (x.label, round(x.gain, 9)) for x in slow.crossings
    ]


def test_zero_error_coefficients_take_the_eigenvalue_path(big):
    """With a_j = 0 a bending pair is unobservable (a pole of A, not of L): no continuation."""
    nominal = big.with_(error_coefficients=(0.0,) * big.params.n_modes)
    locus = nominal.root_locus(x_max=5.0)
    bend = [k for k, n in enumerate(locus.labels) if n == "bending 1"]
    np.testing.assert_allclose(locus.roots[:, bend[0]], locus.roots[0, bend[0]])


def test_polished_rows_are_the_eigenvalues_and_refuse_a_lost_root(big):
    """Interpolated guesses polished at once give the eigenvalues; a guess that sends two
    Newton runs to one root (a root lost) is refused, not kept."""
    from flexdyn.control.locus.continuation import polished_rows

    a, b, c = big.matrices()
    ends = closed_loop_eigenvalues(a, b, c, np.array([0.30, 0.32, 2.0, 2.05]))
    e0, e1 = ends[[0, 2]], ends[[1, 3]]
    cols = np.argmin(np.abs(e0[:, :, None] - e1[:, None, :]), axis=2)
    guess = 0.5 * (e0 + np.take_along_axis(e1, cols, axis=1))
    mids = np.array([0.31, 2.025])
    z, sep, ok = polished_rows(a, b, c, mids, guess, big.loop_and_derivative)
    assert ok.all()
    ref = closed_loop_eigenvalues(a, b, c, mids)
    for k in range(2):
        d = np.min(np.abs(z[k][:, None] - ref[k][None, :]), axis=1)
        assert np.all(d <= 1e-10 * np.maximum(np.abs(ref[k]), 1.0))
        brute = np.abs(z[k][:, None] - z[k][None, :]) + np.diag(np.full(z.shape[1], np.inf))
        np.testing.assert_allclose(sep[k], brute.min(axis=1), rtol=1e-12)
    lost = guess.copy()
    lost[0, 1] = lost[0, 0]  # two guesses on one root
    _, _, ok = polished_rows(a, b, c, mids, lost, big.loop_and_derivative)
    assert not ok[0] and ok[1]


def test_branch_roots_follow_the_nearest_eigenvalue(big):
    from flexdyn.control.locus.continuation import branch_roots

    a, b, c = big.matrices()
    x = np.array([0.5, 1.0, 3.0])
    ev = closed_loop_eigenvalues(a, b, c, x)
    pick = ev[np.arange(3), [0, 3, 10]]  # three bending roots, at 102 to 137 rad/s
    # each sits within 3e-4 rad/s of its pole: start a tenth of that away
    poles, _ = big.open_loop_poles()
    dist = np.min(np.abs(pick[:, None] - poles[None, :]), axis=1)
    z, ok = branch_roots(x, pick + 0.1 * dist * np.exp(0.7j), big.loop_and_derivative)
    assert ok.all()
    np.testing.assert_allclose(z, pick, rtol=1e-12)


def test_separations_of_a_single_root_and_of_pairs():
    from flexdyn.control.locus.continuation import separations

    np.testing.assert_array_equal(separations(np.array([[1 + 1j], [2.0]])), np.inf)
    e = np.array([[0.0, 3.0, 3 + 4j], [1j, -1j, 5.0]])
    np.testing.assert_allclose(separations(e), [[3.0, 3.0, 4.0], [2.0, 2.0, np.sqrt(26.0)]])

"""The compiled root locus (engine="numba") against eigenvalues per gain, written apart, and
against analytic loci: a breakaway (a double root), a double pole, roots going to infinity,
an axis crossing at a known gain; and against the numpy path it must reproduce."""

from __future__ import annotations

import numpy as np
import pytest

from _locus_cases import breakaway_error, companion, worst_against_eigenvalues
from flexdyn import PitchLoop, load_vehicle
from flexdyn.control.rootlocus import root_locus
from flexdyn.exceptions import InputError

pytest.importorskip("numba")


def took_the_compiled_pass(a, b, c, gains) -> None:
    """The compiled pass vouched for this locus itself (no hand-back to numpy)."""
    from flexdyn.control.locus.fast import fast_root_locus

    g = np.unique(np.concatenate([[0.0], gains, [1.0]]))
    ev = np.linalg.eigvals(a)
    row0 = ev[np.lexsort((ev.imag, ev.real))]
    assert fast_root_locus(a, b, c, g, row0, 0.3, max(1.0, np.abs(ev).max()), 20000) is not None


def test_booster_locus_is_the_eigenvalues_and_the_numpy_locus():
    loop = PitchLoop(load_vehicle("booster").autopilot, (-0.00204, -0.00274))
    gains = np.geomspace(1e-3, 50.0, 500)
    fast = loop.root_locus(gains=gains, engine="numba")
    ref = loop.root_locus(gains=gains, engine="numpy")
    a, b, c = loop._abc
    took_the_compiled_pass(a, b, c, gains)
    assert worst_against_eigenvalues(a, b, c, fast.gains, fast.roots) < 1e-10
    assert np.all(np.diff(fast.gains) > 0) and set(gains) <= set(fast.gains)
    assert fast.labels == ref.labels
    # the same crossings (a conjugate pair may sit in either of its two columns)
    key = lambda cr: (cr.label, cr.direction, round(cr.gain, 6))  # noqa: E731
    assert sorted(map(key, fast.crossings)) == sorted(map(key, ref.crossings))
    for f, r in zip(sorted(fast.crossings, key=key), sorted(ref.crossings, key=key), strict=True):
        assert f.gain == pytest.approx(r.gain, rel=1e-10)
        assert f.omega_rad_s == pytest.approx(r.omega_rad_s, rel=1e-10)
    # continuous columns: each root moves less than its separation between gains
    step = np.abs(np.diff(fast.roots, axis=0))
    assert np.all(step.max(axis=1) < 0.5 * np.abs(fast.roots).max())


def test_breakaway_and_roots_to_infinity_are_analytic():
    # 1 / (s (s + 2)): s^2 + 2 s + x = 0, a double root at x = 1 (s = -1), then
    # -1 +- j sqrt(x - 1) (the pair leaves along Re s = -1 to infinity)
    a, b, c = companion([1.0], [1.0, 2.0, 0.0])
    rl = root_locus(a, b, c, gains=np.linspace(0.0, 400.0, 301), engine="numba")
    took_the_compiled_pass(a, b, c, np.linspace(0.0, 400.0, 301))
    assert breakaway_error(rl) <= 1.0
    assert np.abs(rl.roots[-1]).max() > 19.0  # gone towards infinity (|s| = sqrt(x))
    assert rl.crossings == ()


def test_double_pole_crossing_at_the_routh_gain():
    # 1 / (s (s + 1) (s + 2)): s^3 + 3 s^2 + 2 s + x, on the axis at x = 6, w = sqrt(2)
    a, b, c = companion([1.0], [1.0, 3.0, 2.0, 0.0])
    rl = root_locus(a, b, c, x_max=50.0, engine="numba")
    took_the_compiled_pass(a, b, c, rl.gains)
    (up, down) = sorted(rl.crossings, key=lambda cr: cr.branch)
    for cr in (up, down):
        assert cr.gain == pytest.approx(6.0, rel=1e-10)
        assert cr.omega_rad_s == pytest.approx(np.sqrt(2.0), rel=1e-10)
        assert cr.direction == "unstable"
    # (s + 3) / (s^2 (s + 10)): a double pole at 0 (a Jordan block), the pair leaves it
    a, b, c = companion([1.0, 3.0], [1.0, 10.0, 0.0, 0.0])
    gains = np.geomspace(1e-4, 1e4, 200)
    rl = root_locus(a, b, c, gains=gains, engine="numba")
    took_the_compiled_pass(a, b, c, gains)
    assert worst_against_eigenvalues(a, b, c, rl.gains[1:], rl.roots[1:]) < 1e-9
    ref = root_locus(a, b, c, gains=gains, engine="numpy")
    assert len(rl.crossings) == len(ref.crossings)


def test_what_the_pass_cannot_vouch_for_goes_to_numpy(monkeypatch):
    a, b, c = companion([1.0], [1.0, 3.0, 2.0, 0.0])
    zero = root_locus(a, b, 0.0 * c, x_max=5.0, engine="numba")  # no loop: no product form
    ref = root_locus(a, b, 0.0 * c, x_max=5.0, engine="numpy")
    assert np.array_equal(zero.gains, ref.gains) and np.array_equal(zero.roots, ref.roots)
    with pytest.raises(InputError, match="engine"):
        root_locus(a, b, c, engine="fortran")  # type: ignore[arg-type]
    monkeypatch.setattr("flexdyn.control.locus.fast.available", lambda: False)
    with pytest.raises(InputError, match="numba"):
        root_locus(a, b, c, engine="numba")

"""Newton on groups of roots at once, and the argument principle on all four sides at once,
against what they replace (written apart here) and against a polynomial's roots."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn.exceptions import ContourError, ConvergenceError
from flexdyn.numerics.contour import Rectangle, _edge_winding, winding
from flexdyn.numerics.simultaneous import newton_simultaneous


def test_a_cluster_of_roots_from_nearby_starts_is_the_polynomials():
    roots = np.array([1.0 + 2j, 1.0001 + 2j, 1.0 + 2.0001j, -3.0 + 0.5j, 4.0 - 1j])

    def fdf(z):  # the product form: the roots known exactly
        d = z[:, None] - roots[None, :]
        others = [np.prod(np.delete(d, i, axis=1), axis=1) for i in range(roots.size)]
        return np.prod(d, axis=1), np.sum(others, axis=0)

    # the first three start together (one group); apart, plain Newton would merge them
    start = np.array([1.0 + 2.00003j, 1.00003 + 2j, 1.00002 + 2.00002j, -2.9 + 0.5j, 3.9 - 1j])
    got = newton_simultaneous(fdf, start, [0, 0, 0, 1, 2], tol=1e-12)
    assert np.abs(np.sort_complex(got) - np.sort_complex(roots)).max() < 1e-12
    assert len({complex(np.round(z, 7)) for z in got}) == 5
    with pytest.raises(ConvergenceError):  # a function without roots never settles
        newton_simultaneous(lambda z: (np.exp(z), np.exp(z)), [0.1j, 0.2j], [0, 0], max_iter=5)


def sides(f, df, rect, n_start=32):
    """The side-by-side walk the batched one replaces."""
    corners = [
        complex(rect.re_min, rect.im_min),
        complex(rect.re_max, rect.im_min),
        complex(rect.re_max, rect.im_max),
        complex(rect.re_min, rect.im_max),
    ]
    phase, quad, used = 0.0, 0j, 0
    for k in range(4):
        p, q, u = _edge_winding(
            lambda z: (f(z), df(z)), corners[k], corners[(k + 1) % 4], n_start, 400_000
        )
        phase, quad, used = phase + p, quad + q, used + u
    return phase, quad, used


def test_all_sides_at_once_count_as_side_by_side():
    # sinh's zeros j n pi, and a pair 1e-9 outside an edge: the same samples, the same count
    for f, df, rect, count in (
        (np.sinh, np.cosh, Rectangle(-1, 1, -10.5, 10.5), 7),
        (
            lambda z: (z - (1.1 + 3.3j)) * (z - (1.1 + 3.3000001j)),
            lambda z: 2 * z - (2.2 + 6.6000001j),
            Rectangle(-1, 1.1 - 1e-9, 0, 10),
            0,
        ),
    ):
        w = winding(f, rect, df=df)
        phase, quad, used = sides(f, df, rect)
        assert w.count == count == round(phase / (2 * np.pi))
        assert w.points == used
        assert w.quadrature == pytest.approx(quad.imag / (2 * np.pi), abs=1e-12)
    # a zero on a side: the error names the side-by-side walk's point
    with pytest.raises(ContourError) as err:
        winding(lambda z: z - 0.5j, Rectangle(0.0, 1.0, 0.0, 1.0), df=np.ones_like)
    assert err.value.z is not None and abs(err.value.z - 0.5j) < 1e-6

"""A member's end matrices at many frequencies in one pass (every point's own number of
segment doublings) are bit for bit those computed one point at a time."""

from __future__ import annotations

import numpy as np

from flexdyn.structures.ports.derivative import member_matrices_and_derivative
from flexdyn.structures.ports.member import Field, member_matrices


def fields():
    return (
        Field.string(100.0, 0.25, 2.0),
        Field.beam(2.1e4, 0.5, 3.0),
    )


def test_many_points_at_once_are_each_point_alone():
    # from 0.1 to 3000 rad/s: the doublings run from 0 to several
    w = np.geomspace(0.1, 3000.0, 41)
    for fld in fields():
        for s in (1j * w, -0.05 * w + 1j * w):  # on the axis (real arithmetic) and off it
            allat = member_matrices(fld, s)
            for i in range(0, s.size, 5):
                one = member_matrices(fld, s[i : i + 1])
                assert np.array_equal(allat.d[i], one.d[0])
                assert np.array_equal(allat.q[i], one.q[0])
                assert allat.clamped_count[i] == one.clamped_count[0]
            d, q, c, dd, dq = member_matrices_and_derivative(fld, s)
            for i in range(0, s.size, 5):
                d1, q1, c1, dd1, dq1 = member_matrices_and_derivative(fld, s[i : i + 1])
                assert np.array_equal(d[i], d1[0]) and np.array_equal(dd[i], dd1[0])
                assert np.array_equal(q[i], q1[0]) and np.array_equal(dq[i], dq1[0])
                assert c[i] == c1[0]

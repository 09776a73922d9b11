"""ModalModel: reading, writing, interpolation, selection, immutability."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexdyn import InputError, ModalModel


def test_booster_table_and_slope_sign(booster):
    """Table I: 44 stations 0.1..103.3 m; sigma = -dphi/dx to ~1e-4 (theory §4), not +dphi/dx."""
    m = booster.modes
    assert m.n_stations == 44 and m.n_modes == 2
    assert m.span_m == (0.1, 103.3)
    np.testing.assert_allclose(np.diff(m.x_m), 2.4, atol=1e-9)
    resid = m.slope_consistency()
    np.testing.assert_allclose(resid, [1.0e-4, 2.5e-4], rtol=0.25)
    flipped = ModalModel.from_arrays(m.x_m, shapes=m.shapes, slopes=-m.slopes)
    assert np.all(flipped.slope_consistency() > 0.05)


def test_tabulated_values_returned_exactly(booster):
    m = booster.modes
    np.testing.assert_array_equal(
        m.slopes_at([19.3, 48.1, 69.7]),
        [[0.05192, 0.06968], [0.008959, -0.05935], [-0.06559, -0.04374]],
    )
    assert m.shapes_at(2.5).tolist() == [1.0, 1.0]


def test_cubic_interpolation_is_exact_for_cubics():
    x = np.linspace(0.0, 10.0, 11)
    f = 0.3 * x**3 - x**2 + 2.0 * x - 1.0
    m = ModalModel.from_arrays(x, shapes=f[:, None], slopes=(-(0.9 * x**2 - 2 * x + 2))[:, None])
    xi = np.array([0.37, 4.51, 9.99])
    np.testing.assert_allclose(m.shapes_at(xi)[:, 0], 0.3 * xi**3 - xi**2 + 2 * xi - 1, rtol=1e-12)


def test_interpolation_shape_and_span(booster):
    m = booster.modes
    assert m.slopes_at(np.zeros((4, 3)) + 50.0).shape == (4, 3, 2)
    with pytest.raises(InputError, match="outside the tabulated span"):
        m.slopes_at(110.0)
    with pytest.raises(InputError, match="outside"):
        m.shapes_at(0.0)


def test_csv_roundtrip(booster, tmp_path):
    m = booster.modes
    path = tmp_path / "modes.csv"
    m.to_csv(path)
    back = ModalModel.from_csv(path)
    np.testing.assert_array_equal(back.x_m, m.x_m)
    np.testing.assert_array_equal(back.shapes, m.shapes)
    np.testing.assert_array_equal(back.slopes, m.slopes)
    assert not list(tmp_path.glob("*.part"))


def test_select_and_immutability(booster):
    m = booster.modes
    s = m.select([2])
    assert s.n_modes == 1 and s.names == ("mode 2",)
    np.testing.assert_array_equal(s.slopes[:, 0], m.slopes[:, 1])
    assert s.omega_rad_s is not None and s.omega_rad_s.tolist() == [11.99]
    with pytest.raises(ValueError):
        m.slopes[0, 0] = 1.0
    with pytest.raises(AttributeError):
        m.x_m = np.zeros(3)  # type: ignore[misc]
    with pytest.raises(InputError, match="numbered 1..2"):
        m.select([3])
    with pytest.raises(InputError):
        m.select([])


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("x_m,phi1\n0,1\n1,2\n", "needs both phi1 and sigma1"),
        ("x,phi1,sigma1\n0,1,1\n1,2,2\n", "first column must be 'x_m'"),
        ("x_m,phi1,sigma1\n0,1,1\n1,abc,2\n", "must be a number"),
        ("x_m,phi1,sigma1\n0,1,1\n", "at least two stations"),
        ("x_m,foo,sigma1\n0,1,1\n1,2,2\n", "'foo' is not"),
        ("x_m,phi1,sigma1\n1,1,1\n0,2,2\n", "strictly increasing"),
    ],
)
def test_bad_tables(text, match):
    with pytest.raises(InputError, match=match):
        ModalModel.from_csv(io.StringIO(text))


def test_unreadable_file(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        ModalModel.from_csv(tmp_path / "missing.csv")


def test_validation_of_optional_arrays():
    x, s = [0.0, 1.0], [[1.0], [1.0]]
    with pytest.raises(InputError, match=r"omega_rad_s\[0\] = -1.0: must be positive"):
        ModalModel.from_arrays(x, shapes=s, slopes=s, omega_rad_s=[-1.0])
    with pytest.raises(InputError, match="damping_ratio"):
        ModalModel.from_arrays(x, shapes=s, slopes=s, damping_ratio=-0.1)
    with pytest.raises(InputError, match="shape"):
        ModalModel.from_arrays(x, shapes=s, slopes=[[1.0, 2.0], [1.0, 2.0]])


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 103.3))
def test_interpolated_slopes_stay_near_table(booster, x):
    """A cubic spline through the table stays within the local range of tabulated values."""
    m = booster.modes
    i = int(np.searchsorted(m.x_m, x))
    local = m.slopes[max(i - 2, 0) : min(i + 2, m.n_stations)]
    lo, hi = local.min(axis=0), local.max(axis=0)
    span = hi - lo
    v = m.slopes_at(x)
    assert np.all(v >= lo - span) and np.all(v <= hi + span)

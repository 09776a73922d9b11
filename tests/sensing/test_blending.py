"""Processing functions: laws, the booster's numbers, batches, least squares, accelerometers."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from flexdyn import (
    Blender,
    InputError,
    ModalModel,
    SingularLayoutError,
    accelerometer_matrix,
    processing_functions,
    slope_matrix,
)
from flexdyn.sensing.processing import cofactor_weights
from flexdyn.sim.extraction import gyro_outputs

STATIONS = (19.3, 48.1, 69.7)


def test_booster_weights_against_hand_computation(booster):
    """NASA TN D-3109 example, theory §5.2/§5.5, by the 2-mode cofactor formulas.

    With a_i = psi_i1 = (0.05192, 0.008959, -0.06559) and
    b_i = psi_i2 = (0.06968, -0.05935, -0.04374):

        P1 = (a2 b3 - a3 b2)/D = (-0.000391867 - 0.003892767)/D = -0.004284634/D
        P2 = (a3 b1 - a1 b3)/D = (-0.004570311 + 0.002270981)/D = -0.002299330/D
        P3 = (a1 b2 - a2 b1)/D = (-0.003081452 - 0.000624263)/D = -0.003705715/D
        D  = sum of the three numerators = -0.010289679

    so P = (0.416401, 0.223460, 0.360139); the modal rows are
    R1 = (b2 - b3, b3 - b1, b1 - b2)/D = (1.5171, 11.0227, -12.5398) and
    R2 = (a3 - a2, a1 - a3, a2 - a1)/D = (7.2450, -11.4202, 4.1752); cond(Psi) ~ 35.
    """
    b = Blender.attitude(booster.modes, STATIONS)
    np.testing.assert_allclose(b.weights, [0.416401, 0.223460, 0.360139], atol=1.5e-6)
    np.testing.assert_allclose(
        b.modal_rows, [[1.5171, 11.0227, -12.5398], [7.2450, -11.4202, 4.1752]], atol=1e-4
    )
    a1, a2, a3 = 0.05192, 0.008959, -0.06559
    b1, b2, b3 = 0.06968, -0.05935, -0.04374
    d = (a2 * b3 - a3 * b2) + (a3 * b1 - a1 * b3) + (a1 * b2 - a2 * b1)
    assert d == pytest.approx(-0.010289679, rel=1e-7)
    np.testing.assert_allclose(
        b.weights,
        [(a2 * b3 - a3 * b2) / d, (a3 * b1 - a1 * b3) / d, (a1 * b2 - a2 * b1) / d],
        rtol=1e-12,
    )
    assert 34 < b.condition_number < 36


def test_laws_on_booster(booster):
    b = Blender.attitude(booster.modes, STATIONS)
    psi = booster.modes.slopes_at(STATIONS)
    assert b.weights.sum() == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(b.weights @ psi, 0.0, atol=1e-15)
    np.testing.assert_allclose(b.modal_rows.sum(axis=1), 0.0, atol=1e-13)
    np.testing.assert_allclose(b.modal_rows @ psi, np.eye(2), atol=1e-13)


def test_rate_gyros_use_attitude_weights(booster):
    a = Blender.attitude(booster.modes, STATIONS)
    r = Blender.rate(booster.modes, STATIONS)
    np.testing.assert_array_equal(a.rows, r.rows)
    assert r.kind == "rate" and r.channels[0] == "rate"


def test_blending_synthesized_signals_returns_rigid_motion(booster):
    t = np.linspace(0, 20, 2001)
    theta = 0.02 * np.sin(0.8 * t) + 0.001 * t
    q = np.column_stack([0.1 * np.sin(0.8 * t + 1), 0.05 * np.cos(12 * t)])
    y = gyro_outputs(booster.modes, STATIONS, theta, q)
    b = Blender.attitude(booster.modes, STATIONS)
    np.testing.assert_allclose(b.apply(y), theta, atol=1e-15)
    coords = b.coordinates(y)
    np.testing.assert_allclose(coords[:, 1:], q, atol=1e-14)
    with pytest.raises(InputError, match="3 sensors on the last axis"):
        b.apply(y[:, :2])


def _layouts():
    return arrays(np.float64, (3, 2), elements=st.floats(-0.3, 0.3, allow_subnormal=False))


@settings(max_examples=150, deadline=None)
@given(_layouts(), st.floats(0.2, 5.0), st.integers(0, 1))
def test_laws_hypothesis(psi, scale, mode):
    """Weights sum to one, annihilate every modelled slope column, and ignore mode scaling."""
    h = slope_matrix(psi)
    assume(np.linalg.cond(h) < 1e6)
    pf = processing_functions(h)
    assert pf.weights.sum() == pytest.approx(1.0, abs=1e-9)
    np.testing.assert_allclose(pf.weights @ psi, 0.0, atol=1e-9 * np.abs(pf.weights).max())
    scaled = psi.copy()
    scaled[:, mode] *= scale
    pf2 = processing_functions(slope_matrix(scaled))
    np.testing.assert_allclose(pf2.weights, pf.weights, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(
        pf2.modal_rows[mode] * scale, pf.modal_rows[mode], rtol=1e-6, atol=1e-8
    )
    np.testing.assert_allclose(cofactor_weights(h), pf.weights, rtol=1e-6, atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.1, 103.3), min_size=3, max_size=3, unique=True))
def test_layouts_from_table_hypothesis(booster, stations):
    """Any booster layout that is not nearly singular satisfies the laws."""
    m = booster.modes
    psi = m.slopes_at(stations)
    assume(np.linalg.cond(slope_matrix(psi)) < 1e5)
    b = Blender.attitude(m, stations)
    assert b.weights.sum() == pytest.approx(1.0, abs=1e-9)
    np.testing.assert_allclose(b.weights @ psi, 0.0, atol=1e-9 * b.condition_number)


def test_batch_equals_per_layout():
    rng = np.random.default_rng(1)
    psi = rng.uniform(-0.2, 0.2, size=(4, 5, 3, 2))
    pf = processing_functions(slope_matrix(psi))
    assert pf.weights.shape == (4, 5, 3)
    assert pf.modal_rows.shape == (4, 5, 2, 3)
    assert pf.condition_number.shape == (4, 5)
    for i, j in [(0, 0), (3, 4), (2, 1)]:
        inv = np.linalg.inv(slope_matrix(psi[i, j]))
        np.testing.assert_allclose(pf.inverse[i, j], inv, rtol=1e-12, atol=1e-12)
        assert pf.condition_number[i, j] == pytest.approx(np.linalg.cond(slope_matrix(psi[i, j])))


def test_batch_singular_handling():
    psi = np.array(
        [[[0.1, 0.2], [0.1, 0.2], [0.3, -0.1]], [[0.05, 0.07], [0.01, -0.06], [-0.07, -0.04]]]
    )
    with pytest.raises(SingularLayoutError, match=r"layout \(0,\) of the batch"):
        processing_functions(slope_matrix(psi))
    pf = processing_functions(slope_matrix(psi), on_singular="nan")
    assert np.all(np.isnan(pf.weights[0])) and np.isnan(pf.condition_number[0])
    assert pf.weights[1].sum() == pytest.approx(1.0)


def test_singular_layout_names_stations_and_condition():
    x = np.array([0.0, 1.0, 2.0, 3.0])
    # the mode's slope is the same at 1 and 3 m and at 0 and 2 m: a 2-mode layout of
    # 0, 1, 2 with linear dependence
    slopes = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.3, 0.4]])
    m = ModalModel.from_arrays(x, shapes=slopes, slopes=slopes)
    with pytest.raises(SingularLayoutError) as info:
        Blender.attitude(m, [0.0, 1.0, 2.0])
    assert info.value.stations_m == (0.0, 1.0, 2.0)
    assert info.value.condition_number > 1e8
    assert "0.0, 1.0, 2.0" in str(info.value) and "condition number" in str(info.value)


def test_duplicate_station_is_singular(booster):
    with pytest.raises(SingularLayoutError, match="same station 48.1"):
        Blender.attitude(booster.modes, [19.3, 48.1, 48.1])


def test_too_few_sensors_states_the_rule(booster):
    with pytest.raises(InputError, match=r"2 bending mode\(s\) need at least 3 gyros \(n \+ 1\)"):
        Blender.attitude(booster.modes, [19.3, 48.1])
    with pytest.raises(InputError, match=r"need at least 4 accelerometers \(n \+ 2\)"):
        Blender.accelerometers(booster.modes, STATIONS, x_cg_m=40.0)


def test_least_squares_rejects_bending_and_lowers_noise(booster):
    """Gauss-Markov: the least-squares blend has the smallest noise gain of any exact blend."""
    m = booster.modes
    x = [9.7, 19.3, 48.1, 69.7, 84.1]
    b = Blender.attitude(m, x)
    psi = m.slopes_at(x)
    assert b.weights.sum() == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(b.weights @ psi, 0.0, atol=1e-13)
    from itertools import combinations

    subset_gains = [Blender.attitude(m, list(c)).noise_gain for c in combinations(x, 3)]
    assert b.noise_gain <= min(subset_gains) + 1e-12
    assert b.noise_gain == pytest.approx(float(b.weights @ b.weights))
    # noise weighting: a noisy sensor gets less weight, exactness is kept
    noisy = Blender.attitude(m, x, noise_cov=[1, 1, 1, 1, 100.0])
    assert abs(noisy.weights[-1]) < abs(b.weights[-1])
    np.testing.assert_allclose(noisy.weights @ psi, 0.0, atol=1e-13)
    assert noisy.weights.sum() == pytest.approx(1.0)
    with pytest.raises(InputError, match="positive definite"):
        Blender.attitude(m, x, noise_cov=[1, 1, 1, 1, -1.0])
    with pytest.raises(InputError, match="noise_cov"):
        Blender.attitude(m, x, noise_cov=[1, 1])


def test_accelerometer_properties(booster):
    """Theory §6: translation/pitch rows; nose-up pitch is theta'' = -qP''."""
    m = booster.modes
    x = np.array([9.7, 31.3, 55.3, 84.1])
    xcg = 40.0
    b = Blender.accelerometers(m, x, x_cg_m=xcg)
    assert b.channels[:2] == ("pitch", "translation")
    phi = m.shapes_at(x)
    pitch, trans = b.rows[0], b.rows[1]
    assert trans.sum() == pytest.approx(1.0)
    assert trans @ (x - xcg) == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(trans @ phi, 0.0, atol=1e-12)
    assert pitch.sum() == pytest.approx(0.0, abs=1e-12)
    assert pitch @ (x - xcg) == pytest.approx(-1.0)
    np.testing.assert_allclose(pitch @ phi, 0.0, atol=1e-12)
    # moving the cg by c: P_T -> P_T + c P_P (report sign), P_P unchanged
    c = 5.0
    b2 = Blender.accelerometers(m, x, x_cg_m=xcg + c)
    np.testing.assert_allclose(b2.rows[0], pitch, atol=1e-12)
    np.testing.assert_allclose(b2.rows[1], trans - c * pitch, atol=1e-12)
    # synthesized accelerations
    rng = np.random.default_rng(0)
    qt, qp = rng.normal(size=50), rng.normal(size=50)
    qj = rng.normal(size=(50, 2))
    acc = qt[:, None] + (x - xcg) * qp[:, None] + qj @ phi.T
    np.testing.assert_allclose(b.apply(acc), -qp, atol=1e-12)
    np.testing.assert_allclose(b.coordinates(acc)[:, 1], qt, atol=1e-12)
    h = accelerometer_matrix(x, phi, x_cg_m=xcg)
    assert h.shape == (4, 4)


def test_modes_option(booster):
    b = Blender.attitude(booster.modes, [19.3, 69.7], modes=[1])
    assert b.mode_names == ("mode 1",)
    psi = booster.modes.slopes_at([19.3, 69.7])[:, 0]
    assert b.weights @ psi == pytest.approx(0.0, abs=1e-15)


def test_to_dict_keys(booster):
    d = Blender.attitude(booster.modes, STATIONS).to_dict()
    for key in ("stations", "weights", "modal_rows", "condition_number"):
        assert key in d


@pytest.mark.parametrize("n_modes", [1, 2, 3])
def test_gyro_closed_form_equals_lapack(n_modes):
    """The cofactor closed forms (n <= 2) and LAPACK (n = 3) agree with numpy.linalg.inv."""
    from flexdyn.sensing.processing import gyro_processing

    rng = np.random.default_rng(n_modes)
    psi = rng.uniform(-0.2, 0.2, size=(7, 2, n_modes + 1, n_modes))
    pf = gyro_processing(psi)
    ref = np.linalg.inv(slope_matrix(psi))
    np.testing.assert_allclose(pf.inverse, ref, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(pf.condition_number, np.linalg.cond(slope_matrix(psi)), rtol=1e-9)
    np.testing.assert_allclose(pf.noise_gain, np.sum(ref[..., 0, :] ** 2, axis=-1), rtol=1e-12)
    np.testing.assert_allclose(pf.matrix, slope_matrix(psi))


def test_gyro_closed_form_singular_and_screen():
    """Frobenius screening flags nothing well-conditioned and everything singular."""
    from flexdyn.sensing.processing import gyro_processing

    psi = np.array(
        [
            [[0.1, 0.2], [0.1, 0.2], [0.3, -0.1]],  # two equal rows: exactly singular
            [[0.1, 0.2], [0.1 + 1e-10, 0.2], [0.3, -0.1]],  # cond ~ 1e10
            [[0.05192, 0.06968], [0.008959, -0.05935], [-0.06559, -0.04374]],
        ]
    )
    pf = gyro_processing(psi, on_singular="nan")
    assert pf.singular.tolist() == [True, True, False]
    assert np.isnan(pf.condition_number[:2]).all()
    assert pf.condition_number[2] == pytest.approx(np.linalg.cond(slope_matrix(psi[2])))
    # a layout just inside the threshold is kept: the screen is conservative, the verdict exact
    cond = np.linalg.cond(slope_matrix(psi[1]))
    kept = gyro_processing(psi[1:2], max_condition=cond * 1.01)
    assert not kept.singular.any()
    with pytest.raises(SingularLayoutError):
        gyro_processing(psi[1:2], max_condition=cond * 0.99)


def test_small_matrix_kernels_against_lapack():
    from flexdyn.numerics.small import cond2_small, inv_small, lambda_max_sym

    rng = np.random.default_rng(3)
    for k in (2, 3):
        h = rng.normal(size=(500, k, k))
        inv, det = inv_small(h)
        np.testing.assert_allclose(inv, np.linalg.inv(h), rtol=1e-8, atol=1e-8)
        np.testing.assert_allclose(det, np.linalg.det(h), rtol=1e-10)
        g = np.swapaxes(h, -1, -2) @ h
        np.testing.assert_allclose(lambda_max_sym(g), np.linalg.eigvalsh(g)[:, -1], rtol=1e-12)
        np.testing.assert_allclose(cond2_small(h, inv), np.linalg.cond(h), rtol=1e-8)
    with pytest.raises(ValueError):
        inv_small(np.zeros((2, 4, 4)))

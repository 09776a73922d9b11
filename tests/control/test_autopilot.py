"""The pitch loop: poles, margins and root loci against independent assemblies."""

from __future__ import annotations

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from flexdyn import InputError, PitchLoop
from flexdyn.control.bending_stability import batch_stability, bending_branches


@pytest.fixture(scope="module")
def params(booster):
    return booster.autopilot


def _tf_loop(p, a, x=1.0):
    """Independent assembly: transfer functions multiplied out by python-control."""
    s = control.tf("s")
    f = p.filter_break_rad_s / (s + p.filter_break_rad_s)
    sv = p.servo_break_rad_s / (s + p.servo_break_rad_s)
    plant = p.control_effectiveness / s**2
    for j in range(p.n_modes):
        w, z = p.omega_rad_s[j], p.damping_ratio[j]
        k1, k2 = p.force_coefficients[j], p.inertia_coefficients[j]
        plant = plant + a[j] * (k1 + k2 * s**2) / (s**2 + 2 * z * w * s + w**2)
    return x * p.attitude_gain * (1 + p.rate_ratio_s * s) * f * sv * plant


def _match(a, b):
    a, b = np.sort_complex(np.asarray(a)), np.asarray(b)
    used, out = set(), []
    for z in a:
        k = min((k for k in range(len(b)) if k not in used), key=lambda k: abs(b[k] - z))
        used.add(k)
        out.append(abs(b[k] - z))
    return max(out)


def test_exact_data_gives_rigid_loop_plus_uncoupled_bending(params):
    """a = 0: closed loop = rigid loop's roots (characteristic polynomial by hand) + bending poles."""
    p = params
    wf, ws = p.filter_break_rad_s, p.servo_break_rad_s
    k = p.attitude_gain * wf * ws * p.control_effectiveness
    # s^2 (s + wF)(s + wS) + k (1 + K_R s) = 0
    poly = np.polymul([1, 0, 0], np.polymul([1, wf], [1, ws]))
    poly = np.polyadd(poly, [k * p.rate_ratio_s, k])
    rigid = np.roots(poly)
    bending = np.concatenate(
        [
            np.roots([1, 2 * z * w, w**2])
            for w, z in zip(p.omega_rad_s, p.damping_ratio, strict=True)
        ]
    )
    poles = PitchLoop(p).closed_loop_poles()
    assert _match(np.concatenate([rigid, bending]), poles) < 1e-9
    np.testing.assert_allclose(
        np.sort_complex(rigid), [-30.64, -16.39, -0.236 - 0.782j, -0.236 + 0.782j], atol=6e-3
    )


@pytest.mark.parametrize("a", [(0.0023, 0.0031), (-0.0022, 0.0011), (-0.005, -0.03), (0.01, -0.01)])
def test_poles_against_transfer_function_assembly(params, a):
    loop = PitchLoop(params, a)
    ref = control.feedback(_tf_loop(params, a), 1).poles()
    assert _match(ref, loop.closed_loop_poles()) < 1e-7
    assert loop.is_stable() == bool(np.all(ref.real < 0))


def test_open_and_closed_loop_objects(params):
    loop = PitchLoop(params, (0.002, -0.001), gain=2.0)
    w = np.array([0.5, 3.0, 5.039, 12.0])
    ref = _tf_loop(params, (0.002, -0.001), 2.0)(1j * w)
    np.testing.assert_allclose(loop.response(w), ref, rtol=1e-10)
    np.testing.assert_allclose(
        loop.open_loop()(1j * w)[0, 0]
        if loop.open_loop().ninputs > 1
        else loop.open_loop()(1j * w),
        ref,
        rtol=1e-10,
    )
    cl = loop.closed_loop()
    assert cl.noutputs == 2 and cl.nstates == 8
    np.testing.assert_allclose(
        np.sort_complex(cl.poles()), np.sort_complex(loop.closed_loop_poles()), atol=1e-9
    )
    # unit DC gain from command to rigid attitude (type-2 loop)
    assert control.dcgain(cl)[0] == pytest.approx(1.0, rel=1e-9)


def test_margins_nominal(params):
    """Theory §11.3: gain margin about 82 at 21.6 rad/s, phase margin 31 deg at 0.88 rad/s."""
    m = PitchLoop(params).margins()
    assert m.gain_margin == pytest.approx(82.4, abs=0.2)
    assert m.phase_crossover_rad_s[0] == pytest.approx(21.58, abs=0.01)
    assert m.phase_margin_deg == pytest.approx(30.75, abs=0.05)
    assert m.gain_crossover_rad_s[0] == pytest.approx(0.883, abs=0.001)
    ref = control.stability_margins(_tf_loop(params, (0, 0)), returnall=True)
    gm_ref = [g for g, w in zip(ref[0], ref[3], strict=True) if w < 1e3]  # drop python-control's
    assert m.gain_margins.tolist() == pytest.approx(gm_ref, rel=1e-6)  # spurious 1e28 at 7e7 rad/s
    assert m.phase_margins_deg.tolist() == pytest.approx(list(ref[1]), rel=1e-6)


def test_margins_every_crossing_with_bending(params):
    """With a bending mode coupled in, every crossing is found: each is a true |L| = 1 or -180 deg."""
    loop = PitchLoop(params, (-0.02, 0.0))
    m = loop.margins()
    assert m.gain_crossover_rad_s.size >= 3  # the resonance lifts |L| above 1 near 5 rad/s
    np.testing.assert_allclose(np.abs(loop.response(m.gain_crossover_rad_s)), 1.0, rtol=1e-9)
    lp = loop.response(m.phase_crossover_rad_s)
    np.testing.assert_allclose(lp.imag, 0.0, atol=1e-9 * np.abs(lp).max())
    assert np.all(lp.real < 0)
    ref = control.stability_margins(_tf_loop(params, (-0.02, 0.0)), returnall=True)
    for w in ref[4]:  # every gain crossing python-control finds, we find too
        assert np.min(np.abs(m.gain_crossover_rad_s - w)) < 1e-6 * w


def test_frequency_grid_resolves_light_damping(params):
    loop = PitchLoop(params)
    w = loop.frequency_grid()
    for wj, z in zip(params.omega_rad_s, params.damping_ratio, strict=True):
        near = w[np.abs(w - wj) < z * wj]
        assert near.size >= 15  # half-power band resolved by 15+ points
    fr = loop.frequency_response()
    assert fr.magnitude_db.shape == fr.phase_deg.shape == w.shape


def test_imaginary_part_of_t0_and_thresholds(params):
    """Theory §11.4: Im T0(j w1) = -0.0866, Im T0(j w2) = -0.0163; first-order thresholds
    -0.0039 / -0.029 and the exact ones -0.00388 / -0.0285 (root crossing, found by brentq)."""
    loop = PitchLoop(params)
    w = np.asarray(params.omega_rad_s)
    l0 = loop.response(w)
    np.testing.assert_allclose((l0 / (1 + l0)).imag, [-0.0866, -0.0163], atol=1e-4)
    np.testing.assert_allclose(loop.stability_thresholds(), [-0.00389, -0.0291], atol=5e-5)

    def re(j, aj):
        a = np.zeros(2)
        a[j] = aj
        return batch_stability(params, a).mode_real[j]

    exact = [brentq(lambda v, j=j: re(j, v), -0.1, 0.0, xtol=1e-10) for j in range(2)]
    np.testing.assert_allclose(exact, [-0.00388, -0.0285], atol=5e-5)


def test_first_order_estimate_close_for_small_a(params):
    a = (0.001, -0.004)
    est = PitchLoop(params, a).bending_damping_estimate()
    exact = batch_stability(params, a).mode_real
    np.testing.assert_allclose(est, exact, atol=2e-3)
    assert np.all(np.sign(est - exact) == np.sign(est - exact))  # finite
    np.testing.assert_allclose(
        PitchLoop(params).bending_damping_estimate(),
        [-z * w for w, z in zip(params.omega_rad_s, params.damping_ratio, strict=True)],
    )


def test_batch_stability_matches_single(params):
    rng = np.random.default_rng(0)
    a = rng.uniform(-0.01, 0.01, size=(5, 4, 2))
    bs = batch_stability(params, a, gain=1.5)
    assert bs.poles.shape == (5, 4, 8) and bs.mode_real.shape == (5, 4, 2)
    for i, j in [(0, 0), (4, 3)]:
        single = PitchLoop(params, tuple(a[i, j]), gain=1.5).closed_loop_poles()
        assert _match(single, bs.poles[i, j]) < 1e-9
        assert bs.stable[i, j] == np.all(single.real < 0)


def test_root_locus_branches_and_cross_check(params):
    loop = PitchLoop(params, (-0.00204, -0.00274))
    rl = loop.root_locus(x_max=50)
    poles, names = loop.open_loop_poles()
    # branches start at the open-loop poles, labelled by their block
    for k, lab in enumerate(rl.labels):
        cands = poles[[i for i, n in enumerate(names) if n == lab]]
        assert np.min(np.abs(cands - rl.roots[0, k])) < 1e-6
    assert sorted(set(rl.labels)) == ["bending 1", "bending 2", "filter", "rigid", "servo"]
    # continuity: consecutive steps are small against root separation
    step = np.abs(np.diff(rl.roots, axis=0)).max(axis=0)
    assert np.all(step < 0.5 * np.abs(rl.roots).max())
    # the same root sets as python-control's root_locus_map on the same system
    gains = rl.gains[::7]
    pzd = control.root_locus_map(loop.open_loop(), gains=gains)
    for g in range(gains.size):
        assert _match(pzd.loci[g], rl.roots[::7][g]) < 1e-6
    # the crossing gain really is where the branch meets the axis
    b1 = next(b for b in bending_branches(rl) if b.mode == 1)
    assert 1.0 < b1.first_unstable_gain < 50
    z = loop.with_(gain=b1.first_unstable_gain).closed_loop_poles()
    assert np.min(np.abs(z.real[np.abs(z.imag - 5) < 1.5])) < 1e-6


def test_bending_classification_four_sign_cases(booster, params):
    """Theory §11.4-11.5: positive a_j stabilises, negative destabilises; mode 1 more sensitive."""
    from flexdyn.control.bending_stability import sign_cases

    psi = booster.modes.slopes_at(booster.stations_m)
    cases = {c.signs: c for c in sign_cases(psi, level_percent=10)}
    assert set(cases) == {"(+,+)", "(+,-)", "(-,+)", "(-,-)"}
    assert cases["(+,+)"].group.label == "psi11 psi12" and cases["(+,+)"].level_percent == -10
    verdicts = {}
    for signs, c in cases.items():
        loop = PitchLoop(params, c.a)
        assert loop.is_stable()  # errors of 10 % never destabilise at nominal gain
        verdicts[signs] = {b.mode: b for b in bending_branches(loop.root_locus(x_max=50))}
    assert np.isinf(verdicts["(+,+)"][1].first_unstable_gain)
    assert np.isinf(verdicts["(+,+)"][2].first_unstable_gain)
    assert verdicts["(-,+)"][1].first_unstable_gain < 5 and np.isinf(
        verdicts["(-,+)"][2].first_unstable_gain
    )
    assert verdicts["(-,-)"][1].first_unstable_gain < verdicts["(-,-)"][2].first_unstable_gain


def test_input_validation(params):
    with pytest.raises(InputError, match="2 entries"):
        PitchLoop(params, (0.1,))
    with pytest.raises(InputError, match="gain"):
        PitchLoop(params, gain=-1)
    with pytest.raises(InputError):
        batch_stability(params, np.zeros((3, 3)))

"""Stability criteria of the launch-vehicle loop against python-control and brute-force sweeps."""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn import InputError, PitchLoop, load_vehicle
from flexdyn.control.launch.margins import (
    LaunchLoop,
    StabilityRequirements,
    assess_stability,
    disk_margin,
)
from flexdyn.control.launch.plant import LaunchPlant

control = pytest.importorskip("control")


def zoomed(f, lo, hi, pick, n=4001):
    """A brute-force sweep in two levels: ``n`` points on [lo, hi], then ``n`` more across
    two coarse steps around each index ``pick`` chooses from the coarse values (as fine as a
    single sweep of n^2 / 4 points there, for 2n evaluations of ``f``)."""
    w = np.linspace(lo, hi, n)
    h = w[1] - w[0]
    return [np.linspace(w[i] - h, w[i] + h, n) for i in pick(f(w))]


def booster_loop(a=(0.002, -0.003), filter=None, gain=1.0):
    params = load_vehicle("booster").autopilot
    plant, sensor = LaunchPlant.from_pitch_loop(params, a)
    chain = control.tf([params.filter_break_rad_s], [1, params.filter_break_rad_s]) * control.tf(
        [params.servo_break_rad_s], [1, params.servo_break_rad_s]
    )
    loop = LaunchLoop(
        plant.state_space(chain, [sensor]),
        [1.0],
        params.attitude_gain,
        params.rate_ratio_s,
        filter=filter,
        gain=gain,
    )
    modes = [(f"bending {j + 1}", "bending", w) for j, w in enumerate(params.omega_rad_s)]
    return loop, modes, params


def test_rigid_margins_equal_python_controls_and_the_pitch_loops():
    loop, modes, params = booster_loop()
    v = assess_stability(loop, modes)
    gms, pms, _, wpc, wgc, _ = control.stability_margins(loop.open_loop, returnall=True)
    # python-control lists every crossing; the rigid body's high-frequency gain margin
    # (21.6 rad/s, past bending 2's own phase crossings at 11.9 and 12.5) is one of them
    assert v.rigid_gain_margin_db == pytest.approx(20 * np.log10(gms[np.argmax(wpc)]), rel=1e-6)
    assert v.rigid_gain_margin_db == pytest.approx(38.38, abs=0.01)
    assert abs(v.rigid_phase_margin_deg) == pytest.approx(pms[0], rel=1e-6) and wgc.size == 1
    ref = PitchLoop(params, (0.002, -0.003)).margins()
    assert v.rigid_phase_margin_deg == pytest.approx(ref.phase_margin_deg, rel=1e-9)
    poles = np.sort_complex(loop.closed_loop_poles())
    np.testing.assert_allclose(
        poles, np.sort_complex(PitchLoop(params, (0.002, -0.003)).closed_loop_poles()), rtol=1e-8
    )
    assert v.stable


def test_disk_margin_equals_python_controls():
    loop, _, _ = booster_loop()
    w = np.geomspace(1e-2, 3.0, 4000)
    alpha, gm_db, pm_deg = disk_margin(loop.response(w))
    dm, dgm, dpm = control.disk_margins(loop.open_loop, w)
    assert alpha == pytest.approx(float(dm), rel=1e-9)
    assert gm_db == pytest.approx(float(dgm), rel=1e-9)  # python-control gives dB
    assert pm_deg == pytest.approx(float(dpm), rel=1e-9)


def test_small_slope_errors_leave_the_modes_gain_stabilised():
    """With TN D-3109's blend the bending hardly reaches the feedback: deep attenuation."""
    loop, modes, _ = booster_loop()
    v = assess_stability(loop, modes)
    assert [m.stabilisation for m in v.modes] == ["gain", "gain"]
    for m in v.modes:  # the peak against a brute-force sweep of the band
        band = 0.75 * m.frequency_rad_s, 1.25 * m.frequency_rad_s
        (w,) = zoomed(loop.response, *band, lambda lw: [np.argmax(np.abs(lw))])
        brute = -20 * np.log10(np.abs(loop.response(w)).max())
        assert m.margin == pytest.approx(brute, abs=1e-6)
    # a_1 = 0.002 leaves bending 1 only 4.4 dB below 0 dB: short of the 6 dB asked
    np.testing.assert_allclose([m.margin for m in v.modes], [4.363, 13.41], atol=0.01)
    assert not v.met and v.worst[0] == "bending 1"


def test_a_mode_that_reaches_0_db_is_judged_by_its_phase():
    loop, modes, _ = booster_loop(a=(0.25, -0.003))
    v = assess_stability(loop, modes)
    first = v.modes[0]
    assert first.stabilisation == "phase"

    def crossings(lw):
        return np.flatnonzero(np.diff(np.sign(np.abs(lw) - 1.0)))

    # its resonance reaches +37 dB and crosses 0 dB at 3.6 and 7.1 rad/s, outside the
    # +-25 % band: a brute-force sweep between the rigid crossover and bending 2
    phases = []
    for w in zoomed(loop.response, 2.0, 9.0, crossings):
        lw = loop.response(w)
        phases += list(np.abs(np.rad2deg(np.angle(-lw[crossings(lw)]))))
    assert len(phases) >= 1
    brute = min(phases)
    assert first.margin == pytest.approx(brute, abs=1e-4)  # the zoomed sweep: 1e-6
    d = v.to_dict()
    assert d["modes"][0]["stabilisation"] == "phase" and "margin_deg" in d["modes"][0]
    assert d["modes"][1]["stabilisation"] == "gain" and "margin_db" in d["modes"][1]


def test_requirements_and_the_binding_case():
    loop, modes, _ = booster_loop()
    strict = StabilityRequirements(attenuation_margin_db=200.0)
    v = assess_stability(loop, modes, requirements=strict, time_s=80.0)
    assert not v.met and v.worst[0].startswith("bending")
    assert "t = 80 s" in repr(v)
    assert list(v.to_frame()["mode"]) == ["bending 1", "bending 2"]


def test_inputs_are_checked():
    loop, modes, _ = booster_loop()
    with pytest.raises(InputError, match="band"):
        assess_stability(loop, modes, band=1.5)
    with pytest.raises(InputError, match="weights"):
        LaunchLoop(loop.plant, [1.0, 2.0], 1.0, 0.0).open_loop  # noqa: B018


def test_the_rigid_only_loop_leaves_bending_2s_own_crossings_to_it():
    """TN D-3109's booster with its modes removed (theta'' = K_p1 delta alone) has one phase
    crossing, the rigid body's at 21.6 rad/s: it claims none of bending 2's crossings."""
    from dataclasses import replace

    loop, modes, params = booster_loop()
    bare = replace(
        params, force_coefficients=(), inertia_coefficients=(), omega_rad_s=(), damping_ratio=()
    )
    plant, sensor = LaunchPlant.from_pitch_loop(bare)
    chain = control.tf([params.filter_break_rad_s], [1, params.filter_break_rad_s]) * control.tf(
        [params.servo_break_rad_s], [1, params.servo_break_rad_s]
    )
    rigid = LaunchLoop(
        plant.state_space(chain, [sensor]), [1.0], params.attitude_gain, params.rate_ratio_s
    )
    _, _, _, wpc, _, _ = control.stability_margins(rigid.open_loop, returnall=True)
    wpc = np.asarray(wpc)[np.asarray(wpc) < 1e3]  # (and one at 7e7 rad/s, round-off)
    assert wpc.size == 1 and float(wpc[0]) == pytest.approx(21.6, abs=0.1)
    with_rigid = assess_stability(loop, modes, rigid=rigid)
    alone = assess_stability(loop, modes)
    assert with_rigid.rigid_gain_margin_db == pytest.approx(38.38, abs=0.01)
    assert with_rigid.phase_crossings == alone.phase_crossings
    # 11.9 rad/s lies in bending 2's resonance window and the rigid-only loop has nothing
    # near it: bending 2's; 12.5 lies past the window, kept by the rigid body (never dropped)
    owners = [(round(w, 1), o) for w, _, o, _ in with_rigid.phase_crossings if 11 < w < 13]
    assert owners == [(11.9, "bending 2"), (12.5, "rigid")]

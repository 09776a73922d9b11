"""The extraction demonstration: blended exact, single and filtered gyros not."""

from __future__ import annotations

import numpy as np

from flexdyn import PitchLoop, compare_extraction


def test_blended_exact_at_every_bending_frequency(booster):
    w_r, z_r = PitchLoop(booster.autopilot).rigid_body_mode()
    res = compare_extraction(
        booster.modes,
        booster.stations_m,
        rigid_freq_rad_s=w_r,
        rigid_damping_ratio=z_r,
        n_samples=801,
        sweep_ratio=[0.5, 1.0, 3.0, 10.0],
    )
    assert res.bending_freq_rad_s == w_r
    amp = np.max(np.abs(res.rigid_rad))
    assert res.rms_error_rad["blended"] < 1e-14 * amp
    assert res.rms_error_rad["single gyro"] > 1e-3 * amp
    assert res.rms_error_rad["filtered gyro"] > 1e-2 * amp
    assert np.all(res.sweep_rms_rad["blended"] < 1e-14 * amp)
    assert np.all(res.sweep_rms_rad["single gyro"] > 1e-3 * amp)
    d = res.to_dict()
    assert set(d["rms_error_rad"]) == {"blended", "single gyro", "filtered gyro"}

"""One hour of simulated flight with 10 flexible modes: flexdyn's event-stepped simulation
versus python-control.

* flexdyn ``simulate``: quantised pulse widths (every pulse edge an event), saturation, delays.
* python-control ``input_output_response`` on the same sampled-data loop written as a
  discrete-time ``nlsys`` (plant by ZOH with the pulse average, saturation in the update).
* python-control ``forced_response`` on its linearisation (``sampled_loop``).

    python benchmarks/bench_simulation.py
"""

from __future__ import annotations

import time

import control
import numpy as np

from flexdyn.app.vehicle import embedded_path, load_vehicle
from flexdyn.control.attitude import AttitudeParameters
from flexdyn.sim.attitude import ModalPlant, SimulationSettings, simulate
from flexdyn.sim.study import sampled_loop

PARAMS = AttitudeParameters(57.2958, 0.25, 2.5, 105.0, 10.0, 0.05, 127.0, 0.0542327)


def main() -> None:
    d = load_vehicle(embedded_path("hermes")).require_arrays()
    plant = ModalPlant.from_spacecraft(d.spacecraft("C"), 10, accel_xy_m=d.accelerometer_xy_m)
    s = SimulationSettings(
        duration_s=3600.0, pulse_start_s=1.0, pulse_width_s=0.5, pulse_spacing_s=5.0
    )
    t0 = time.perf_counter()
    res = simulate(plant, PARAMS, s)
    t_ours = time.perf_counter() - t0
    n = res.t_s.size
    print(f"flexdyn simulate, {s.duration_s:.0f} s, 10 modes, {n:,} samples: {t_ours:.2f} s")

    dt = s.sample_s
    a, b, c, dd = plant.matrices()
    pd = control.c2d(control.ss(a, b[:, None], c, dd[:, None]), dt, method="zoh")
    phi, gam = np.asarray(pd.A), np.asarray(pd.B).ravel()
    c2 = 2.0 / dt
    den0 = PARAMS.acea_tau_s * c2 + PARAMS.acea_ratio
    b0 = PARAMS.acea_gain * (PARAMS.acea_tau_s * c2 + 1) / den0
    b1 = PARAMS.acea_gain * (1 - PARAMS.acea_tau_s * c2) / den0
    a1 = (PARAMS.acea_ratio - PARAMS.acea_tau_s * c2) / den0
    nx = phi.shape[0]
    kt = PARAMS.wheel_gain_nm_per_v * PARAMS.pwm_gain_v_per_bit

    def update(t, x, u, params):
        xp, th_prev, e_prev, y_prev = x[:nx], x[nx], x[nx + 1], x[nx + 2]
        err = -PARAMS.sensor_gain * th_prev
        y = b0 * err + b1 * e_prev - a1 * y_prev
        cmd = np.clip(y, -PARAMS.pwm_max_bits, PARAMS.pwm_max_bits)
        xn = phi @ xp + gam * (kt * cmd + u[0])
        return np.concatenate([xn, [c[0] @ xp, err, y]])

    def output(t, x, u, params):
        return np.array([c[0] @ x[:nx]])

    sys_nl = control.nlsys(update, output, states=nx + 3, inputs=1, outputs=1, dt=dt)
    thr = np.zeros(n)
    for i in range(s.n_pulses):
        k0 = round((s.pulse_start_s + i * s.pulse_spacing_s) / dt)
        thr[k0 : k0 + 2] = s.thruster_torque_nm
    t0 = time.perf_counter()
    out = control.input_output_response(sys_nl, T=res.t_s, U=thr)
    t_io = time.perf_counter() - t0
    lin = sampled_loop(plant, PARAMS, s)
    t0 = time.perf_counter()
    fr = control.forced_response(lin, T=res.t_s, U=thr)
    t_fr = time.perf_counter() - t0
    diff = np.max(np.abs(out.outputs - res.theta_rad)) / np.abs(res.theta_rad).max()
    print(
        f"python-control input_output_response (discrete nlsys): {t_io:.2f} s "
        f"-> ratio {t_io / t_ours:.1f} x (histories agree to {diff:.1e} of the peak: PWM pulses vs average)"
    )
    print(
        f"python-control forced_response on the linear loop:    {t_fr:.2f} s "
        f"-> ratio {t_fr / t_ours:.2f} x (linear only: no quantisation, saturation or pulse edges)"
    )
    del fr
    # the ODE route: python-control integrating the continuous plant through the same
    # pulse-width torque history (every pulse edge a breakpoint), i.e. open-loop replay
    edges, torques = [0.0], []
    for k in range(n):
        w = min(abs(res.torque_nm[k]) / (kt * PARAMS.pwm_max_bits), 1.0) * dt
        on = np.sign(res.torque_nm[k]) * kt * PARAMS.pwm_max_bits
        edges += [k * dt + w, (k + 1) * dt]
        torques += [on, 0.0]
    te = np.array(edges)
    tv = np.array(torques)
    horizon = 900.0  # the first 15 minutes only: the ODE route is slow
    tt = np.unique(np.concatenate([te, np.maximum(te - 1e-7, 0.0)]))
    tt = tt[tt <= horizon]
    k = np.clip(np.searchsorted(te, tt, side="right") - 1, 0, tv.size - 1)
    uu = tv[k]
    t0 = time.perf_counter()
    control.input_output_response(control.ss(a, b[:, None], c[:1], 0.0), T=tt, U=uu)
    t_ode = time.perf_counter() - t0
    frac = tt[-1] / 3600.0
    print(
        f"python-control input_output_response, continuous plant by ODE solver through the pulses: "
        f"{t_ode:.2f} s for {tt[-1]:.0f} s simulated -> about {t_ode / frac:.2f} s per hour, "
        f"ratio {t_ode / frac / t_ours:.0f} x"
    )


if __name__ == "__main__":
    main()

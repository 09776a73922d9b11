"""Report sections: the attitude loop (filters, poles, margins, passive damper) and the simulation."""

from __future__ import annotations

import numpy as np

from flexdyn.app.html import figure, note, table, unstable
from flexdyn.app.plots.figures import plot_dampers, plot_filters, plot_simulation, to_svg
from flexdyn.app.report.units import current
from flexdyn.app.vehicle.load import Vehicle
from flexdyn.exceptions import InputError

__all__ = ["attitude_loop", "attitude_section", "damper_part", "simulation_section"]


def _fmt(z: complex) -> str:
    return f"{z.real:.5f} {z.imag:+.5f}j"


def attitude_section(v: Vehicle) -> str:
    """Rigid-controller poles: rigid craft, flexible craft, flexible craft with the inner loop;
    the passive tip damper's study (the report computes the two apart, in parallel)."""
    return "\n".join([attitude_loop(v), damper_part(v)])


def attitude_loop(v: Vehicle) -> str:
    """The anti-aliasing filters, the attitude-loop poles and the Nyquist margins."""
    from flexdyn import Accelerometer, AttitudeLoop, Butterworth, FeedbackLaw, ModifiedSpacecraft
    from flexdyn.app.report.sections.spacecraft import ASSUMED
    from flexdyn.app.vehicle.simulation import simulation_settings

    if v.attitude is None:
        raise InputError(f"{v.path}: no [attitude] table")
    d = v.require_arrays()
    sc = d.spacecraft()
    acc = Accelerometer(*(d.accelerometer_xy_m or (d.array.width_m / 2, d.array.length_m)))
    s = simulation_settings(v)
    butter = Butterworth.from_time_constant(s.filter_order, s.filter_tau_s)
    filters = {m: butter.discrete(s.sample_s, m) for m in ("bilinear", "impulse", "zoh")}
    parts = [
        note(ASSUMED, kind="warning") if "assumed" in v.title.lower() else "",
        figure(
            to_svg(plot_filters(filters, butter)),
            "Accelerometer anti-aliasing filter: analog Butterworth and its discrete equivalents.",
        ),
    ]
    k_inner = 40.0 * v.attitude.pwm_gain_v_per_bit * v.attitude.wheel_gain_nm_per_v / s.g_milli_m_s2
    filt = butter.to_control()
    cases = [
        ("flexible, no inner loop", FeedbackLaw()),
        (
            f"inner loop K = {k_inner:.3g} kg m, T = {s.ground_delay_s:g} s",
            FeedbackLaw.from_lti(filt, gain_kg_m=k_inner, delay_s=s.ground_delay_s),
        ),
        (
            f"inner loop K = {-k_inner:.3g} kg m, T = {s.ground_delay_s:g} s",
            FeedbackLaw.from_lti(filt, gain_kg_m=-k_inner, delay_s=s.ground_delay_s),
        ),
    ]
    base = AttitudeLoop(v.attitude, ModifiedSpacecraft(sc, acc, FeedbackLaw()))
    rows = [
        [
            "rigid spacecraft",
            ", ".join(_fmt(z) for z in base.rigid_poles() if z.imag >= 0),
            "-",
            "-",
        ]
    ]
    bad = []
    for label, law in cases:
        loop = AttitudeLoop(v.attitude, ModifiedSpacecraft(sc, acc, law))
        lp = loop.poles(n_modes=5)
        if not lp.stable:
            bad.append(label)
        rows.append(
            [
                label,
                ", ".join(_fmt(z) for z in lp.rigid if z.imag >= 0),
                # 3 significant digits: a marginal -4e-6 shows as such, not as "-0.0000"
                ", ".join(f"{-z.real / abs(z):+.3g}" for z in lp.flexible),
                "yes" if lp.stable else "NO",
            ]
        )
    parts.append(
        table(
            [
                "configuration",
                "rigid-controller poles (1/s)",
                "damping of flexible modes 1-5",
                "stable",
            ],
            rows,
            caption=f"Attitude-loop poles, case {d.case} (certified counts)",
        )
    )
    if bad:
        parts.append(
            unstable(
                f"the attitude loop is UNSTABLE, case {d.case}: {'; '.join(bad)} (a flexible mode "
                "with negative damping in the table below)"
            )
        )
    m = base.margins()
    u = current()
    parts.append(
        f"<p>Exact Nyquist margins (no inner loop): gain margin {m.gain_margin:.4g}, smallest phase "
        f"margin {u.a(m.phase_margin_deg):.4g} {u.a_label} over {m.gain_crossover_rad_s.size} "
        f"gain crossings (the rigid-body crossover at {u.f(m.gain_crossover_rad_s[0]):.4g} "
        f"{u.f_label}).</p>"
    )
    return "\n".join(parts)


def damper_part(v: Vehicle) -> str:
    """The passive tip damper: damping of the first three modes against the damper."""
    from flexdyn import damper_study

    if v.attitude is None:
        raise InputError(f"{v.path}: no [attitude] table")
    d = v.require_arrays()
    study = damper_study(d.spacecraft("B"), np.geomspace(1e-3, 10.0, 50), n_modes=3)
    parts = [
        "<h3>Passive tip damper (case C)</h3>",
        figure(
            to_svg(plot_dampers(study)),
            "Damping ratio of the first three modes versus the tip damper.",
        ),
    ]
    return "\n".join(parts)


def simulation_section(v: Vehicle) -> str:
    """A simulated thruster-pulse experiment: histories, identified against predicted modes."""
    from flexdyn import run_experiment
    from flexdyn.app.vehicle.simulation import simulation_settings

    if v.attitude is None:
        raise InputError(f"{v.path}: no [attitude] table")
    d = v.require_arrays()
    acc = d.accelerometer_xy_m or (d.array.width_m / 2, d.array.length_m)
    rows = []
    parts = []
    runs = []
    for case, gain in (("C", 0.0), ("C", -40.0)):
        s = simulation_settings(v, ground_gain_bits_per_mg=gain)
        exp = run_experiment(
            d.spacecraft(case), acc, v.attitude, s, n_modes=int(v.simulation.get("modes", 5))
        )
        if gain == 0.0:
            parts.append(
                figure(
                    to_svg(plot_simulation(exp.result, title=f"{v.title}, case {case}")),
                    "Thruster pulses, then free decay under the attitude loop.",
                )
            )
        regimes = exp.regimes or ("decay",) * len(exp.predicted)
        for j, (p, i, r) in enumerate(zip(exp.predicted, exp.identified, regimes, strict=True)):
            rows.append(
                [
                    f"{case}, Kbar = {gain:g}",
                    j + 1,
                    p["freq_hz"],
                    i["freq_hz"],
                    p["damping_ratio"],
                    i["damping_ratio"],
                    r,
                ]
            )
        if "saturated growth" in regimes:
            parts.append(
                unstable(
                    f"simulation {case}, Kbar = {gain:g}: unstable, the oscillation grows until "
                    "the modulator saturates"
                )
            )
        runs.append(
            [
                f"{case}, Kbar = {gain:g}",
                exp.result.saturation_time_s,
                float(np.abs(exp.result.theta_rad).max()),
            ]
        )
    parts.append(
        table(
            [
                "run",
                "mode",
                "predicted Hz",
                "identified Hz",
                "predicted zeta",
                "identified zeta",
                "regime",
            ],
            rows,
            caption="Modes identified from the simulated histories against the linear prediction",
        )
    )
    parts.append(
        table(
            ["run", "time in saturation (s)", "largest attitude (rad)"],
            runs,
            caption="Each run's modulator saturation and largest attitude",
        )
    )
    return "\n".join(parts)

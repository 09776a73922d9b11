"""500 certified modes of the six-DOF spacecraft against a refined finite-element model (issue 12).

flexdyn: ``assembly_modes(hermes_3axis, 500, residues=False)``: the Wittrick-Williams count
on the exact ports, bisection then regula falsi, every frequency certified.

Peer: what a structures engineer would run: the same spacecraft meshed with high-order
(p-version) elements, ``flexdyn.assembly_fe``, and the 500 lowest eigenvalues by scipy's
sparse shift-invert ``eigsh``. A mesh is only a peer once it is as accurate, so the meshes
are refined (16th-order elements, 16 to 48 per member) and the first whose 500 frequencies
all agree with the certified ones to 1e-9 is timed (assembly and eigensolution); the
sweep's accuracy and time are printed. The FE model's round-off stops it near 1e-10: the
certified frequencies are good to about 1e-13 (the count brackets them to 4 eps).

Then the loops a user waits for (issue 30), each against the peer a user would run, in CPU
time (``time.process_time``, so a loaded machine inflates both alike) with the machine's
core count printed beside the absolute times:

* the three-axis attitude loop of ``hermes_3axis`` (``flexdyn spacecraft --loop``'s
  certified poles): python-control's eigenvalues of a 30-mode modal model closed with a
  10th-order Pade delay (the tests' independent check; about 1e-5 from the exact poles);
* the 12 damped modes of a damped spacecraft (two damped membrane arrays and a boom): the
  damped p-FE model's first-order eigenproblem (agrees to 1e-9);
* that spacecraft's damped three-axis loop: python-control's loop around the damped FE
  model with a 10th-order Pade delay.

Each also prints flexdyn's previous path (``derivative="difference"``: the argument
principle and Newton on a fourth-order difference, four more evaluations per point) as the
"before", and the whole ``flexdyn spacecraft --loop`` command's CPU time (a child process).
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from _common import Row, alternate

from flexdyn import (
    AttitudeParameters,
    BeamPort,
    MembraneArray,
    MembranePort,
    Placement,
    PortAssembly,
    ThreeAxisLoop,
    assembly_fe,
    assembly_modes,
    damped_modes,
    load_vehicle,
    modal_truncation,
    spatial_inertia,
)

N_MODES = 500
TARGET = 1e-9


PARAMS = AttitudeParameters(57.2958, 0.25, 2.5, 105.0, 10.0, 0.05, 127.0, 0.0542327)
SOUTH = np.diag([-1.0, -1.0, 1.0])
BOOM_UP = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


def damped_spacecraft() -> PortAssembly:
    """Two damped membrane arrays and a boom on a hub (the tests' damped spacecraft)."""
    arr = MembraneArray(
        tension_n=44.48,
        area_density_kg_m2=0.034,
        width_m=1.2954,
        length_m=7.3152,
        tip_mass_kg=1.0216,
        tip_spring_nm_rad=0.03,
    )
    wing = MembranePort(
        replace(arr, tip_damper_nms_rad=0.02),
        transverse_tip_spring_n_m=2.0,
        transverse_tip_damper_ns_m=0.3,
    )
    boom = BeamPort(3.0, 0.5, 300.0, 450.0, tip_mass_kg=2.0, tip_inertia_kg_m2=(0.01, 0.02, 0.03))
    return PortAssembly(
        spatial_inertia(300.0, [0.0, 0.0, 0.0], np.diag([130.0, 90.0, 140.0])),
        (
            Placement(wing, np.eye(3), (0.0, 0.9, 0.0), "north"),
            Placement(wing, SOUTH, (0.0, -0.9, 0.0), "south"),
            Placement(boom, BOOM_UP, (0.2, 0.1, 1.0), "boom"),
        ),
    )


def _cpu(fn):
    t0 = time.process_time()
    out = fn()
    return time.process_time() - t0, out


def _pade_loop(plant, params=PARAMS):
    """python-control: ``plant`` (hub torques in, hub rotations out) closed by the three
    axes' blocks with a 10th-order Pade delay; its eigenvalues."""
    import control

    num, den = control.pade(params.sensor_delay_s, 10)
    lead = control.tf([params.acea_tau_s, 1.0], [params.acea_tau_s, params.acea_ratio])
    c = control.ss(params.torque_per_rad * lead * control.tf(num, den))
    return np.linalg.eigvals(control.feedback(plant, control.append(c, c, c)).A)


def _fe_plant(fe):
    """The damped FE model as a state space from hub torques to hub rotations."""
    import control

    k, m, c = fe.stiffness.toarray(), fe.mass.toarray(), fe.damping.toarray()
    n = k.shape[0]
    minv = np.linalg.inv(m)
    e = np.zeros((n, 3))
    e[3:6] = np.eye(3)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    return control.ss(
        a, np.vstack([np.zeros((n, 3)), minv @ e]), np.hstack([e.T, np.zeros((3, n))]), 0
    )


def _worst(ours: np.ndarray, theirs: np.ndarray) -> float:
    return float(max(np.min(np.abs(theirs - z)) / max(abs(z), 0.05) for z in ours))


def loops() -> list[Row]:
    """The three-axis loop, the damped modes and the damped loop against their peers."""
    import control  # imported before any timing (python-control takes ~1 s to import)

    del control
    rows = []
    cores = os.cpu_count()
    h3 = load_vehicle("hermes_3axis").assembly
    fm = assembly_modes(h3, 11)
    loop = ThreeAxisLoop(h3, PARAMS)
    t_new, lp = _cpu(lambda: loop.poles(n_modes=10, modes=fm))
    t_old, lp_old = _cpu(lambda: loop.poles(n_modes=10, modes=fm, derivative="difference"))
    model = modal_truncation(h3, 30, modes=assembly_modes(h3, 30)).system  # not timed
    t_pc, ev = _cpu(lambda: _pade_loop(model))
    same = np.allclose(np.sort_complex(lp.poles), np.sort_complex(lp_old.poles), rtol=1e-10)
    print(
        f"  hermes_3axis loop: {lp.poles.size} poles certified {lp.certified}; exact derivative "
        f"{t_new:.2f} s, difference (before) {t_old:.2f} s CPU ({t_old / t_new:.1f}x; the same "
        f"poles: {same}); python-control's 30-mode Pade loop within {_worst(lp.poles, ev):.0e}"
    )
    rows.append(
        Row(
            "three-axis loop poles, hermes_3axis",
            "python-control 30 modes + Pade 10 (eigvals)",
            t_new,
            t_pc,
            None,
            f"CPU s, {cores} cores; the peer's poles within {_worst(lp.poles, ev):.0e} "
            f"(the certified modes given to both; the peer's modal model built untimed)",
        )
    )
    print(rows[-1].line())
    cli = Path(sys.executable).with_name("flexdyn")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([str(cli), "spacecraft", "--loop"], check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    t_cli = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(
        f"  `flexdyn spacecraft --loop` (hermes_3axis): {t_cli:.2f} s CPU on {cores} cores "
        f"(goal <= 3 s quiet: {'met' if t_cli <= 3 else 'short'})"
    )

    asm = damped_spacecraft()
    load = os.getloadavg()[0]
    t_new, dm = _cpu(lambda: damped_modes(asm, 12))
    t_old, dm_old = _cpu(lambda: damped_modes(asm, 12, derivative="difference"))
    fe = assembly_fe(asm, elements=6, order=12)
    t_fe, ref = _cpu(lambda: assembly_fe(asm, elements=6, order=12).damped_roots(12))
    agree = int(np.sum(np.abs(dm.roots / dm_old.roots - 1) <= 1e-10))
    print(
        f"  12 damped modes: exact derivative {t_new:.2f} s, difference (before) {t_old:.2f} s "
        f"CPU ({t_old / t_new:.1f}x) at load {load:.1f} on {cores} cores; goal <= 1 s: "
        f"{'met' if t_new <= 1 else 'short'}. {agree} of 12 roots equal to 1e-10; the "
        f"difference path (certified {dm_old.certified}) still deflates one root after "
        f"another and takes the 13th mode for the 12th (27.5126 for 27.5122 rad/s), the "
        f"exact path's group Newton (Ehrlich-Aberth) finds the FE model's 12th "
        f"(certified {dm.certified})"
    )
    rows.append(
        Row(
            "damped modes (12), damped spacecraft",
            "damped p-FE first-order eigenproblem",
            t_new,
            t_fe,
            None,
            f"CPU s, {cores} cores, load {load:.1f}; FE within "
            f"{np.max(np.abs(ref / dm.roots - 1)):.0e}; {dm.expected} counted, certified "
            f"{dm.certified}",
        )
    )
    print(rows[-1].line())
    dloop = ThreeAxisLoop(asm, PARAMS)
    t_new, dl = _cpu(lambda: dloop.poles(n_modes=4))
    t_old, dl_old = _cpu(lambda: dloop.poles(n_modes=4, derivative="difference"))
    same = np.allclose(np.sort_complex(dl.poles), np.sort_complex(dl_old.poles), rtol=1e-10)
    t_pc, ev = _cpu(lambda: _pade_loop(_fe_plant(fe)))
    print(
        f"  damped three-axis loop: exact derivative {t_new:.2f} s, difference (before) "
        f"{t_old:.2f} s CPU ({t_old / t_new:.1f}x; the same poles: {same}); goal <= 2 s: "
        f"{'met' if t_new <= 2 else 'short'}"
    )
    rows.append(
        Row(
            "damped three-axis loop poles",
            "python-control damped FE + Pade 10 (eigvals)",
            t_new,
            t_pc,
            None,
            f"CPU s, {cores} cores; the peer's poles within {_worst(dl.poles, ev):.0e}; "
            f"certified {dl.certified}",
        )
    )
    print(rows[-1].line())
    return rows


def main() -> list[Row]:
    rows = loops()
    asm = load_vehicle("hermes_3axis").assembly
    t0 = time.perf_counter()
    ref = assembly_modes(asm, N_MODES, residues=False).omega_rad_s
    print(
        f"  certified: {N_MODES} free modes to {ref[-1] / (2 * np.pi):.2f} Hz in "
        f"{time.perf_counter() - t0:.2f} s (first run)"
    )
    chosen = None
    for elements in (16, 24, 32, 48):
        t0 = time.perf_counter()
        fe = assembly_fe(asm, elements=elements, order=16)
        w = fe.frequencies(N_MODES)
        err = float(np.abs(w / ref - 1).max())
        print(
            f"  FE {elements:>2} elements x order 16 per member: {fe.n_dof:>5} unknowns, "
            f"{time.perf_counter() - t0:6.2f} s, largest relative difference {err:.2e}"
        )
        if err <= TARGET:
            chosen = elements
            break
    if chosen is None:
        print(f"  no mesh reached {TARGET:g}: timing the finest")
        chosen = 48

    def exact() -> np.ndarray:
        return assembly_modes(asm, N_MODES, residues=False).omega_rad_s

    def fe_modes() -> np.ndarray:
        return assembly_fe(asm, elements=chosen, order=16).frequencies(N_MODES)

    times, last = alternate(3, flexdyn=exact, peer=fe_modes)
    err = float(np.abs(last["peer"] / last["flexdyn"] - 1).max())
    row = Row(
        f"spacecraft, {N_MODES} certified modes",
        f"eigsh on a p-FE mesh to {TARGET:g}",
        times["flexdyn"],
        times["peer"],
        None,
        f"FE {chosen} x order 16 per member agrees to {err:.1e}",
    )
    print(row.line())
    return [*rows, row]


if __name__ == "__main__":
    main()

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
"""

from __future__ import annotations

import time

import numpy as np
from _common import Row, alternate

from flexdyn import assembly_fe, assembly_modes, load_vehicle

N_MODES = 500
TARGET = 1e-9


def main() -> list[Row]:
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
    return [row]


if __name__ == "__main__":
    main()

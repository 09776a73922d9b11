"""First 10 modes of 2,000- and 20,000-element beams versus dense scipy.linalg.eigh; placement search.

Dense matrices of the 20,000-element beam (40,002 DOFs, two 12.8 GB arrays) do not
fit on a 24 GiB machine; at that mesh the first mode's round-off in double
precision is about 1, which flexdyn detects and refuses. The placement search
scores all 3-station combinations of a 200-station grid (1,313,400 layouts).

    python benchmarks/bench_beam.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.linalg import eigh

from flexdyn.app.vehicle import load_vehicle
from flexdyn.exceptions import ConvergenceError
from flexdyn.sensing.placement import place_sensors
from flexdyn.structures.beam import Beam


def main() -> None:
    for n_el, ei in ((2000, 4e11), (20000, 4e11)):
        # 20,000 elements: beta_1 h = 4.73/20000 for any uniform free-free beam, so the
        # round-off of mode 1 is ~1 in double precision and flexdyn refuses (timed anyway)
        b = Beam.uniform(length_m=100.0, n_elements=n_el, mass_per_length=2000.0, ei=ei)
        b.matrices  # assembly timed separately  # noqa: B018
        t0 = time.perf_counter()
        try:
            md = b.modes(10)
        except ConvergenceError as exc:
            print(
                f"{n_el:6d} elements, EI {ei:.0e}: refused after {time.perf_counter() - t0:.3f} s: {exc}"
            )
            continue
        ours = time.perf_counter() - t0
        line = f"{n_el:6d} elements, EI {ei:.0e}: flexdyn sparse {ours:7.3f} s"
        dofs = 2 * (n_el + 1)
        if dofs * dofs * 8 * 2 < 8e9:
            k, m = (a.toarray() for a in b.matrices)
            t0 = time.perf_counter()
            w2 = eigh(k, m, subset_by_index=[0, 11], eigvals_only=True)
            dense = time.perf_counter() - t0
            # exact free-free roots of cos(bL) cosh(bL) = 1 for the first 5 modes
            bl = np.array([4.730040745, 7.853204624, 10.995607838, 14.137165491, 17.278759657])
            exact = (bl / 100.0) ** 2 * np.sqrt(ei / 2000.0)
            e_ours = np.max(np.abs(md.omega_rad_s[:5] / exact - 1))
            e_dense = np.max(np.abs(np.sqrt(np.abs(w2[2:7])) / exact - 1))
            line += (
                f", dense eigh {dense:7.3f} s, ratio {dense / ours:6.1f} x; error vs exact "
                f"(5 modes): flexdyn {e_ours:.1e}, dense {e_dense:.1e}"
            )
        else:
            line += f", dense eigh: does not fit in memory ({2 * dofs * dofs * 8 / 1e9:.1f} GB)"
        line += f"; round-off estimate of mode 1 {md.roundoff_estimate[0]:.1e}"
        print(line)
    v = load_vehicle()
    grid = np.linspace(v.modes.span_m[0], v.modes.span_m[1], 200)
    t0 = time.perf_counter()
    r = place_sensors(v.modes, grid, criterion="noise", top=3)
    t = time.perf_counter() - t0
    print(
        f"placement, {r.n_evaluated:,} layouts of a 200-station grid, noise criterion: {t:.2f} s "
        f"({r.n_evaluated / t:,.0f} layouts/s); best {np.round(r.stations_m[0], 2).tolist()} m"
    )
    t0 = time.perf_counter()
    r = place_sensors(v.modes, grid, criterion="cond", top=3)
    t = time.perf_counter() - t0
    print(
        f"placement, condition-number criterion: {t:.2f} s; best {np.round(r.stations_m[0], 2).tolist()} m"
    )


if __name__ == "__main__":
    main()

"""Monte Carlo of slope errors and pitch-loop root loci, against per-item peers in one process.

1. 10^6 random +-50 % slope-error sets: one batched ``monte_carlo`` call versus a Python
   loop that inverts each assumed slope matrix with ``numpy.linalg.inv``.
2. Root locus over 500 gains: ``PitchLoop.root_locus`` (eigenvalues, branch tracking,
   adaptive refinement, crossing bisection) versus python-control's ``root_locus_map``
   (eigenvalue sets only, no tracking) on the same state-space system and gains.

    python benchmarks/bench_modal_errors.py [--samples 1000000]
"""

from __future__ import annotations

import argparse
import time

import control
import numpy as np

from flexdyn import PitchLoop
from flexdyn.app.vehicle import load_vehicle
from flexdyn.sensing.error_bounds import monte_carlo


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--gains", type=int, default=500)
    args = parser.parse_args(argv)
    v = load_vehicle()
    psi = v.modes.slopes_at(np.asarray(v.stations_m))
    nose = v.modes.slopes_at(v.nose_station_m)

    runs = []
    for _ in range(2):
        t0 = time.perf_counter()
        mc = monte_carlo(psi, nose, n_samples=args.samples, spread=0.5, seed=1, keep_samples=True)
        runs.append(time.perf_counter() - t0)
    batched = min(runs)
    assert mc.errors is not None
    t0 = time.perf_counter()
    bound = np.empty(args.samples)
    ones = np.ones((3, 1))
    for k in range(args.samples):
        p_hat = np.linalg.inv(np.hstack([ones, psi * (1 + mc.errors[k])]))[0]
        bound[k] = np.max(np.abs((p_hat @ psi) / nose))
    loop = time.perf_counter() - t0
    diff = float(np.nanmax(np.abs(bound - mc.bound) / np.maximum(bound, 1e-300)))
    print(f"Monte Carlo, {args.samples:,} samples (+-50 % uniform):")
    print(f"  batched monte_carlo (best of 2):       {batched:8.3f} s")
    print(f"  per-sample loop of numpy.linalg.inv:   {loop:8.3f} s")
    print(f"  ratio:                                 {loop / batched:8.1f} x")
    print(f"  max relative difference of the bound:  {diff:.1e}")

    pl = PitchLoop(v.autopilot, (-0.00204, -0.00274))
    gains = np.geomspace(1e-3, 50.0, args.gains)
    sys = pl.open_loop()
    t_ours, t_pc = [], []
    for _ in range(3):
        t0 = time.perf_counter()
        rl = pl.root_locus(gains=gains)
        t_ours.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        pzd = control.root_locus_map(sys, gains=gains)
        t_pc.append(time.perf_counter() - t0)
    ours, pc = min(t_ours), min(t_pc)
    print(f"Root locus, {args.gains} gains, 8 states:")
    print(
        f"  flexdyn PitchLoop.root_locus:          {ours * 1e3:8.1f} ms "
        f"({rl.gains.size} gains after refinement, {len(rl.crossings)} crossings refined)"
    )
    print(
        f"  python-control root_locus_map:         {pc * 1e3:8.1f} ms ({pzd.loci.shape[0]} gains)"
    )
    print(f"  ratio python-control / flexdyn:        {pc / ours:8.2f} x")
    return {"mc_ratio": loop / batched, "rl_ratio": pc / ours}


if __name__ == "__main__":
    main()

"""Processing functions for 10^6 random 3-gyro layouts against the two peers a user would pick.

Peers, same layouts, same process, median of 5 alternating runs:

- a per-layout loop of ``numpy.linalg.inv`` (what a MATLAB-style script does);
- one batched ``numpy.linalg.inv`` on the ``(10^6, 3, 3)`` stack (the fairest peer: what a
  NumPy user who knows broadcasting writes), weights = first rows.

flexdyn's side also screens every layout for singularity and computes the noise gain
(neither peer does); the exact 2-norm condition numbers, computed on demand, are timed
separately.

    python benchmarks/bench_blending.py [--n 1000000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import Row, alternate

from flexdyn import gyro_processing, slope_matrix


def main(argv: list[str] | None = None) -> list[Row]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="number of layouts")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(2026)
    psi = rng.uniform(-0.2, 0.2, size=(args.n, 3, 2))
    h = slope_matrix(psi)  # the peers get their matrices for free

    med, last = alternate(
        args.runs,
        flexdyn=lambda: gyro_processing(psi, on_singular="nan"),
        batched_inv=lambda: np.linalg.inv(h)[:, 0, :],
    )
    pf = last["flexdyn"]
    n_loop = min(args.n, 200_000)  # the loop is timed on a fifth and scaled (it is linear)
    t0 = time.perf_counter()
    loop_w = np.empty((n_loop, 3))
    for i in range(n_loop):
        loop_w[i] = np.linalg.inv(h[i])[0]
    loop = (time.perf_counter() - t0) * args.n / n_loop

    t0 = time.perf_counter()
    cond = pf.condition_number
    t_cond = time.perf_counter() - t0
    ok = ~np.isnan(pf.weights[:n_loop, 0])
    err = float(
        np.max(np.abs(pf.weights[:n_loop][ok] - loop_w[ok]) / np.maximum(1, np.abs(loop_w[ok])))
    )
    err_b = float(np.nanmax(np.abs(pf.weights - last["batched_inv"])))
    print(
        f"blending weights, {args.n:,} layouts (rejected as singular: {int(np.isnan(pf.weights[:, 0]).sum())}):"
    )
    rows = [
        Row(
            "blending, 10^6 layouts",
            "per-layout numpy.linalg.inv loop",
            med["flexdyn"],
            loop,
            30.0,
            f"loop timed on {n_loop:,} layouts and scaled; weights agree to {err:.1e}",
        ),
        Row(
            "blending, 10^6 layouts",
            "batched numpy.linalg.inv",
            med["flexdyn"],
            med["batched_inv"],
            3.0,
            f"weights agree to {err_b:.1e}",
        ),
    ]
    for r in rows:
        print(r.line())
    print(f"  exact 2-norm condition numbers (lazy): {t_cond:.3f} s; median {np.median(cond):.3g}")
    return rows


if __name__ == "__main__":
    main()
